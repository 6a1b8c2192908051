// A live session's recording replays as the same session, step for step: its step log says
// which fixed step delivered each sample, since on the host clock that depends on when the
// step ran. And a live session resumes from its own (possibly truncated) recording.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "cave/input/action_map.hpp"
#include "cave/record/mcap_rewrite.hpp"
#include "cave/record/step_log.hpp"
#include "cave/session/session_input.hpp"
#include "test_paths.hpp"

namespace cave {

namespace {

// A head tracker on the host clock that reports in bursts (0-2 poses per poll), so which
// step delivers a pose depends on the moment the step polls -- as with real drivers,
// whose reports arrive on their own threads.
class BurstyHeadTracker final : public Device {
public:
    std::string id() const override { return "head.0"; }
    std::vector<StreamInfo> streams() const override { return {{"pose", SampleKind::pose, 60.0, "m"}}; }
    bool connect(std::string&) override { return true; }
    void disconnect() override {}
    bool threaded() const override { return false; }
    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds) override {
        const int burst = static_cast<int>((now / 1'000'000) % 3);  // from the host clock: differs run to run
        for (int i = 0; i < burst; ++i, ++n_) {
            Sample s;
            s.device_time = -1;
            s.data.pose = {{0.01f * static_cast<float>(n_ % 50), 1.7f, 0.0f}, {0, 0, 0, 1}, 1.0f};
            sink.emit(0, s);
        }
        return {};
    }

private:
    std::uint32_t n_ = 0;
};

ActionMapConfig actions() { return load_action_map(test::content("input/default.json")); }

std::vector<std::unique_ptr<Device>> tracker() {
    std::vector<std::unique_ptr<Device>> d;
    d.push_back(std::make_unique<BurstyHeadTracker>());
    return d;
}

constexpr Nanoseconds step = 10'000'000;
constexpr int steps = 120;

// Steps a session as a real-time loop would: steps late by a varying part of a millisecond.
std::vector<std::uint64_t> run_live(SessionInput& in, int from, int to) {
    std::vector<std::uint64_t> digests;
    for (int k = from; k <= to; ++k) {
        std::this_thread::sleep_for(std::chrono::microseconds(300 + 700 * (k % 4)));
        in.step(k * step, 0.01);
        digests.push_back(in.digest());
    }
    return digests;
}

std::vector<std::uint64_t> run_lockstep(SessionInput& in, int from, int to) {
    std::vector<std::uint64_t> digests;
    for (int k = from; k <= to; ++k) {
        in.step(k * step, 0.01);
        digests.push_back(in.digest());
    }
    return digests;
}

McapWriterOptions small_chunks() {
    McapWriterOptions o;
    o.chunk_span = 20'000'000;  // several chunks in the session, so a cut leaves some whole
    o.sync = false;
    return o;
}

struct LiveSession {
    std::filesystem::path file;
    std::vector<std::uint64_t> digests;  // after each step
    std::uint64_t samples = 0;
};

LiveSession record_live(const std::string& name) {
    LiveSession live;
    const auto dir = test::output_dir(name);
    live.file = dir / "live.mcap";
    auto in = SessionInput::live(tracker(), actions());
    in->record_to(live.file, SessionMetadata{}, small_chunks());
    live.digests = run_live(*in, 1, steps);
    live.samples = in->samples();
    in->finish_recording();
    return live;
}

}  // namespace

TEST(LiveReplay, TheStepLogReplaysTheLiveSessionBitForBit) {
    const LiveSession live = record_live("live_replay_exact");
    ASSERT_GT(live.samples, 60u);
    auto reader = std::make_shared<const McapReader>(live.file);
    const auto log = StepLog::read(*reader);
    ASSERT_NE(log, nullptr) << "a live session's recording keeps a step log";
    EXPECT_EQ(log->steps(), static_cast<std::size_t>(steps));
    EXPECT_EQ(log->covered_until(), steps * step);

    ReplayOptions options;
    options.steps = log;
    auto replay = SessionInput::replay(reader, actions(), options);
    EXPECT_EQ(run_lockstep(*replay, 1, steps), live.digests) << "every step delivers what it delivered live";
    EXPECT_EQ(replay->samples(), live.samples);
    EXPECT_EQ(replay->step_check().checked, static_cast<std::uint64_t>(steps));
    EXPECT_EQ(replay->step_check().mismatched, 0u);

    // By the samples' times alone (what replays did before the log), the session is another.
    auto by_time = SessionInput::replay(reader, actions());
    EXPECT_NE(run_lockstep(*by_time, 1, steps).back(), live.digests.back());
}

TEST(LiveReplay, AReplayThatLeavesTheRecordedSessionIsCaught) {
    const LiveSession live = record_live("live_replay_mismatch");
    auto reader = std::make_shared<const McapReader>(live.file);
    ReplayOptions options;
    options.steps = StepLog::read(*reader);
    ActionMapConfig other = actions();
    other.head.channel.clear();  // another action map: the same samples, another state (no tracked head)
    auto replay = SessionInput::replay(reader, other, options);
    run_lockstep(*replay, 1, steps);
    EXPECT_GT(replay->step_check().mismatched, 0u);
    EXPECT_GT(replay->step_check().first_mismatch, 0);
}

TEST(LiveReplay, AResumedSessionReplaysItsTruncatedRecordingThenGoesLive) {
    const LiveSession live = record_live("live_resume");
    // The job died: the file ends mid-chunk, with no summary.
    std::ifstream in(live.file, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    const auto cut = test::output_dir("live_resume_cut") / "cut.mcap";
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() * 6 / 10));
    auto reader = std::make_shared<const McapReader>(cut);
    ASSERT_FALSE(reader->intact());
    const auto log = StepLog::read(*reader);
    ASSERT_NE(log, nullptr);
    const int covered = static_cast<int>(log->covered_until() / step);
    ASSERT_GT(covered, 10);
    ASSERT_LT(covered, steps - 10);

    auto resumed = SessionInput::resume(reader, tracker(), actions());
    const auto again = test::output_dir("live_resume_again") / "again.mcap";
    resumed->record_to(again, SessionMetadata{}, small_chunks());
    EXPECT_TRUE(resumed->catching_up());
    const auto replayed = run_lockstep(*resumed, 1, covered);
    EXPECT_EQ(replayed, std::vector<std::uint64_t>(live.digests.begin(), live.digests.begin() + covered))
        << "up to the recording's end the resumed session is the one that died";
    EXPECT_EQ(resumed->step_check().checked, static_cast<std::uint64_t>(covered));
    EXPECT_EQ(resumed->step_check().mismatched, 0u);
    run_live(*resumed, covered + 1, steps);
    EXPECT_FALSE(resumed->catching_up()) << "the live devices took over";
    const std::uint64_t final_digest = resumed->digest();
    resumed->finish_recording();

    // The resumed session's own recording is the whole session: it replays to the same end.
    auto whole = std::make_shared<const McapReader>(again);
    ReplayOptions options;
    options.steps = StepLog::read(*whole);
    ASSERT_NE(options.steps, nullptr);
    EXPECT_EQ(options.steps->steps(), static_cast<std::size_t>(steps));
    auto replay = SessionInput::replay(whole, actions(), options);
    EXPECT_EQ(run_lockstep(*replay, 1, steps).back(), final_digest);
    EXPECT_EQ(replay->step_check().mismatched, 0u);
}

TEST(LiveReplay, ResumeRefusesARecordingItCannotContinue) {
    // Not a live session's (no step log): a simulated one.
    const auto dir = test::output_dir("live_resume_refused");
    {
        auto in = SessionInput::simulated(tracker(), actions());
        in->record_to(dir / "simulated.mcap", SessionMetadata{}, small_chunks());
        run_lockstep(*in, 1, 5);
        in->finish_recording();
    }
    auto simulated = std::make_shared<const McapReader>(dir / "simulated.mcap");
    try {
        SessionInput::resume(simulated, tracker(), actions());
        FAIL() << "resumed without a step log";
    } catch (const RecordError& e) {
        EXPECT_NE(std::string(e.what()).find("simulated.mcap"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("step"), std::string::npos) << e.what();
    }
    // Other devices than the recording's.
    const LiveSession live = record_live("live_resume_refused_devices");
    auto reader = std::make_shared<const McapReader>(live.file);
    try {
        SessionInput::resume(reader, {}, actions());
        FAIL() << "resumed without the recorded devices";
    } catch (const RecordError& e) {
        EXPECT_NE(std::string(e.what()).find("head.0/pose"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--devices"), std::string::npos) << e.what();
    }
}

namespace {

// The action map's state after each step (what the game sees), replayed by a step log.
std::vector<std::uint64_t> action_states(const std::filesystem::path& file, int from, int to) {
    auto reader = std::make_shared<const McapReader>(file);
    ReplayOptions options;
    options.steps = StepLog::read(*reader);
    auto replay = SessionInput::replay(reader, actions(), options);
    std::vector<std::uint64_t> states;
    for (int k = from; k <= to; ++k) {
        replay->step(k * step, 0.01);
        states.push_back(replay->actions().state_hash());
    }
    EXPECT_EQ(replay->step_check().mismatched, 0u) << file;
    return states;
}

}  // namespace

TEST(LiveReplay, ACutRecordingReplaysFromItsStartAsTheFullOneDidFromThere) {
    const LiveSession live = record_live("live_cut");
    const McapReader full(live.file);
    const auto out = test::output_dir("live_cut_out") / "cut.mcap";
    McapCutOptions cut;
    cut.from = 40 * step;
    cut.to = 100 * step;
    const McapCutResult r = cut_recording(full, out, cut);
    EXPECT_EQ(r.clock, "steps");
    EXPECT_EQ(r.state_messages, 1u);  // the head's last pose before the cut
    const McapReader in(out);
    ASSERT_TRUE(in.intact());
    const auto log = StepLog::read(in);
    ASSERT_NE(log, nullptr);
    EXPECT_EQ(log->steps(), 60u);
    EXPECT_EQ(log->covered_until(), 60 * step);
    // Step k of the cut is step 40 + k of the full recording: the same action-map state.
    const auto whole = action_states(live.file, 1, steps);
    const auto part = action_states(out, 1, 60);
    const std::vector<std::uint64_t> same(whole.begin() + 40, whole.begin() + 100);
    EXPECT_EQ(part, same);
    // Its digests are not known, so nothing is checked (and nothing is said to differ).
    auto reader = std::make_shared<const McapReader>(out);
    ReplayOptions options;
    options.steps = StepLog::read(*reader);
    auto replay = SessionInput::replay(reader, actions(), options);
    run_lockstep(*replay, 1, 60);
    EXPECT_EQ(replay->step_check().checked, 0u);
}

TEST(LiveReplay, ACutOutsideTheRecordingIsRefusedNamingTheFileAndOption) {
    const LiveSession live = record_live("live_cut_bad");
    const McapReader full(live.file);
    const auto out = test::output_dir("live_cut_bad_out") / "cut.mcap";
    McapCutOptions cut;
    cut.from = 200 * step;  // the session was 120 steps
    try {
        cut_recording(full, out, cut);
        FAIL() << "a cut past the end was written";
    } catch (const RecordError& e) {
        EXPECT_NE(std::string(e.what()).find("--from"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(live.file.string()), std::string::npos) << e.what();
    }
    cut.from = 50 * step;
    cut.to = 50 * step;
    EXPECT_THROW(cut_recording(full, out, cut), RecordError);
    EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace cave
