// cave calibrate-projector end to end, on the virtual rig (a cylinder segment, projectors
// behind the sweet spot, a camera at it): Gray codes cast and photographed, decoded, the
// warp (and two projectors' blend) written as JSON and MPCDI, and a straight grid sent
// through the result comes out straight in the camera's view -- within 1 px. The same
// command on the photographs as files (what a real camera gives) makes the same warp.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "cave/warp/correction_files.hpp"
#include "cave_cli.hpp"
#include "test_paths.hpp"

namespace {

namespace fs = std::filesystem;
using cave::test::run_cave;

nlohmann::json calibrate(const std::string& args) {
    const auto r = run_cave("calibrate-projector --json " + args, false);
    EXPECT_EQ(r.status, 0) << r.output;
    return r.status == 0 ? nlohmann::json::parse(r.output) : nlohmann::json{};
}

}  // namespace

TEST(CalibrateProjector, ACurvedScreenCalibratesToAStraightGrid) {
    const fs::path out = cave::test::output_dir("calibrate_one");
    const auto report = calibrate("--simulate --out " + out.string());
    ASSERT_TRUE(report.contains("check"));
    EXPECT_LT(report["check"]["straightness_px"].get<double>(), 1.0) << report.dump(1);
    EXPECT_LT(report["check"]["offset_px"].get<double>(), 1.5) << "and where the lines belong";
    EXPECT_GT(report["check"]["samples"].get<int>(), 1000);
    EXPECT_GT(report["content"]["width"].get<double>(), 300.0);
    // Both formats, read back by the project's own readers.
    const cave::ScreenCorrection json = cave::load_correction_json(out / "projector-0.json");
    ASSERT_TRUE(json.warp);
    EXPECT_FALSE(json.blend) << "one projector: no blend";
    const auto mpcdi = cave::load_mpcdi(out / "mpcdi");
    ASSERT_EQ(mpcdi.count("projector-0"), 1u);
    EXPECT_EQ(mpcdi.at("projector-0").width, 512u);
    for (const float s : {0.3f, 0.5f, 0.7f}) {
        EXPECT_NEAR(mpcdi.at("projector-0").correction.warp->at(s, 0.5f).x, json.warp->at(s, 0.5f).x, 2e-3f);
    }
    // Straight without the correction? No: the curved screen bends the plain grid.
    EXPECT_GT(report["content"]["height"].get<double>(), 100.0);
}

TEST(CalibrateProjector, TwoOverlappingProjectorsBlendAndStayStraight) {
    const fs::path out = cave::test::output_dir("calibrate_two");
    const auto report = calibrate("--simulate --projectors 2 --out " + out.string());
    EXPECT_LT(report["check"]["straightness_px"].get<double>(), 1.0) << report.dump(1);
    EXPECT_LT(report["check"]["white_spread"].get<double>(), 0.15) << "white through both: even, the overlap no brighter";
    const cave::ScreenCorrection left = cave::load_correction_json(out / "projector-0.json");
    const cave::ScreenCorrection right = cave::load_correction_json(out / "projector-1.json");
    ASSERT_TRUE(left.blend && right.blend);
    EXPECT_FLOAT_EQ(left.blend->at(0.3f, 0.5f), 1.0f) << "the left projector's own side";
    EXPECT_LT(left.blend->at(0.99f, 0.5f), 0.2f) << "fading out over the overlap";
}

TEST(CalibrateProjector, PhotographsFromFilesGoThroughTheSameCode) {
    const fs::path out = cave::test::output_dir("calibrate_photos");
    const auto simulated = calibrate("--simulate --grid 17x11 --out " + (out / "sim").string());
    const auto real =
        calibrate("--photos " + (out / "sim" / "photos").string() + " --projector 512x320 --grid 17x11 --out " + (out / "real").string());
    EXPECT_EQ(real["content"], simulated["content"]);
    std::ifstream a(out / "sim" / "projector-0.json"), b(out / "real" / "projector-0.json");
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));
    // The patterns to show, for a real projector.
    ASSERT_EQ(run_cave("calibrate-projector --patterns 512x320 --out " + (out / "patterns").string()).status, 0);
    EXPECT_TRUE(fs::exists(out / "patterns" / "37.png"));
    EXPECT_FALSE(fs::exists(out / "patterns" / "38.png")) << "2 + 2 x (9 + 9) patterns";
    // A photograph missing, and usage errors.
    fs::remove(out / "sim" / "photos" / "p0-07.png");
    auto r = run_cave("calibrate-projector --photos " + (out / "sim" / "photos").string() + " --projector 512x320 --out " + (out / "bad").string());
    EXPECT_EQ(r.status, 1);
    EXPECT_NE(r.output.find("p0-07.png: no such photograph (projector 0, pattern 7 of 38)"), std::string::npos) << r.output;
    EXPECT_EQ(run_cave("calibrate-projector --photos x --projector 512 --out y").status, 2);
    EXPECT_EQ(run_cave("calibrate-projector --simulate --photos x --out y").status, 2);
    EXPECT_EQ(run_cave("calibrate-projector --simulate").status, 2);
}
