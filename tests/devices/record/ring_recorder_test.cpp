// Ring-buffer capture (ring_recorder.hpp): exactly the last N seconds, bounded in bytes,
// written out as a recording of its own as often as asked.
#include <gtest/gtest.h>

#include "cave/hal/depth_frame_pool.hpp"
#include "cave/record/mcap_reader.hpp"
#include "cave/record/ring_recorder.hpp"
#include "test_paths.hpp"

using namespace cave;

namespace {

std::vector<HubStream> one_pose_stream() {
    HubStream s;
    s.device = "head.0";
    s.info = StreamInfo{"pose", SampleKind::pose, 100.0, "m"};
    return {s};
}

Sample pose_at(std::uint32_t i) {
    Sample s;
    s.stream = 0;
    s.kind = SampleKind::pose;
    s.sequence = i;
    s.host_time = Nanoseconds{i} * 10'000'000;  // 100 Hz
    s.data.pose.position[1] = 1.6f;
    return s;
}

}  // namespace

TEST(RingRecorder, KeepsExactlyTheLastSecondsAndWritesThemAsARecording) {
    const auto dir = test::output_dir("ring_recorder");
    DepthFramePool pool(1, 4, 4);
    RingRecorder ring(one_pose_stream(), SessionMetadata{}, McapWriterOptions{}, 2'000'000'000, 64u << 20);
    const std::string config = R"({"id": "head.0"})";
    ring.attach("devices/head.json", "application/json", std::span(reinterpret_cast<const std::uint8_t*>(config.data()), config.size()));
    for (std::uint32_t i = 0; i <= 1000; ++i) ring.record(pose_at(i), pool);  // 0 .. 10 s
    EXPECT_EQ(ring.samples(), 201u);  // 8.00 .. 10.00 s
    EXPECT_EQ(ring.span(), 2'000'000'000);
    const auto first = ring_file(dir / "ring.mcap", 1);
    EXPECT_EQ(first.filename(), "ring-0001.mcap");
    ring.keep(first);
    const McapReader r(first);
    EXPECT_TRUE(r.intact());
    std::vector<std::uint32_t> sequences;
    r.for_each_message([&](const McapMessage& m) { sequences.push_back(m.sequence); });
    ASSERT_EQ(sequences.size(), 201u);
    EXPECT_EQ(sequences.front(), 800u);
    EXPECT_EQ(sequences.back(), 1000u);
    ASSERT_EQ(r.attachments().size(), 1u);
    EXPECT_EQ(r.attachments()[0].name, "devices/head.json");
    // The ring keeps going: a second keep later holds the newer window.
    for (std::uint32_t i = 1001; i <= 1100; ++i) ring.record(pose_at(i), pool);
    ring.keep(ring_file(dir / "ring.mcap", 2));
    std::uint32_t first_sequence = 0;
    bool seen = false;
    McapReader(ring_file(dir / "ring.mcap", 2)).for_each_message([&](const McapMessage& m) {
        if (!seen) first_sequence = m.sequence, seen = true;
    });
    EXPECT_EQ(first_sequence, 900u);
}

TEST(RingRecorder, TheMemoryBoundCutsTheWindowShortAndSaysSo) {
    DepthFramePool pool(1, 4, 4);
    RingRecorder ring(one_pose_stream(), SessionMetadata{}, McapWriterOptions{}, 60'000'000'000, 20'000);
    for (std::uint32_t i = 0; i < 1000; ++i) ring.record(pose_at(i), pool);
    EXPECT_LE(ring.bytes(), 20'000u);
    EXPECT_GT(ring.dropped_for_bytes(), 0u);
    EXPECT_LT(ring.span(), 10'000'000'000);  // far less than the 60 s asked for
    EXPECT_GT(ring.samples(), 10u);
}
