// Physics prediction changes nothing a trainee is judged on (docs/physics.md): every
// scripted trainee -- the bundled recordings' (game/CMakeLists.txt) and the kitchen's two
// live-only ones -- plays its scenario with prediction on and off through `cave run`, and
// the reports agree on the outcome, the score, PASS, every event and where the agent went.
// Only particles that cannot reach the fire are ever predicted.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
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

std::string state_hash_line(const test::CliResult& r) { return test::last_line(r.output); }

TEST(PredictionOutcome, AKitchenSessionReplaysToItsHashWithPredictionAsRecorded) {
    // The water trainee (its stream and the flare-up's droplets predicted in part): recorded
    // with prediction on and with it off, each replayed; a replay does as its recording did.
    const auto out = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "prediction-replay";
    std::filesystem::remove_all(out);
    std::filesystem::create_directories(out);
    const auto run = [&](const std::string& args) {
        const auto r = test::run_cave(args, false);
        EXPECT_EQ(r.status, 0) << r.output;
        return state_hash_line(r);
    };
    const std::string live_on = run("run --scenario kitchen --bot water --seed 2 --no-render --no-records --record " + (out / "on.mcap").string() +
                                    " --out " + (out / "a").string());
    const std::string live_off = run("run --scenario kitchen --bot water --seed 2 --no-render --no-records --prediction off --record " +
                                     (out / "off.mcap").string() + " --out " + (out / "b").string());
    EXPECT_NE(live_on, live_off) << "predicted particles are in the state hash";
    EXPECT_EQ(run("run --replay " + (out / "on.mcap").string() + " --no-render --no-records --out " + (out / "c").string()), live_on);
    EXPECT_EQ(run("run --replay " + (out / "off.mcap").string() + " --no-render --no-records --out " + (out / "d").string()), live_off);
    // Asked for, the other way: the same session as the other recording's.
    EXPECT_EQ(run("run --replay " + (out / "on.mcap").string() + " --prediction off --no-render --no-records --out " + (out / "e").string()),
              live_off);
}

TEST(PredictionOutcome, BadPredictionSettingsAndModelsAreNamed) {
    const auto out = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "prediction-errors";
    std::filesystem::remove_all(out);
    std::filesystem::create_directories(out);
    auto r = test::run_cave("run --scenario kitchen --prediction maybe --no-render --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("--prediction expects on or off"), std::string::npos) << r.output;

    // A content folder whose kitchen names an effect there is none of, and one whose
    // trained model is damaged: each an error naming the file and field.
    const auto content = out / "content";
    std::filesystem::copy(std::filesystem::path(CAVE_SOURCE_DIR) / "content", content, std::filesystem::copy_options::recursive);
    const auto kitchen = content / "scenarios" / "kitchen.json";
    std::string text;
    {
        std::ifstream in(kitchen);
        text.assign(std::istreambuf_iterator<char>(in), {});
    }
    const std::string marked = R"("effects": ["stream", "flare"])";
    ASSERT_NE(text.find(marked), std::string::npos);
    std::ofstream(kitchen) << std::string(text).replace(text.find(marked), marked.size(), R"("effects": ["stream", "smoke"])");
    r = test::run_cave("run --scenario kitchen --content " + content.string() + " --no-render --no-records --out " + (out / "a").string());
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("kitchen.json"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("smoke"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("stream, flare"), std::string::npos) << r.output;

    std::ofstream(kitchen) << text;
    std::filesystem::create_directories(content / "models" / "prediction" / "stream");
    std::ofstream(content / "models" / "prediction" / "stream" / "model.json") << R"({"format": "cave-trajectory-model-1", "samples": "many"})";
    r = test::run_cave("run --scenario kitchen --content " + content.string() + " --no-render --no-records --out " + (out / "b").string());
    EXPECT_NE(r.status, 0);
    EXPECT_NE(r.output.find("model.json"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("samples"), std::string::npos) << r.output;
    // Without prediction the damaged model is not read.
    r = test::run_cave("run --scenario kitchen --content " + content.string() + " --prediction off --seconds 1 --no-render --no-records --out " +
                       (out / "c").string());
    EXPECT_EQ(r.status, 0) << r.output;
}

}  // namespace
}  // namespace cave
