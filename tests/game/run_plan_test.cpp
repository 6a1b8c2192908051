// `cave run`'s three steps each on its own: the options parsed with no I/O, the planner's
// one configuration (the display resolved once, one input source, what the simulation
// takes from the display whether it renders or not), and the report's last line.
#include "cave/run/run_plan.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "cave/core/hash.hpp"
#include "cave/options/args.hpp"
#include "cave/play/training_game.hpp"
#include "cave/records/record_store.hpp"
#include "cave/run/run_options.hpp"
#include "cave/run/run_report.hpp"
#include "cave/session/session.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {

RunOptions parse(std::vector<std::string> argv) { return parse_run_options(argv); }

std::vector<std::string> with_content(std::vector<std::string> argv) {
    argv.insert(argv.end(), {"--content", CAVE_CONTENT_DIR});
    return argv;
}

RunPlan plan(std::vector<std::string> argv) { return plan_run(parse(with_content(std::move(argv)))); }

std::string last_line(const std::string& text) {
    const auto end = text.find_last_not_of('\n');
    const auto start = text.rfind('\n', end);
    return text.substr(start == std::string::npos ? 0 : start + 1, end - (start == std::string::npos ? 0 : start + 1) + 1);
}

}  // namespace

TEST(RunOptions, DefaultsWithoutReadingAnything) {
    const RunOptions o = parse({});
    EXPECT_FALSE(o.help);
    EXPECT_EQ(o.fps, 30.0);
    EXPECT_EQ(o.step_ms, 10.0);
    EXPECT_EQ(o.out, "out/run");
    EXPECT_FALSE(o.scene || o.scenario || o.replay || o.display || o.devices || o.seed);
    // Values are checked as they are parsed, files are not opened.
    const RunOptions p = parse({"--replay", "/nonexistent.mcap", "--size", "320x200", "--head", "0.1,1.6,0", "--display", "/nonexistent.json"});
    EXPECT_EQ(*p.replay, "/nonexistent.mcap");
    EXPECT_EQ(p.size->first, 320u);
    EXPECT_FLOAT_EQ(p.head->y, 1.6f);
    EXPECT_EQ(*p.display, "/nonexistent.json");
    EXPECT_EQ(*parse({"--window", "--devices", "wiimote.0,dtrack.0"}).devices, (std::vector<std::string>{"wiimote.0", "dtrack.0"}));
    EXPECT_EQ(*parse({"--window", "--devices", "natnet.0,vrpn.0", "--head-source", "vrpn"}).head_source, "vrpn");
}

TEST(RunOptions, OptionsThatExcludeOrNeedEachOtherAreUsageErrors) {
    for (const std::vector<std::string>& argv : std::vector<std::vector<std::string>>{
             {"--frames", "3", "--seconds", "1"},
             {"--window", "--no-render"},
             {"--devices", "wiimote.0"},  // neither a window nor a cluster
             {"--window", "--devices", "toaster.0"},
             {"--window", "--devices", "keyboard"},  // a window has its own
             {"--replay", "x.mcap", "--replay-loop"},
             {"--head-source", "kinect"},
             {"--replay", "x.mcap", "--head-source", "magic"},
             {"--window", "--devices", "wiimote.0", "--head-source", "kinect"},
             {"--window", "--devices", "dtrack.0", "--head-source", "natnet"},  // natnet.0 not listed
             {"--window", "--devices", "natnet.0", "--head-source", "vrpn"},
             {"--scenario", "residential", "--bot", "pass", "--replay", "x.mcap"},
             {"--instructor", "F1@2"},
             {"--resume-frame", "4"},
             {"--wall-windows"},
             {"--size", "0x10"},
             {"--mode", "sideways"},
             {"--head", "1,2"},
         }) {
        std::string joined;
        for (const auto& a : argv) joined += a + " ";
        EXPECT_THROW(parse(argv), cli::UsageError) << joined;
    }
}

TEST(RunOptions, TheHelpListsTheCatalogsLiveDrivers) {
    const std::string help = run_usage();
    for (const char* id : {"wiimote.0", "gpio.extinguisher", "kinect.0", "kinect.1", "dtrack.0", "natnet.0", "vrpn.0"})
        EXPECT_NE(help.find(id), std::string::npos) << id;
    EXPECT_EQ(help.find("Until the game exists"), std::string::npos);
    EXPECT_EQ(help.find("@DEVICES@"), std::string::npos);
}

TEST(RunPlan, TheDemoSceneAloneHasNoInputAndItsOwnBanner) {
    const RunPlan p = plan({"--no-render"});
    EXPECT_EQ(p.session.scene.filename(), "demo.json");
    EXPECT_TRUE(std::holds_alternative<std::monostate>(p.session.input));
    EXPECT_FALSE(p.session.render);
    EXPECT_FALSE(p.display);
    EXPECT_FALSE(p.training);
    EXPECT_TRUE(p.session.prefabs.empty()) << "the demo scene holds its banner";
    const RunPlan other = plan({"--no-render", "--banner", "--scene", test::content("scenes/soft-bodies.json").string()});
    ASSERT_EQ(other.session.prefabs.size(), 1u);
    EXPECT_EQ(other.session.prefabs[0].filename(), "banner.json");
    EXPECT_DOUBLE_EQ(other.session.seconds, 150.0 / 30.0);
}

TEST(RunPlan, AScenarioResolvesItsDisplayOnceAndGetsItsDefaults) {
    const RunPlan p = plan({"--scenario", "residential", "--no-render"});
    ASSERT_TRUE(p.training);
    EXPECT_EQ(p.training->scenario, "residential");
    EXPECT_EQ(p.session.game, p.training->game);
    ASSERT_TRUE(p.display);
    EXPECT_EQ(p.display->file.filename(), "kassel-cave.json");
    EXPECT_TRUE(p.display->file.is_absolute());
    EXPECT_EQ(p.display->hash.size(), 18u);
    EXPECT_EQ(p.display->config.screens.size(), 3u);
    EXPECT_DOUBLE_EQ(p.session.seconds, p.training->game->scenario().time_limit_s + 1.0);
    EXPECT_FALSE(p.training->game->show_held_extinguisher()) << "in the CAVE the trainee holds the real one";
    const RunPlan drawn = plan({"--scenario", "residential", "--size", "384x96"});
    ASSERT_TRUE(drawn.session.render);
    EXPECT_EQ(drawn.session.render->every, 10u);
    EXPECT_EQ(drawn.session.render->width, 384u);
    EXPECT_EQ(drawn.session.render->display->name, p.display->config.name);
}

TEST(RunPlan, ADesktopsSeatedHeadReachesTheSimulationRenderedOrNot) {
    const std::string desktop = test::content("displays/desktop.json").string();
    const RunPlan none = plan({"--scenario", "residential", "--display", desktop, "--no-render"});
    const RunPlan drawn = plan({"--scenario", "residential", "--display", desktop, "--size", "320x180"});
    ASSERT_TRUE(none.display);
    const vec3 seated = none.display->config.default_head;
    EXPECT_EQ(none.session.actions.head.position, seated);
    EXPECT_EQ(drawn.session.actions.head.position, seated);
    EXPECT_TRUE(none.training->game->show_held_extinguisher());
    EXPECT_TRUE(drawn.training->game->show_held_extinguisher());
}

TEST(RunPlan, OneInputSource) {
    const RunPlan bot = plan({"--scenario", "residential", "--bot", "pass", "--no-render"});
    EXPECT_TRUE(std::holds_alternative<SimulatedInput>(bot.session.input));
    const RunPlan window = plan({"--window", "--no-vsync"});
    ASSERT_TRUE(std::holds_alternative<LiveInput>(window.session.input));
    EXPECT_TRUE(std::get<LiveInput>(window.session.input).devices.empty()) << "the window adds keyboard, mouse and gamepad itself";
    const RunPlan live = plan({"--window", "--devices", "gpio.extinguisher,kinect.0", "--head-source", "kinect"});
    const auto& l = std::get<LiveInput>(live.session.input);
    EXPECT_EQ(l.devices, (std::vector<std::string>{"gpio.extinguisher", "kinect.0"}));
    EXPECT_EQ(l.track_heads.count("kinect.0"), 1u);
    EXPECT_EQ(live.session.actions.head.channel, "kinect.0.head");
}

TEST(RunPlan, AScriptedTraineeInAWindowKeepsItsSimulatedDevices) {
    const RunPlan p = plan({"--scenario", "residential", "--bot", "pass", "--window"});
    EXPECT_TRUE(std::holds_alternative<SimulatedInput>(p.session.input)) << "the window shows it; the bot plays it";
    ASSERT_TRUE(p.session.render);
    EXPECT_TRUE(p.session.render->window);
}

TEST(RunPlan, AReplayTakesItsRecordedSessionUnlessToldOtherwise) {
    // Record a short bot session, then plan its replay.
    const auto dir = test::output_dir("run-plan-replay");
    const std::string file = (dir / "s.mcap").string();
    {
        RunPlan rec = plan({"--scenario", "residential", "--bot", "pass", "--no-render", "--seed", "7", "--seconds", "1", "--record", file,
                            "--trainee", "t-1", "--out", (dir / "rec").string()});
        Session(rec.session).run();
    }
    const RunPlan p = plan({"--replay", file, "--no-render"});
    ASSERT_TRUE(std::holds_alternative<ReplayInput>(p.session.input));
    EXPECT_EQ(p.session.seed, 7u);
    EXPECT_EQ(p.recorded.trainee, "t-1");
    ASSERT_TRUE(p.training) << "the recording names its scenario";
    EXPECT_TRUE(std::get<ReplayInput>(p.session.input).options.session_time);
    EXPECT_EQ(plan({"--replay", file, "--no-render", "--seed", "3"}).session.seed, 3u);
    EXPECT_TRUE(std::holds_alternative<ReplayInput>(plan({"--replay", file, "--window"}).session.input)) << "a window shows the replay";
    // Its training record: only when asked for, from the recording's trainee.
    EXPECT_FALSE(p.records);
    const RunPlan kept = plan({"--replay", file, "--no-render", "--records", (dir / "r.sqlite").string()});
    ASSERT_TRUE(kept.records);
    EXPECT_EQ(kept.records->source, "replay");
    EXPECT_EQ(kept.trainee, "t-1");
}

TEST(RunPlan, WhichSessionsAddATrainingRecord) {
    const RunPlan bot = plan({"--scenario", "residential", "--bot", "pass", "--no-render"});
    ASSERT_TRUE(bot.records);
    EXPECT_EQ(bot.records->source, "bot");
    EXPECT_EQ(bot.records->file, RecordStore::default_path());
    const RunPlan live = plan({"--scenario", "residential", "--window", "--records", "x.sqlite"});
    ASSERT_TRUE(live.records);
    EXPECT_EQ(live.records->source, "live");
    EXPECT_EQ(live.records->file, "x.sqlite");
    EXPECT_FALSE(plan({"--scenario", "residential", "--bot", "pass", "--no-render", "--no-records"}).records);
    EXPECT_FALSE(plan({"--scenario", "residential", "--no-render"}).records) << "no one plays it";
    EXPECT_FALSE(plan({"--no-render", "--records", "x.sqlite"}).records) << "a scene is no training";
    EXPECT_THROW(parse({"--records", "x.sqlite", "--no-records"}), cli::UsageError);
    EXPECT_THROW(plan({"--scenario", "residential", "--bot", "pass", "--no-render", "--trainee", "Anna Schmidt"}), RecordError)
        << "a real name is refused without --record too";
}

TEST(RunReport, TheTextSummaryEndsWithTheStateHash) {
    const auto dir = test::output_dir("run-report");
    const RunPlan p = plan({"--no-render", "--seconds", "0.5", "--out", dir.string()});
    Session session(p.session);
    const SessionResult r = session.run();
    std::ostringstream text, json;
    EXPECT_EQ(report_run(p, session, r, false, text), 0);
    EXPECT_EQ(last_line(text.str()), "state-hash: " + hex64(r.state_hash).substr(2));
    EXPECT_EQ(report_run(p, session, r, true, json), 0);
    const Json j = Json::parse(json.str());
    EXPECT_EQ(j["state_hash"], hex64(r.state_hash));
    EXPECT_EQ(load_json_file(dir / "summary.json").root["state_hash"], j["state_hash"]);
}

}  // namespace cave
