// libFuzzer target for the recording reader: any bytes, from a truncated session to a
// hostile file, must give a report or a RecordError -- never a crash, a hang or a read
// outside the buffer. Everything a replay does with a file is exercised: the scan, both
// message walks, decoding every message as the sample its channel says it is, and the
// step log of a live session.
// Build and run: tools/fuzz [seconds]   (clang with libFuzzer; see the script)
#include <nlohmann/json.hpp>

#include <cstdint>
#include <span>

#include "cave/hal/depth_frame_pool.hpp"
#include "cave/record/mcap_reader.hpp"
#include "cave/record/replay.hpp"
#include "cave/record/sample_codec.hpp"
#include "cave/record/step_log.hpp"
#include "mcap_mutator.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace cave;
    try {
        const McapReader reader(std::span<const std::uint8_t>(data, size), "fuzz.mcap");
        const std::vector<RecordedStream> streams = recorded_streams(reader);
        static DepthFramePool pool(2, 640, 480);
        std::size_t bytes = 0;
        reader.for_each_message([&](const McapMessage& m) {
            bytes += m.data.size();
            for (const RecordedStream& s : streams) {
                if (s.channel != m.channel_id) continue;
                Sample sample;
                std::string error;
                if (decode_sample(s.info.kind, m.data, sample, pool, error) && sample.kind == SampleKind::depth_frame)
                    pool.release(sample.data.depth);
            }
        });
        McapCursor cursor(reader);
        McapMessage m;
        while (cursor.next(m)) bytes -= m.data.size();
        cursor.seek(recording_end(reader));
        (void)recorded_session(reader);
        // What `cave replay-info --json` and a replay's report put into JSON: the file's
        // names and metadata (dump() throws on text that is not UTF-8).
        nlohmann::json names = {{"profile", reader.profile()}, {"library", reader.library()}};
        for (const auto& [id, c] : reader.channels()) names["channels"].push_back({c.topic, c.message_encoding, c.metadata});
        for (const auto& [id, sc] : reader.schemas()) names["schemas"].push_back({sc.name, sc.encoding});
        for (const auto& [name, values] : reader.metadata()) names["metadata"][name] = values;
        (void)names.dump();
        // A live session's step log, and where it places each message.
        if (const auto log = StepLog::read(reader)) {
            reader.for_each_message([&](const McapMessage& msg) { (void)log->delivered_at(msg.channel_id, msg.sequence); });
            (void)log->step(log->covered_until());
        }
    } catch (const RecordError&) {}
    return 0;
}

#ifdef CAVE_LIBFUZZER
// Structure-aware: records changed inside their chunks, the CRCs made right again
// (mcap_mutator.hpp), so what the decoders do with well-framed nonsense is explored.
extern "C" std::size_t LLVMFuzzerMutate(std::uint8_t* data, std::size_t size, std::size_t max_size);
extern "C" std::size_t LLVMFuzzerCustomMutator(std::uint8_t* data, std::size_t size, std::size_t max_size, unsigned seed) {
    return cave::fuzz::mutate_mcap(data, size, max_size, seed, LLVMFuzzerMutate);
}
#endif
