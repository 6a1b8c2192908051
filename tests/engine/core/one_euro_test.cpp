// The 1€ filter against its authors' conformance vector (shared/data/oneeuro: 1,200
// samples of a noisy sine at 120 Hz, filtered by their C++ reference with mincutoff 1 Hz,
// beta 0.1, dcutoff 1 Hz).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "cave/core/one_euro.hpp"
#include "test_paths.hpp"

using namespace cave;

namespace {

struct Row {
    double t, signal, noisy, filtered;
};

std::vector<Row> ground_truth() {
    std::ifstream in(test::shared_data("oneeuro/groundTruth.csv"));
    std::string line;
    std::getline(in, line);  // header
    std::vector<Row> rows;
    while (std::getline(in, line)) {
        Row r{};
        char c1, c2, c3;
        std::istringstream s(line);
        s >> r.t >> c1 >> r.signal >> c2 >> r.noisy >> c3 >> r.filtered;
        if (s) rows.push_back(r);
    }
    return rows;
}

}  // namespace

TEST(OneEuroFilter, ReproducesTheAuthorsConformanceVector) {
    const std::vector<Row> rows = ground_truth();
    ASSERT_EQ(rows.size(), 1200u);
    OneEuroFilter f({120.0, 1.0, 0.1, 1.0});
    double worst = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        // The file prints timestamps to 6 digits; the reference ran on i/120 exactly.
        const double out = f.filter(rows[i].noisy, static_cast<double>(i) / 120.0);
        worst = std::max(worst, std::fabs(out - rows[i].filtered));
    }
    EXPECT_LE(worst, 1e-4);
    RecordProperty("max_abs_error", std::to_string(worst));
}

TEST(OneEuroFilter, LagOnTheVectorsSineAtTheAuthorsParameters) {
    // The lag: the shift of the filtered output that best matches the clean signal.
    const std::vector<Row> rows = ground_truth();
    ASSERT_FALSE(rows.empty());
    OneEuroFilter f({120.0, 1.0, 0.1, 1.0});
    std::vector<double> out;
    for (std::size_t i = 0; i < rows.size(); ++i) out.push_back(f.filter(rows[i].noisy, static_cast<double>(i) / 120.0));
    int best_shift = 0;
    double best_err = 1e300;
    for (int shift = 0; shift < 60; ++shift) {
        double err = 0;
        for (std::size_t i = 120; i + static_cast<std::size_t>(shift) < rows.size(); ++i)
            err += std::pow(out[i + static_cast<std::size_t>(shift)] - rows[i].signal, 2);
        if (err < best_err) best_err = err, best_shift = shift;
    }
    const double lag_ms = best_shift * 1000.0 / 120.0;
    RecordProperty("lag_ms", std::to_string(lag_ms));
    std::printf("1-euro lag on a 0.16 Hz sine at mincutoff 1 Hz, beta 0.1: %.1f ms\n", lag_ms);
    EXPECT_GT(best_shift, 0);  // a causal low-pass lags
    EXPECT_LT(lag_ms, 200.0);  // ... but not by more than a fifth of a second here
}

TEST(OneEuroFilter, FirstSamplePassesAndStaysPutOnAConstant) {
    OneEuroFilter f;
    EXPECT_EQ(f.filter(3.5, 0.0), 3.5);
    for (int i = 1; i < 100; ++i) EXPECT_DOUBLE_EQ(f.filter(3.5, i / 120.0), 3.5);
    f.reset();
    EXPECT_EQ(f.filter(-1.0, 5.0), -1.0);
    // A repeated timestamp keeps the previous rate instead of dividing by zero.
    EXPECT_TRUE(std::isfinite(f.filter(0.0, 5.0)));
}
