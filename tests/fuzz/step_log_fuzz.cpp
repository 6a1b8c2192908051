// libFuzzer target for a live session's step log (channel "session/steps", step_log.hpp),
// which a replay follows step by step and a restarted render cluster resumes from. The
// recording target reaches the log only through a whole well-formed MCAP file, which random
// bytes rarely make; here the input is the log itself, framed into a valid recording: the
// first byte says how many sample channels the file declares (0-7), then messages of
// `u16 length | payload` on the steps channel, then (channel, sequence) pairs asked of the
// log. Whatever the payloads, the log reads with its damage counted, never a crash, and
// its answers stay within the file (a step the log has, a delivery at a step it logged).
// Build and run: tools/fuzz [seconds] --only step_log
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <stdexcept>
#include <vector>

#include "cave/record/mcap_reader.hpp"
#include "cave/record/mcap_writer.hpp"
#include "cave/record/step_log.hpp"
#include "fuzz_file.hpp"

namespace {

std::uint16_t u16_at(const std::uint8_t* p) { return static_cast<std::uint16_t>(p[0] | p[1] << 8); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace cave;
    if (size < 1) return 0;
    // Each payload alone, as the decoder sees it.
    {
        StepRecord record;
        std::string error;
        (void)decode_step_record(std::span<const std::uint8_t>(data + 1, size - 1), record, error);
    }
    const std::filesystem::path file = fuzz::write_input("steps.mcap", nullptr, 0);
    std::size_t pos = 1;
    {
        McapWriterOptions options;
        options.sync = false;
        options.chunk_span = 50'000'000;
        McapWriter writer(file, options);
        for (unsigned c = 0; c < data[0] % 8u; ++c) writer.add_channel(0, "device/" + std::to_string(c), "cave-sample-v1");
        const std::string schema = step_record_schema_text();
        const std::uint16_t schema_id =
            writer.add_schema(step_log_schema, "text", std::span(reinterpret_cast<const std::uint8_t*>(schema.data()), schema.size()));
        const std::uint16_t steps = writer.add_channel(schema_id, step_log_topic, step_log_encoding);
        for (std::uint32_t sequence = 1; pos + 2 <= size; ++sequence) {
            const std::size_t len = u16_at(data + pos);
            pos += 2;
            if (len == 0xFFFF) break;  // the end of the messages: what follows is queries
            const std::size_t n = std::min(len, size - pos);
            const Nanoseconds host = static_cast<Nanoseconds>(sequence) * 10'000'000;
            writer.write(steps, sequence, host, host, std::span<const std::uint8_t>(data + pos, n));
            pos += n;
        }
        writer.close();
    }
    const McapReader reader(file);
    const auto log = StepLog::read(reader);
    if (!log) throw std::logic_error("a recording with a steps channel has no step log");
    if (log->steps() > 0 && !log->step(log->covered_until())) throw std::logic_error("the log's last step is not found");
    for (; pos + 6 <= size; pos += 6) {
        const std::uint16_t channel = u16_at(data + pos);
        const std::uint32_t sequence = u16_at(data + pos + 2) | static_cast<std::uint32_t>(u16_at(data + pos + 4)) << 16;
        const auto at = log->delivered_at(channel, sequence);
        if (at && (*at > log->covered_until() || !log->step(*at))) throw std::logic_error("a delivery at a step the log does not have");
    }
    return 0;
}
