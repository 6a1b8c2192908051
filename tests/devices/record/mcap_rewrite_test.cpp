// A recording written again (mcap_rewrite.hpp, `cave mcap recover|filter`): the streams
// kept keep every message with its sequence and times, the others are gone, and a live
// session's step log names the channels by their new ids.
#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "cave/record/mcap_reader.hpp"
#include "cave/record/mcap_rewrite.hpp"
#include "cave/record/mcap_writer.hpp"
#include "cave/record/step_log.hpp"
#include "test_paths.hpp"

using namespace cave;

namespace {

// Three device streams (ids 0, 1, 2) and a step log delivering each of them every step.
void write_live_session(const std::filesystem::path& file) {
    McapWriterOptions o;
    o.sync = false;
    o.chunk_span = 50'000'000;
    McapWriter w(file, o);
    const std::uint16_t a = w.add_channel(0, "wiimote.0/aim", "cave-sample-v1", {{"device", "wiimote.0"}});
    const std::uint16_t b = w.add_channel(0, "wiimote.0/hid", "cave-sample-v1", {{"device", "wiimote.0"}});
    const std::uint16_t c = w.add_channel(0, "head.0/pose", "cave-sample-v1", {{"device", "head.0"}});
    const std::string text = step_record_schema_text();
    const auto schema = w.add_schema(step_log_schema, step_log_encoding, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()));
    const std::uint16_t steps = w.add_channel(schema, step_log_topic, step_log_encoding);
    w.add_metadata("session", {{"clock", "host"}});
    std::vector<std::uint8_t> payload(8, 1), step_bytes;
    for (std::uint32_t i = 0; i < 100; ++i) {
        const Nanoseconds t = Nanoseconds{i + 1} * 10'000'000;
        for (const std::uint16_t ch : {a, b, c}) w.write(ch, i, t - 1000, t - 2000, payload);
        StepRecord step{t, 0x1234u + i, {{a, i}, {b, i}, {c, i}}};
        encode_step_record(step, step_bytes);
        w.write(steps, i, t, t, step_bytes);
    }
}

}  // namespace

TEST(McapRewrite, AFilterKeepsTheStreamsAskedForAndRenumbersTheStepLog) {
    const auto dir = test::output_dir("mcap_rewrite_filter");
    const auto in_file = dir / "live.mcap", out_file = dir / "filtered.mcap";
    write_live_session(in_file);
    const McapReader in(in_file);
    McapRewriteOptions options;
    options.keep = [](const McapChannel& c) { return c.topic != "wiimote.0/hid"; };
    const McapRewriteResult r = rewrite_recording(in, out_file, options);
    EXPECT_EQ(r.channels, 3u);  // aim, head, the step log
    EXPECT_EQ(r.messages, 300u);
    EXPECT_EQ(r.messages_dropped, 100u);
    EXPECT_EQ(r.step_records_rewritten, 100u);

    const McapReader out(out_file);
    EXPECT_TRUE(out.intact());
    std::vector<std::string> topics;
    for (const auto& [id, c] : out.channels()) topics.push_back(c.topic);
    EXPECT_EQ(topics, (std::vector<std::string>{"wiimote.0/aim", "head.0/pose", "session/steps"}));
    ASSERT_EQ(out.metadata().size(), 1u);
    EXPECT_EQ(out.metadata()[0].second.at("clock"), "host");
    // Every kept message as it was: the same sequence, times and bytes.
    using Kept = std::tuple<std::uint32_t, std::uint64_t, std::uint64_t, std::vector<std::uint8_t>>;
    auto head_messages = [](const McapReader& reader) {
        std::vector<Kept> kept;
        reader.for_each_message([&](const McapMessage& m) {
            if (reader.channels().at(m.channel_id).topic == "head.0/pose")
                kept.emplace_back(m.sequence, m.log_time, m.publish_time, std::vector<std::uint8_t>(m.data.begin(), m.data.end()));
        });
        return kept;
    };
    EXPECT_EQ(head_messages(out), head_messages(in));
    EXPECT_EQ(head_messages(out).size(), 100u);
    // head.0/pose was channel 2 and is 1 now: the step log says so, and delivers it in the same steps.
    const auto log_in = StepLog::read(in), log_out = StepLog::read(out);
    ASSERT_TRUE(log_in && log_out);
    EXPECT_EQ(log_out->steps(), 100u);
    EXPECT_EQ(log_out->undecodable(), 0u);
    for (std::uint32_t s : {0u, 41u, 99u}) {
        EXPECT_EQ(log_out->delivered_at(1, s), log_in->delivered_at(2, s)) << s;
        EXPECT_EQ(log_out->delivered_at(0, s), log_in->delivered_at(0, s)) << s;
    }
    EXPECT_FALSE(log_out->delivered_at(2, 0));  // the step log's own channel delivers nothing
}

TEST(McapRewrite, TheInputItselfIsRefusedAsTheOutput) {
    const auto file = test::output_dir("mcap_rewrite_same") / "live.mcap";
    write_live_session(file);
    const auto size = std::filesystem::file_size(file);
    const McapReader in(file);
    try {
        (void)rewrite_recording(in, file);
        FAIL() << "no error";
    } catch (const RecordError& e) {
        EXPECT_NE(std::string(e.what()).find("is an input itself"), std::string::npos) << e.what();
    }
    EXPECT_EQ(std::filesystem::file_size(file), size);
}

namespace {

// A second camera's recorder: one stream at 30 Hz, its own step log, times interleaving
// with write_live_session's.
void write_camera(const std::filesystem::path& file, const std::string& topic) {
    McapWriterOptions o;
    o.sync = false;
    McapWriter w(file, o);
    const std::uint16_t cam = w.add_channel(0, topic, "cave-sample-v1", {{"device", "kinect.1"}});
    const std::uint16_t steps = w.add_channel(0, step_log_topic, step_log_encoding);
    w.add_metadata("camera", {{"serial", "B00367"}});
    std::vector<std::uint8_t> payload(4, 7), step_bytes;
    for (std::uint32_t i = 0; i < 30; ++i) {
        const Nanoseconds t = Nanoseconds{i} * 33'333'333 + 5'000'000;
        w.write(cam, i, t, t, payload);
        encode_step_record(StepRecord{t, i, {{cam, i}}}, step_bytes);
        w.write(steps, i, t, t, step_bytes);
    }
}

}  // namespace

TEST(McapRewrite, AMergeHoldsEveryMessageOfBothOnceInLogTimeOrder) {
    const auto dir = test::output_dir("mcap_rewrite_merge");
    write_live_session(dir / "session.mcap");
    write_camera(dir / "camera.mcap", "kinect.1/depth");
    const McapReader a(dir / "session.mcap"), b(dir / "camera.mcap");
    const McapRewriteResult r = merge_recordings(a, b, dir / "merged.mcap");
    EXPECT_EQ(r.messages, 400u + 30u);
    EXPECT_EQ(r.messages_dropped, 30u);  // the camera's own step log
    const McapReader m(dir / "merged.mcap");
    EXPECT_TRUE(m.intact());
    std::vector<std::string> topics;
    for (const auto& [id, c] : m.channels()) topics.push_back(c.topic);
    EXPECT_EQ(topics, (std::vector<std::string>{"wiimote.0/aim", "wiimote.0/hid", "head.0/pose", "session/steps", "kinect.1/depth"}));
    ASSERT_EQ(m.metadata().size(), 2u);
    EXPECT_EQ(m.metadata()[1].second.at("serial"), "B00367");
    std::uint64_t last = 0, camera = 0;
    std::vector<std::uint32_t> camera_sequences;
    bool ordered = true;
    m.for_each_message([&](const McapMessage& msg) {
        ordered &= msg.log_time >= last;
        last = msg.log_time;
        if (m.channels().at(msg.channel_id).topic == "kinect.1/depth") ++camera, camera_sequences.push_back(msg.sequence);
    });
    EXPECT_TRUE(ordered);
    EXPECT_EQ(camera, 30u);
    for (std::uint32_t i = 0; i < camera_sequences.size(); ++i) EXPECT_EQ(camera_sequences[i], i);
    // The session's step log still places its own streams.
    const auto log = StepLog::read(m);
    ASSERT_TRUE(log);
    EXPECT_EQ(log->steps(), 100u);
    EXPECT_EQ(log->delivered_at(2, 7), StepLog::read(a)->delivered_at(2, 7));

    // Two recordings of one stream are refused, naming it.
    write_camera(dir / "same.mcap", "head.0/pose");
    try {
        (void)merge_recordings(a, McapReader(dir / "same.mcap"), dir / "refused.mcap");
        FAIL() << "no error";
    } catch (const RecordError& e) {
        EXPECT_NE(std::string(e.what()).find("has stream head.0/pose too"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(dir / "refused.mcap"));
}
