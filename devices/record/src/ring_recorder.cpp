#include "cave/record/ring_recorder.hpp"

#include <cstdio>

#include "cave/record/sample_codec.hpp"

namespace cave {

RingRecorder::RingRecorder(std::vector<HubStream> streams, SessionMetadata session, McapWriterOptions options, Nanoseconds window,
                           std::size_t max_bytes)
    : streams_(std::move(streams)), session_(std::move(session)), options_(std::move(options)), window_(window), max_bytes_(max_bytes) {}

void RingRecorder::drop_front() {
    bytes_ -= held_.front().payload.size() + sizeof(Held);
    held_.pop_front();
}

void RingRecorder::record(const Sample& s, const DepthFramePool& pool) {
    encode_sample(s, pool, scratch_);
    Held h{s, scratch_};  // the payload holds the data (a depth frame's handle is not used again)
    bytes_ += h.payload.size() + sizeof(Held);
    held_.push_back(std::move(h));
    const Nanoseconds newest = held_.back().sample.host_time;
    while (!held_.empty() && newest - held_.front().sample.host_time > window_) drop_front();
    while (held_.size() > 1 && bytes_ > max_bytes_) {
        drop_front();
        ++dropped_for_bytes_;
    }
}

void RingRecorder::attach(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data) {
    attachments_.push_back({name, media_type, std::vector<std::uint8_t>(data.begin(), data.end())});
}

McapWriterStats RingRecorder::keep(const std::filesystem::path& file) const {
    SessionRecorder out(file, streams_, session_, options_);
    for (const RingAttachment& a : attachments_) out.attach(a.name, a.media_type, a.data);
    for (const Held& h : held_) out.record(h.sample, h.payload);
    out.close();
    return out.stats();
}

std::filesystem::path ring_file(const std::filesystem::path& out, unsigned number) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "-%04u", number);
    std::filesystem::path p = out;
    return p.replace_filename(out.stem().string() + suffix + (out.has_extension() ? out.extension().string() : std::string(".mcap")));
}

}  // namespace cave
