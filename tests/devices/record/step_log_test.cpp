// The step log of a live session's recording (cave/record/step_log.hpp): its records, how a
// recording's log places samples in steps, and what a damaged log still says.
#include <gtest/gtest.h>

#include "cave/hal/device_hub.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/sample_codec.hpp"
#include "cave/record/session_recorder.hpp"
#include "cave/record/step_log.hpp"
#include "test_paths.hpp"

using namespace cave;

TEST(StepLog, RecordsRoundTripAndBrokenOnesAreNamed) {
    StepRecord a;
    a.step_end = 1'230'000'000;
    a.digest = 0x0123456789abcdefull;
    a.delivered = {{3, 17}, {9, 4'000'000'000u}};
    std::vector<std::uint8_t> bytes;
    encode_step_record(a, bytes);
    StepRecord b;
    std::string error;
    ASSERT_TRUE(decode_step_record(bytes, b, error)) << error;
    EXPECT_EQ(b.step_end, a.step_end);
    EXPECT_EQ(b.digest, a.digest);
    EXPECT_EQ(b.delivered, a.delivered);
    for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
        EXPECT_FALSE(decode_step_record(std::span(bytes.data(), cut), b, error)) << cut;
        EXPECT_NE(error.find("session/steps"), std::string::npos) << error;
    }
    bytes.push_back(0);
    EXPECT_FALSE(decode_step_record(bytes, b, error)) << "a byte too many";
}

namespace {
struct Stream : Device {
    std::string id() const override { return "pad.0"; }
    std::vector<StreamInfo> streams() const override { return {{"buttons", SampleKind::buttons, 100, ""}, {"stick", SampleKind::axes, 100, ""}}; }
    bool connect(std::string&) override { return true; }
    void disconnect() override {}
    bool threaded() const override { return false; }
    ReadResult read(SampleSink&, Nanoseconds, Nanoseconds) override { return {}; }
};
}  // namespace

// Samples logged in steps come out of a replay in those steps -- whatever their host times
// say -- with their recorded host times; past the log's end, nothing comes.
TEST(StepLog, AReplayDeliversEachSampleInItsLoggedStep) {
    const auto file = test::output_dir("step_log_replay") / "steps.mcap";
    {
        ManualTimeSource clock;
        DeviceHub hub(clock);
        hub.add(std::make_unique<Stream>());
        SessionRecorder rec(file, hub.streams(), SessionMetadata{});
        rec.keep_step_log();
        auto sample = [&](std::uint16_t stream, std::uint32_t seq, Nanoseconds host) {
            Sample s;
            s.stream = stream;
            s.kind = stream == 0 ? SampleKind::buttons : SampleKind::axes;
            s.sequence = seq;
            s.host_time = host;
            s.device_time = -1;
            rec.record(s, hub.depth_pool());
        };
        // Step 1 (ends 10 ms) delivered buttons 0-1, step 2 nothing, step 3 buttons 2 and stick 0;
        // then buttons 3 was recorded but its step's log record never made it (a crash).
        sample(0, 0, 5'000'000'000), sample(0, 1, 5'001'000'000);
        const std::pair<std::uint16_t, std::uint32_t> first[] = {{0, 1}};
        rec.record_step(10'000'000, 5'002'000'000, 11, first);
        rec.record_step(20'000'000, 5'012'000'000, 22, {});
        sample(0, 2, 5'013'000'000), sample(1, 0, 5'014'000'000);
        const std::pair<std::uint16_t, std::uint32_t> third[] = {{0, 2}, {1, 0}};
        rec.record_step(30'000'000, 5'022'000'000, 33, third);
        sample(0, 3, 5'023'000'000);
    }
    auto reader = std::make_shared<const McapReader>(file);
    const auto log = StepLog::read(*reader);
    ASSERT_NE(log, nullptr);
    EXPECT_EQ(log->steps(), 3u);
    EXPECT_EQ(log->covered_until(), 30'000'000);
    ASSERT_NE(log->step(20'000'000), nullptr);
    EXPECT_EQ(log->step(20'000'000)->digest, 22u);
    EXPECT_EQ(log->step(25'000'000), nullptr);
    EXPECT_EQ(recorded_devices(*reader), std::vector<std::string>{"pad.0"}) << "the log is not a device";

    ReplayOptions options;
    options.steps = log;
    ManualTimeSource clock;
    DeviceHub hub(clock);
    for (auto& d : replay_devices(reader, options)) hub.add(std::move(d));
    hub.start();
    std::vector<std::vector<std::pair<std::uint16_t, std::uint32_t>>> per_step;
    std::vector<Nanoseconds> host_times;
    for (Nanoseconds end = 10'000'000; end <= 50'000'000; end += 10'000'000) {
        clock.set(end);
        hub.poll(end);
        per_step.emplace_back();
        hub.drain([&](const Sample& s) {
            per_step.back().emplace_back(s.stream, s.sequence);
            host_times.push_back(s.host_time);
        });
    }
    using V = std::vector<std::pair<std::uint16_t, std::uint32_t>>;
    EXPECT_EQ(per_step[0], (V{{0, 0}, {0, 1}}));
    EXPECT_EQ(per_step[1], V{});
    EXPECT_EQ(per_step[2], (V{{0, 2}, {1, 0}}));
    EXPECT_EQ(per_step[3], V{}) << "buttons 3 is past the log's end";
    EXPECT_EQ(host_times.front(), 5'000'000'000) << "the recorded host time";
    EXPECT_TRUE(hub.all_finished());
}

TEST(StepLog, RecordingsWithoutOneHaveNone) {
    const auto file = test::output_dir("step_log_none") / "none.mcap";
    {
        ManualTimeSource clock;
        DeviceHub hub(clock);
        hub.add(std::make_unique<Stream>());
        SessionRecorder rec(file, hub.streams(), SessionMetadata{});
    }
    EXPECT_EQ(StepLog::read(McapReader(file)), nullptr);
}
