// Recording and replay end to end: every sample kind survives the round trip, a replay
// presents the recorded devices with their streams, and lock-step replay is deterministic.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "cave/core/hash.hpp"
#include "cave/hal/device_hub.hpp"
#include "cave/hal/simulated_devices.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/sample_codec.hpp"
#include "cave/record/session_recorder.hpp"
#include "test_paths.hpp"

using namespace cave;

namespace {

// One device with a stream of every kind, emitting one of each per poll.
class EveryKindDevice final : public Device {
public:
    std::string id() const override { return "every.0"; }
    std::vector<StreamInfo> streams() const override {
        std::vector<StreamInfo> s;
        for (int k = 0; k < sample_kind_count; ++k) s.push_back({to_string(static_cast<SampleKind>(k)), static_cast<SampleKind>(k), 10, ""});
        return s;
    }
    bool connect(std::string&) override { return true; }
    void disconnect() override {}
    bool threaded() const override { return false; }
    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds) override {
        const auto f = static_cast<float>(n_);
        for (int k = 0; k < sample_kind_count; ++k) {
            Sample s;
            s.device_time = k % 2 ? now + 123 : -1;
            switch (static_cast<SampleKind>(k)) {
                case SampleKind::buttons: s.data.buttons = 0x80000001u + n_; break;
                case SampleKind::axes:
                    s.data.axes.count = 3;
                    s.data.axes.value[0] = -1.0f, s.data.axes.value[1] = 0.5f * f, s.data.axes.value[2] = 1e-7f;
                    break;
                case SampleKind::vector: s.data.vector = {f, -f, 9.81f}; break;
                case SampleKind::ir_dots:
                    s.data.ir.count = 2;
                    s.data.ir.dot[0] = {100, 200, 3};
                    s.data.ir.dot[1] = {1023, 767, f};
                    break;
                case SampleKind::pose: s.data.pose = {{0.1f, 1.6f, f}, {0, 0.38268343f, 0, 0.92387953f}, 0.75f}; break;
                case SampleKind::depth_frame: {
                    const DepthFrameHandle h = sink.depth_pool().acquire();
                    DepthFrame& d = sink.depth_pool().frame(h);
                    d.intrinsics = {525, 526, 319.5f, 239.5f};
                    if (n_ % 2)
                        d.intrinsics.k1 = -0.21f, d.intrinsics.k2 = 0.07f, d.intrinsics.p1 = 0.001f, d.intrinsics.p2 = -0.002f,
                        d.intrinsics.k3 = 0.01f;
                    for (std::size_t i = 0; i < d.depth_mm.size(); ++i) d.depth_mm[i] = static_cast<std::uint16_t>(i * 7 + n_);
                    s.data.depth = h;
                    break;
                }
                case SampleKind::gpio_event: s.data.gpio = {17, static_cast<std::uint8_t>(n_ % 2)}; break;
                case SampleKind::raw_bytes: {
                    const std::uint8_t report[22] = {0x33, 0x00, 0x08, 0x80, 0x82, 0x99, static_cast<std::uint8_t>(n_)};
                    s.set_raw_bytes(report);
                    break;
                }
            }
            sink.emit(static_cast<std::uint16_t>(k), s);
        }
        ++n_;
        return {};
    }
    std::uint32_t n_ = 0;
};

// A digest of everything a sample carries, depth pixels included.
std::uint64_t digest(const Sample& s, const DepthFramePool& pool) {
    std::vector<std::uint8_t> payload;
    encode_sample(s, pool, payload);
    StateHasher h;
    h.value(s.stream).value(static_cast<std::uint8_t>(s.kind)).value(s.sequence).value(s.host_time).value(s.device_time);
    h.bytes(payload.data(), payload.size());
    return h.digest();
}

HubOptions small_frames() {
    HubOptions o;
    o.depth_width = 32;
    o.depth_height = 24;
    return o;
}

}  // namespace

TEST(RecordReplay, EverySampleKindRoundTrips) {
    const auto path = test::output_dir("record_every_kind") / "every.mcap";
    std::vector<std::uint64_t> recorded;
    {
        ManualTimeSource clock;
        DeviceHub hub(clock, small_frames());
        hub.add(std::make_unique<EveryKindDevice>());
        hub.start();
        SessionMetadata meta;
        meta.scenario = "kitchen";
        meta.seed = 42;
        meta.trainee = "trainee-17";
        meta.config_hashes["display"] = "0xabc";
        McapWriterOptions o;
        o.sync = false;
        SessionRecorder rec(path, hub.streams(), meta, o);
        for (Nanoseconds t = 0; t < 1'000'000'000; t += 100'000'000) {
            clock.set(t);
            hub.poll(t);
            hub.drain([&](const Sample& s) {
                rec.record(s, hub.depth_pool());
                recorded.push_back(digest(s, hub.depth_pool()));
            });
        }
    }
    ASSERT_EQ(recorded.size(), 10u * sample_kind_count);
    auto reader = std::make_shared<const McapReader>(path);
    EXPECT_TRUE(reader->intact());
    const SessionMetadata meta = recorded_session(*reader);
    EXPECT_EQ(meta.scenario, "kitchen");
    EXPECT_EQ(meta.seed, 42u);
    EXPECT_EQ(meta.trainee, "trainee-17");
    EXPECT_EQ(meta.config_hashes.at("display"), "0xabc");
    EXPECT_EQ(recorded_devices(*reader), std::vector<std::string>{"every.0"});

    ManualTimeSource clock;
    DeviceHub hub(clock, small_frames());
    auto devices = replay_devices(reader);
    ASSERT_EQ(devices.size(), 1u);
    ASSERT_EQ(devices[0]->streams().size(), static_cast<std::size_t>(sample_kind_count));
    hub.add(std::move(devices[0]));
    hub.start();
    std::vector<std::uint64_t> replayed;
    for (Nanoseconds t = 0; t < 1'000'000'000; t += 100'000'000) {
        hub.poll(t);
        hub.drain([&](const Sample& s) { replayed.push_back(digest(s, hub.depth_pool())); });
    }
    hub.poll(2'000'000'000);
    EXPECT_TRUE(hub.all_finished());
    EXPECT_EQ(replayed, recorded);  // the same samples at the same times with the same sequence numbers
}

// A pinhole camera's frame keeps the first layout (old recordings and new ones alike); a
// calibrated lens adds its five coefficients, which come back exactly.
TEST(SampleCodec, DepthFramesCarryTheLensOnlyWhenItIsDistorted) {
    DepthFramePool pool(2, 4, 3);
    Sample s;
    s.kind = SampleKind::depth_frame;
    s.data.depth = pool.acquire();
    DepthFrame& f = pool.frame(s.data.depth);
    f.intrinsics = {5.0f, 6.0f, 1.5f, 1.0f};
    std::vector<std::uint8_t> payload;
    encode_sample(s, pool, payload);
    EXPECT_EQ(payload.size(), 1u + 8u + 16u + 4u * 3u * 2u);
    f.intrinsics.k1 = -0.2f, f.intrinsics.p2 = 0.003f;
    encode_sample(s, pool, payload);
    ASSERT_EQ(payload.size(), 1u + 8u + 16u + 20u + 4u * 3u * 2u);
    Sample back;
    std::string error;
    ASSERT_TRUE(decode_sample(SampleKind::depth_frame, payload, back, pool, error)) << error;
    const DepthIntrinsics& k = pool.frame(back.data.depth).intrinsics;
    EXPECT_EQ(k.fx, 5.0f);
    EXPECT_EQ(k.k1, -0.2f);
    EXPECT_EQ(k.p2, 0.003f);
    EXPECT_EQ(k.k2, 0.0f);
    // Neither layout's length: refused, saying why.
    payload.resize(payload.size() - 8);
    EXPECT_FALSE(decode_sample(SampleKind::depth_frame, payload, back, pool, error));
    EXPECT_NE(error.find("does not match"), std::string::npos) << error;
}

TEST(RecordReplay, PseudonymsOnly) {
    EXPECT_NO_THROW(validate_pseudonym("trainee-17"));
    EXPECT_THROW(validate_pseudonym("Anna Schmidt"), RecordError);
    EXPECT_THROW(validate_pseudonym(""), RecordError);
    const auto path = test::output_dir("record_pseudonym") / "x.mcap";
    SessionMetadata meta;
    meta.trainee = "Max Mustermann";
    EXPECT_THROW(SessionRecorder(path, {}, meta), RecordError);
}

TEST(RecordReplay, SimulatedSessionReplaysLockStepTheSameEveryTime) {
    const auto path = test::output_dir("record_simulated") / "sim.mcap";
    std::vector<std::uint64_t> recorded;
    {
        ManualTimeSource clock(5'000'000'000);  // the host clock does not start at zero
        DeviceHub hub(clock);
        for (const auto& name : simulated_device_names()) hub.add(make_simulated_device(name, 7));
        hub.start();
        McapWriterOptions o;
        o.sync = false;
        o.compression = Compression::zstd;
        SessionRecorder rec(path, hub.streams(), {}, o);
        for (Nanoseconds t = 5'000'000'000; t < 8'000'000'000; t += 10'000'000) {
            clock.set(t);
            hub.poll(t);
            hub.drain([&](const Sample& s) {
                rec.record(s, hub.depth_pool());
                Sample relative = s;
                relative.host_time -= 5'000'000'000;
                recorded.push_back(digest(relative, hub.depth_pool()));
            });
        }
    }
    auto reader = std::make_shared<const McapReader>(path);
    ASSERT_TRUE(reader->intact());
    const auto replay_hash = [&](Nanoseconds start) {
        ManualTimeSource clock(start);
        DeviceHub hub(clock);
        for (auto& d : replay_devices(reader)) hub.add(std::move(d));
        hub.start();
        std::vector<std::uint64_t> replayed;
        for (Nanoseconds t = start; !hub.all_finished(); t += 10'000'000) {
            hub.poll(t);
            // Host times are the replay's own; relative to its start they match the recording.
            hub.drain([&](const Sample& s) {
                Sample relative = s;
                relative.host_time -= start;
                replayed.push_back(digest(relative, hub.depth_pool()));
            });
        }
        return replayed;
    };
    for (Nanoseconds start : {Nanoseconds{0}, Nanoseconds{123'456'789}}) {
        const auto replayed = replay_hash(start);
        ASSERT_EQ(replayed.size(), recorded.size());
        for (std::size_t i = 0; i < recorded.size(); ++i) ASSERT_EQ(replayed[i], recorded[i]) << "sample " << i << " of " << recorded.size();
    }
}

namespace {

std::shared_ptr<const McapReader> head_recording(const std::string& name) {
    const auto path = test::output_dir(name) / "head.mcap";
    ManualTimeSource clock;
    DeviceHub hub(clock);
    hub.add(make_simulated_device("head.0", 3));
    hub.start();
    McapWriterOptions o;
    o.sync = false;
    {
        SessionRecorder rec(path, hub.streams(), {}, o);
        for (Nanoseconds t = 0; t <= 1'000'000'000; t += 10'000'000) {  // 1 s at 30 Hz: 31 poses
            clock.set(t);
            hub.poll(t);
            hub.drain([&](const Sample& s) { rec.record(s, hub.depth_pool()); });
        }
    }
    return std::make_shared<const McapReader>(path);
}

}  // namespace

TEST(Replay, ManualSteppingDeliversOneSampleAPoll) {
    auto reader = head_recording("replay_manual");
    ManualTimeSource clock;
    DeviceHub hub(clock);
    ReplayOptions o;
    o.pacing = ReplayPacing::manual;
    hub.add(std::make_unique<ReplayDevice>(reader, "head.0", o));
    hub.start();
    std::vector<std::uint32_t> seq;
    std::vector<Nanoseconds> times;
    for (int i = 0; i < 5; ++i) {
        hub.poll(0);  // the clock does not move: stepping is by poll
        hub.drain([&](const Sample& s) {
            seq.push_back(s.sequence);
            times.push_back(s.host_time);
        });
    }
    EXPECT_EQ(seq, (std::vector<std::uint32_t>{0, 1, 2, 3, 4}));
    EXPECT_EQ(times[4] - times[0], 4 * 33'333'333);  // the recorded spacing is kept in the time stamps
}

TEST(Replay, SeekSkipsAndLoopStartsOver) {
    auto reader = head_recording("replay_seek");
    {
        ManualTimeSource clock;
        DeviceHub hub(clock);
        ReplayOptions o;
        o.skip = 500'000'000;  // seek to 0.5 s
        hub.add(std::make_unique<ReplayDevice>(reader, "head.0", o));
        hub.start();
        std::vector<std::uint32_t> seq;
        for (Nanoseconds t = 0; !hub.all_finished(); t += 10'000'000) {
            hub.poll(t);
            hub.drain([&](const Sample& s) { seq.push_back(s.sequence); });
        }
        ASSERT_FALSE(seq.empty());
        EXPECT_EQ(seq.front(), 16u);  // the first pose at or after 0.5 s (pose 15 is at 0.49999999 s)
        EXPECT_EQ(seq.back(), 30u);
    }
    {
        ManualTimeSource clock;
        DeviceHub hub(clock);
        ReplayOptions o;
        o.loop = true;
        hub.add(std::make_unique<ReplayDevice>(reader, "head.0", o));
        hub.start();
        std::size_t n = 0, laps = 0;
        Nanoseconds last = -1;
        for (Nanoseconds t = 0; t <= 3'500'000'000; t += 10'000'000) {
            hub.poll(t);
            hub.drain([&](const Sample& s) {
                ++n;
                if (s.sequence == 0) ++laps;
                EXPECT_GT(s.host_time, last);
                last = s.host_time;
            });
        }
        EXPECT_FALSE(hub.all_finished());
        EXPECT_EQ(laps, 4u);  // laps of 1.1 s: at 0, 1.1, 2.2 and 3.3 s
        EXPECT_GT(n, 3u * 31u);
    }
}

TEST(Replay, RealTimePacingFollowsASteadyClock) {
    auto reader = head_recording("replay_real_time");
    SteadyTimeSource clock;
    DeviceHub hub(clock);
    hub.add(std::make_unique<ReplayDevice>(reader, "head.0"));
    hub.start();
    const Nanoseconds start = clock.now();
    Nanoseconds last_poll = start;
    std::size_t n = 0;
    while (clock.now() - start < 200'000'000) {  // 0.2 s of a 1 s recording
        last_poll = clock.now();
        hub.poll(last_poll);
        hub.drain([&](const Sample&) { ++n; });
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    // What had come due by the last poll -- not the whole file at once -- however slow the machine.
    const auto due = static_cast<std::size_t>((last_poll - start) / 33'333'333) + 1;
    EXPECT_GE(n + 1, due);
    EXPECT_LE(n, due + 1);
    EXPECT_LT(n, 31u);
}
