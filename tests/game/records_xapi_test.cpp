// The training records' xAPI 1.0.3 export, checked by a learning record store's own
// validator (npm xapi-validation, installed by tools/setup into tools/xapi-check), and the
// shape the issue fixes: an account-only actor, attempted / passed-or-failed / completed,
// an Activity per scenario, the result, the PASS times as extensions, a timestamp each.
#include <gtest/gtest.h>

#include <limits>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cave/records/xapi.hpp"

namespace cave {
namespace {

std::string run(const std::string& command, int& status) {
    std::string out;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    if (!pipe) return "popen failed";
    char buffer[4096];
    while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
    status = pclose(pipe);
    return out;
}

// The validator's verdict on statements: "" when every one is valid, else its complaints.
std::string validator_complaints(const Json& statements, const std::string& name) {
    const std::filesystem::path dir = CAVE_XAPI_CHECK_DIR;
    if (!std::filesystem::exists(dir / "node_modules" / "xapi-validation")) return "tools/xapi-check has no node_modules: run tools/setup";
    const auto file = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "records" / (name + ".xapi.json");
    std::filesystem::create_directories(file.parent_path());
    std::ofstream(file) << statements.dump(2);
    int status = 0;
    const std::string out = run("node " + (dir / "check.mjs").string() + " " + file.string(), status);
    return status == 0 && out.rfind("ok ", 0) == 0 ? std::string() : out;
}

TrainingRecord sample(bool passed) {
    TrainingRecord t;
    t.id = "0f8fad5b-d9cb-469f-a165-70867728950e";
    t.trainee = "trainee-17";
    t.scenario = "residential";
    t.scenario_title = "Kitchen fire";
    t.started_at = "2026-12-23T20:11:42Z";
    t.duration_s = 41.0;
    t.outcome = passed ? "extinguished" : "timeout";
    t.score = passed ? 82 : 31;
    t.passed = passed;
    t.pull_s = 1.5;
    t.aim_s = 2.25;
    if (passed) {
        t.squeeze_s = 3.0;
        t.sweep_s = 4.5;
    }
    t.state_hash = "0x38029f2b74af8b47";
    return t;
}

TEST(RecordsXapi, EachSessionIsAttemptedThenPassedOrFailedThenCompleted) {
    TrainingRecord failed = sample(false);
    failed.id = "1b4e28ba-2fa1-41d2-883f-0016d3cca427";
    const Json all = xapi_statements({sample(true), failed}, XapiSettings{});
    ASSERT_EQ(all.size(), 6u);
    const char* verbs[] = {"attempted", "passed", "completed", "attempted", "failed", "completed"};
    for (std::size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(all[i]["verb"]["id"], std::string("http://adlnet.gov/expapi/verbs/") + verbs[i]);
        EXPECT_TRUE(all[i].contains("timestamp"));
    }
    EXPECT_EQ(all[0]["timestamp"], "2026-12-23T20:11:42Z");
    EXPECT_EQ(all[2]["timestamp"], "2026-12-23T20:12:23Z");  // the end: started + 41 s
    EXPECT_EQ(validator_complaints(all, "two_sessions"), "");
}

// A hand-edited or foreign row's times: found by the records fuzz target (a year 9553
// overflowed the clock's nanoseconds). Where the end cannot be computed, the start is it.
TEST(RecordsXapi, ATimeTheClockCannotHoldEndsAtTheStart) {
    TrainingRecord far = sample(true), huge = sample(true), bad = sample(true);
    far.started_at = "9553-01-01T00:00:00Z";
    huge.duration_s = 1e300;
    bad.duration_s = std::numeric_limits<double>::quiet_NaN();
    const Json all = xapi_statements({far, huge, bad}, XapiSettings{});
    ASSERT_EQ(all.size(), 9u);
    EXPECT_EQ(all[2]["timestamp"], "9553-01-01T00:00:00Z");
    EXPECT_EQ(all[5]["timestamp"], "2026-12-23T20:11:42Z");
    EXPECT_EQ(all[8]["timestamp"], "2026-12-23T20:11:42Z");
}

TEST(RecordsXapi, TheActorIsAnAccountNeverAName) {
    const Json s = xapi_statements({sample(true)}, XapiSettings{"https://brigade.example/lms", "https://brigade.example/xapi"})[1];
    EXPECT_EQ(s["actor"], (Json{{"objectType", "Agent"}, {"account", {{"homePage", "https://brigade.example/lms"}, {"name", "trainee-17"}}}}));
    EXPECT_FALSE(s["actor"].contains("name"));
    EXPECT_FALSE(s["actor"].contains("mbox"));
}

TEST(RecordsXapi, TheObjectResultAndExtensionsSayWhatHappened) {
    const Json s = xapi_statements({sample(true)}, XapiSettings{})[1];
    EXPECT_EQ(s["object"]["objectType"], "Activity");
    EXPECT_EQ(s["object"]["id"], "https://cave-training.example/xapi/scenarios/residential");
    EXPECT_EQ(s["object"]["definition"]["name"]["en-US"], "Kitchen fire");
    EXPECT_EQ(s["result"]["score"], (Json{{"scaled", 0.82}, {"raw", 82}, {"min", 0}, {"max", 100}}));
    EXPECT_EQ(s["result"]["success"], true);
    EXPECT_EQ(s["result"]["completion"], true);
    EXPECT_EQ(s["result"]["duration"], "PT41.00S");
    const Json& ext = s["context"]["extensions"];
    EXPECT_EQ(ext["https://cave-training.example/xapi/extensions/pass-pull-s"], 1.5);
    EXPECT_EQ(ext["https://cave-training.example/xapi/extensions/pass-sweep-s"], 4.5);
    EXPECT_EQ(s["context"]["registration"], "0f8fad5b-d9cb-469f-a165-70867728950e");
    const Json f = xapi_statements({sample(false)}, XapiSettings{})[1];
    EXPECT_FALSE(f["context"]["extensions"].contains("https://cave-training.example/xapi/extensions/pass-sweep-s"));  // not done
    EXPECT_EQ(f["result"]["success"], false);
}

TEST(RecordsXapi, TheSameRecordsExportTheSameStatementIds) {
    const Json a = xapi_statements({sample(true)}, XapiSettings{}), b = xapi_statements({sample(true)}, XapiSettings{});
    EXPECT_EQ(a, b);
    EXPECT_NE(a[0]["id"], a[1]["id"]);
}

TEST(RecordsXapi, AnOddScenarioNameStillMakesAValidIri) {
    TrainingRecord t = sample(true);
    t.scenario = "my scenario/<2>";
    const Json all = xapi_statements({t}, XapiSettings{});
    EXPECT_EQ(all[0]["object"]["id"], "https://cave-training.example/xapi/scenarios/my-scenario--2-");
    EXPECT_EQ(validator_complaints(all, "odd_name"), "");
}

TEST(RecordsXapi, TheValidatorRefusesABrokenStatement) {
    Json all = xapi_statements({sample(true)}, XapiSettings{});
    all[1]["actor"]["account"].erase("homePage");
    EXPECT_NE(validator_complaints(all, "broken"), "");  // the check can fail
}

TEST(RecordsXapi, TheSettingsFileIsCheckedAndNamed) {
    const auto dir = std::filesystem::path(CAVE_TEST_OUTPUT_DIR) / "records";
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "xapi.json") << R"({"home_page": "brigade.example", "activity_base": "https://x.example/"})";
    try {
        load_xapi_settings(dir / "xapi.json");
        FAIL() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("xapi.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("home_page"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "xapi.json") << R"({"home_page": "https://brigade.example", "activity_base": "https://x.example/"})";
    EXPECT_EQ(load_xapi_settings(dir / "xapi.json").activity_base, "https://x.example");
    const XapiSettings bundled = load_xapi_settings(std::filesystem::path(CAVE_CONTENT_DIR) / "records" / "xapi.json");
    EXPECT_EQ(bundled.home_page.rfind("https://", 0), 0u);
}

}  // namespace
}  // namespace cave
