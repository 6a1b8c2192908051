// Physics prediction changes nothing a trainee is judged on (docs/physics.md): every
// scripted trainee -- the bundled recordings' (game/CMakeLists.txt) and the kitchen's two
// live-only ones -- plays its scenario with prediction on and off through `cave run`, and
// the reports agree on the outcome, the score, PASS, every event and where the agent went.
// Only particles that cannot reach the fire are ever predicted.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/training/scenario.hpp"
#include "cave_cli.hpp"

namespace cave {
namespace {

Json play(const std::string& scenario, const std::string& profile, const char* prediction) {
    const auto out = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / ("prediction-" + scenario + "-" + profile + "-" + prediction);
    std::filesystem::remove_all(out);
    const auto r = test::run_cave("run --scenario " + scenario + " --bot " + profile + " --no-render --no-records --seed 1 --prediction " +
                                  prediction + " --out " + out.string());
    EXPECT_EQ(r.status, 0) << r.output;
    return load_json_file(out / "report.json").root;
}

TEST(PredictionOutcome, EveryScriptedTraineePlaysTheSameWithPredictionOnAndOff) {
    const std::vector<std::pair<std::string, std::string>> trainees = {
        {"residential", "pass"},          {"residential", "aim-high"}, {"residential", "squeeze-first"}, {"residential", "no-sweep"},
        {"residential", "stand"},         {"evacuation", "pass"},      {"industrial", "pass"},           {"kitchen", "blanket"},
        {"kitchen", "wet-chemical"},      {"kitchen", "water"},        {"kitchen", "no-power-off"},      {"kitchen", "lift-early"},
        {"kitchen", "wet-chemical-close"}};
    std::uint64_t predicted = 0;
    for (const auto& [scenario, profile] : trainees) {
        SCOPED_TRACE(scenario + " " + profile);
        const training::Scenario s = training::load_scenario(std::filesystem::path(CAVE_SOURCE_DIR) / "content" / "scenarios" / (scenario + ".json"));
        if (!s.predicted) continue;  // nothing to predict there: the same session either way
        const Json on = play(scenario, profile, "on"), off = play(scenario, profile, "off");
        EXPECT_TRUE(on["prediction"]["on"].get<bool>());
        EXPECT_FALSE(off["prediction"]["on"].get<bool>());
        for (const char* key : {"outcome", "score", "passed", "pass", "events", "agent", "kitchen", "score_items", "rekindles"})
            EXPECT_EQ(on[key], off[key]) << key;
        for (const char* effect : {"stream", "flare"})
            if (on["prediction"][effect].is_object()) predicted += on["prediction"][effect]["predicted"].get<std::uint64_t>();
    }
    // Not a test of nothing: the water trainee's stream and flare-up were predicted in part.
    EXPECT_GT(predicted, 0u);
}

}  // namespace
}  // namespace cave
