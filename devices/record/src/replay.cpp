#include "cave/record/replay.hpp"

#include <algorithm>

#include "cave/core/log.hpp"
#include "cave/record/sample_codec.hpp"

namespace cave {

std::vector<RecordedStream> recorded_streams(const McapReader& reader) {
    std::vector<RecordedStream> out;
    for (const auto& [id, c] : reader.channels()) {
        const auto device = c.metadata.find("device"), stream = c.metadata.find("stream"), kind = c.metadata.find("kind");
        if (device == c.metadata.end() || stream == c.metadata.end() || kind == c.metadata.end()) continue;
        RecordedStream r;
        r.channel = id;
        r.device = device->second;
        r.info.name = stream->second;
        if (!parse_sample_kind(kind->second.c_str(), r.info.kind)) continue;
        if (auto rate = c.metadata.find("rate_hz"); rate != c.metadata.end()) r.info.rate_hz = std::strtod(rate->second.c_str(), nullptr);
        if (auto unit = c.metadata.find("unit"); unit != c.metadata.end()) r.info.unit = unit->second;
        if (auto alias = c.metadata.find("alias"); alias != c.metadata.end()) r.info.alias = alias->second;
        if (auto rel = c.metadata.find("relative"); rel != c.metadata.end()) r.info.relative = rel->second == "1";
        if (auto el = c.metadata.find("elements"); el != c.metadata.end() && !el->second.empty()) {
            std::size_t start = 0;
            for (;;) {
                const std::size_t comma = el->second.find(',', start);
                r.info.elements.push_back(el->second.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
                if (comma == std::string::npos) break;
                start = comma + 1;
            }
        }
        out.push_back(std::move(r));
    }
    return out;
}

std::vector<std::string> recorded_devices(const McapReader& reader) {
    std::vector<std::string> out;
    for (const RecordedStream& s : recorded_streams(reader))
        if (std::find(out.begin(), out.end(), s.device) == out.end()) out.push_back(s.device);
    return out;
}

SessionMetadata recorded_session(const McapReader& reader) {
    for (const auto& [name, values] : reader.metadata())
        if (name == "session") return SessionMetadata::from_map(values);
    return {};
}

std::uint64_t recording_start(const McapReader& reader) {
    std::uint64_t t = ~0ull;
    for (const auto& [id, c] : reader.channels())
        if (c.message_count > 0) t = std::min(t, c.first_time);
    return t == ~0ull ? 0 : t;
}

std::uint64_t recording_end(const McapReader& reader) {
    std::uint64_t t = 0;
    for (const auto& [id, c] : reader.channels())
        if (c.message_count > 0) t = std::max(t, c.last_time);
    return t;
}

ReplayDevice::ReplayDevice(std::shared_ptr<const McapReader> reader, std::string device, ReplayOptions options)
    : reader_(std::move(reader)), device_(std::move(device)), options_(options), cursor_(*reader_) {
    for (const RecordedStream& s : recorded_streams(*reader_)) {
        if (s.device != device_) continue;
        if (local_of_channel_.size() <= s.channel) local_of_channel_.resize(s.channel + 1u, -1);
        local_of_channel_[s.channel] = static_cast<int>(streams_.size());
        streams_.push_back(s);
    }
    start_ = recording_start(*reader_);
    end_ = recording_end(*reader_);
}

std::vector<StreamInfo> ReplayDevice::streams() const {
    std::vector<StreamInfo> out;
    for (const RecordedStream& s : streams_) out.push_back(s.info);
    return out;
}

bool ReplayDevice::connect(std::string& error) {
    if (streams_.empty()) {
        error = reader_->path().string() + " holds no streams of " + device_;
        return false;
    }
    // With a step log, skip is session time: the steps before it are dropped as they come.
    connect_cursor();
    has_pending_ = false;
    origin_ = -1;
    lap_ = 0;
    return true;
}

ReadResult ReplayDevice::read(SampleSink& sink, Nanoseconds now, Nanoseconds) {
    const Nanoseconds skip = static_cast<Nanoseconds>(options_.skip);
    if (origin_ < 0) origin_ = options_.session_time || options_.steps ? 0 : now;
    for (;;) {
        if (!has_pending_) {
            if (past_log_ || !cursor_.next(pending_)) {
                if (!options_.loop) return {ReadStatus::finished, {}};
                // Next lap: the recording's length (plus a tenth of a second) later.
                const Nanoseconds length =
                    options_.steps ? options_.steps->covered_until() - skip : static_cast<Nanoseconds>(end_ - start_ - options_.skip);
                origin_ += length + 100'000'000;
                ++lap_;
                connect_cursor();
                continue;
            }
            has_pending_ = true;
        }
        const std::uint16_t channel = pending_.channel_id;
        if (channel >= local_of_channel_.size() || local_of_channel_[channel] < 0) {
            has_pending_ = false;  // another device's
            continue;
        }
        Nanoseconds due = 0, host_time = 0;
        if (options_.steps) {
            const auto at = options_.steps->delivered_at(channel, pending_.sequence);
            if (!at) {
                // Past the log's end: this device's part of the recording ends here (what
                // follows in the file came after the last step the log holds).
                past_log_ = true;
                has_pending_ = false;
                continue;
            }
            if (*at <= skip) {
                has_pending_ = false;
                continue;
            }
            due = origin_ + (*at - skip);
            // The recorded host time, so the session's input digest is the recorded one.
            host_time = lap_ == 0 && skip == 0 ? static_cast<Nanoseconds>(pending_.log_time) : due;
        } else {
            const std::uint64_t zero = options_.session_time ? options_.skip : start_ + options_.skip;
            due = host_time = origin_ + (static_cast<Nanoseconds>(pending_.log_time) - static_cast<Nanoseconds>(zero));
        }
        if (options_.pacing == ReplayPacing::clock && due > now) return {};
        const auto local = static_cast<std::uint16_t>(local_of_channel_[channel]);
        Sample s;
        std::string error;
        if (decode_sample(streams_[local].info.kind, pending_.data, s, sink.depth_pool(), error)) {
            if (s.device_time >= 0) s.device_time = static_cast<Nanoseconds>(pending_.publish_time);
            s.host_time = host_time;
            s.sequence = pending_.sequence;
            sink.emit_recorded(local, s);
        } else {
            if (undecodable_++ == 0)
                log_warn("replay", "{}: {}/{}: {} (further such samples are counted, not logged)", reader_->path().string(), device_,
                         streams_[local].info.name, error);
            sink.count_dropped(1);
        }
        has_pending_ = false;
        if (options_.pacing == ReplayPacing::manual) return {};
    }
}

void ReplayDevice::connect_cursor() {
    cursor_.seek(options_.steps ? start_ : start_ + options_.skip);
    past_log_ = false;
}

std::vector<std::unique_ptr<Device>> replay_devices(std::shared_ptr<const McapReader> reader, ReplayOptions options) {
    std::vector<std::unique_ptr<Device>> out;
    for (const std::string& d : recorded_devices(*reader)) out.push_back(std::make_unique<ReplayDevice>(reader, d, options));
    return out;
}

}  // namespace cave
