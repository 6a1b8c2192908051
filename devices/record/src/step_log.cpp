#include "cave/record/step_log.hpp"

#include <algorithm>

#include "cave/record/bytes.hpp"

namespace cave {

void encode_step_record(const StepRecord& step, std::vector<std::uint8_t>& out) {
    out.clear();
    ByteWriter w(out);
    w.u64(static_cast<std::uint64_t>(step.step_end));
    w.u64(step.digest);
    w.u16(static_cast<std::uint16_t>(step.delivered.size()));
    for (const auto& [channel, sequence] : step.delivered) {
        w.u16(channel);
        w.u32(sequence);
    }
}

bool decode_step_record(std::span<const std::uint8_t> payload, StepRecord& out, std::string& error) {
    ByteReader r(payload);
    out.step_end = static_cast<Nanoseconds>(r.u64());
    out.digest = r.u64();
    const std::uint16_t n = r.u16();
    out.delivered.clear();
    for (std::uint16_t i = 0; i < n && r.ok(); ++i) {
        const std::uint16_t channel = r.u16();
        const std::uint32_t sequence = r.u32();
        out.delivered.emplace_back(channel, sequence);
    }
    if (!r.at_end()) {
        error = "a session/steps message of " + std::to_string(payload.size()) + " bytes does not hold what its count says";
        return false;
    }
    if (out.step_end < 0) {
        error = "a session/steps message has a negative step end";
        return false;
    }
    return true;
}

std::string step_record_schema_text() {
    return "One message after each fixed step of a live session, little-endian, no padding: i64 step end (ns of session time), "
           "u64 input digest after the step, u16 n, then n times (u16 channel id, u32 sequence of the last sample that channel "
           "delivered in the step). log_time: the host time of the step; publish_time: the step end.";
}

std::shared_ptr<const StepLog> StepLog::read(const McapReader& reader) {
    std::optional<std::uint16_t> log_channel;
    std::uint16_t max_channel = 0;
    for (const auto& [id, c] : reader.channels()) {
        if (c.topic == step_log_topic) log_channel = id;
        max_channel = std::max(max_channel, id);
    }
    if (!log_channel) return nullptr;
    auto log = std::make_shared<StepLog>();
    log->by_channel_.resize(static_cast<std::size_t>(max_channel) + 1);
    StepRecord step;
    bool ended = false;
    reader.for_each_message([&](const McapMessage& m) {
        if (m.channel_id != *log_channel || ended) return;
        std::string error;
        if (!decode_step_record(m.data, step, error) || (!log->steps_.empty() && step.step_end <= log->steps_.back().end)) {
            if (error.empty()) error = "the session/steps messages go back in time";
            if (log->undecodable_++ == 0) log->first_error_ = error;
            ended = true;  // what follows cannot be placed in steps
            return;
        }
        log->steps_.push_back({step.step_end, step.digest, static_cast<Nanoseconds>(m.log_time)});
        for (const auto& [channel, sequence] : step.delivered) {
            if (channel >= log->by_channel_.size()) continue;  // a channel the file does not have
            auto& deliveries = log->by_channel_[channel];
            if (deliveries.empty() || sequence > deliveries.back().first) deliveries.emplace_back(sequence, step.step_end);
        }
    });
    return log;
}

std::optional<Nanoseconds> StepLog::delivered_at(std::uint16_t channel, std::uint32_t sequence) const {
    if (channel >= by_channel_.size()) return std::nullopt;
    const auto& deliveries = by_channel_[channel];
    const auto it = std::lower_bound(deliveries.begin(), deliveries.end(), sequence,
                                     [](const std::pair<std::uint32_t, Nanoseconds>& d, std::uint32_t s) { return d.first < s; });
    if (it == deliveries.end()) return std::nullopt;
    return it->second;
}

const StepLog::Step* StepLog::step(Nanoseconds step_end) const {
    const auto it = std::lower_bound(steps_.begin(), steps_.end(), step_end, [](const Step& d, Nanoseconds t) { return d.end < t; });
    if (it == steps_.end() || it->end != step_end) return nullptr;
    return &*it;
}

}  // namespace cave
