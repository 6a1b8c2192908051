#pragma once
// Ring-buffer capture (`cave record --ring 120`): the last N seconds of a session's samples
// kept in memory -- bounded in bytes as well -- and written out as a recording of their own
// when asked (SIGUSR1, the instructor's "keep this"), to a new numbered file each time. An
// instructor keeps the last two minutes of a long free session without recording all of it.
//
// "The last N seconds": every sample whose host time is within N seconds of the newest one;
// older ones leave as new ones come, and the oldest leave first when the bytes run out
// (counted, so a report says the window was cut short). A written file is a recording like
// any other: the session's streams and metadata, the attachments given, the samples in the
// order they came.
#include <cstdint>
#include <deque>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "cave/core/clock.hpp"
#include "cave/hal/device_hub.hpp"
#include "cave/record/session_recorder.hpp"

namespace cave {

struct RingAttachment {
    std::string name, media_type;
    std::vector<std::uint8_t> data;
};

class RingRecorder {
public:
    RingRecorder(std::vector<HubStream> streams, SessionMetadata session, McapWriterOptions options, Nanoseconds window, std::size_t max_bytes);

    void record(const Sample& s, const DepthFramePool& pool);
    void attach(const std::string& name, const std::string& media_type, std::span<const std::uint8_t> data);
    // The samples held now, written to `file` (RecordError names it when it cannot be).
    // The ring keeps them: a second keep a moment later overlaps the first.
    McapWriterStats keep(const std::filesystem::path& file) const;

    std::size_t samples() const { return held_.size(); }
    std::size_t bytes() const { return bytes_; }
    // The host times the ring spans now (0 when empty).
    Nanoseconds span() const { return held_.empty() ? 0 : held_.back().sample.host_time - held_.front().sample.host_time; }
    std::uint64_t dropped_for_bytes() const { return dropped_for_bytes_; }

private:
    struct Held {
        Sample sample;  // its stream, sequence and times; the payload is below
        std::vector<std::uint8_t> payload;
    };
    void drop_front();

    std::vector<HubStream> streams_;
    SessionMetadata session_;
    McapWriterOptions options_;
    Nanoseconds window_;
    std::size_t max_bytes_;
    std::deque<Held> held_;
    std::size_t bytes_ = 0;
    std::uint64_t dropped_for_bytes_ = 0;
    std::vector<RingAttachment> attachments_;
    std::vector<std::uint8_t> scratch_;
};

// OUT.mcap's numbered siblings: OUT-0001.mcap, OUT-0002.mcap, ...
std::filesystem::path ring_file(const std::filesystem::path& out, unsigned number);

}  // namespace cave
