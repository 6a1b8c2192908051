#pragma once
// The server's side of a debrief: the replay process (replay_worker.hpp) started, run
// through the recording, and asked for the state or a frame at any moment. A frame is
// replayed once and kept a while: the walls of one moment come from one image, and the
// page asks for them one after the other. Thread-safe (the console's requests come on its
// threads); one request at a time reaches the replay.
#include <sys/types.h>

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>

#include "cave/core/config.hpp"
#include "cave/debrief/debrief_link.hpp"
#include "cave/debrief/debrief_options.hpp"
#include "cave/render/image.hpp"

namespace cave::debrief {

class DebriefError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class DebriefReplay {
public:
    // Starts the replay process and waits until it has run the recording through. Throws
    // DebriefError with the reason (the recording's file and what is wrong with it).
    explicit DebriefReplay(DebriefOptions options);
    ~DebriefReplay();  // the replay process and its snapshots end
    DebriefReplay(const DebriefReplay&) = delete;
    DebriefReplay& operator=(const DebriefReplay&) = delete;

    // {"mode": "debrief", "duration_s", "fps", "frames", "events", "walls", "viewports",
    //  "size", "plan", "scenario", "trainee", "recording", "snapshots": {"count", "every_s"}}
    const Json& info() const { return info_; }
    double duration_s() const { return info_["duration_s"].get<double>(); }
    std::uint64_t frames() const { return info_["frames"].get<std::uint64_t>(); }
    const DebriefOptions& options() const { return options_; }

    // The presentation frame at session time t: round(t * fps), the last one past the end.
    std::uint64_t frame_at(double t) const;
    // Whether t lies past the session, the last frame's own duration and all.
    bool after_end(double t) const { return t > duration_s() + 1.0 / info_["fps"].get<double>() + 1e-9; }
    // The console's state after that frame (JSON text). Throws DebriefError.
    std::string state(std::uint64_t frame);
    // The frame's whole output image, and one wall of it as PNG (the bytes `cave run
    // --replay FILE --wall-images` writes for that frame). Throws DebriefError, and
    // std::out_of_range for a wall the display does not have.
    std::shared_ptr<const ImageRgba8> image(std::uint64_t frame);
    std::string wall_png(std::uint64_t frame, const std::string& wall);

private:
    std::string ask(MessageKind kind, std::uint64_t frame);  // the answer's bytes; DebriefError

    DebriefOptions options_;
    pid_t pid_ = -1;
    int fd_ = -1;
    Json info_;
    std::mutex mutex_;
    struct CachedImage {
        std::uint64_t frame;
        std::shared_ptr<const ImageRgba8> image;
    };
    struct CachedText {
        std::uint64_t frame;
        std::string key, text;
    };
    std::deque<CachedImage> images_;
    std::deque<CachedText> texts_;  // states (key "") and walls' PNGs (key: the wall)
};

}  // namespace cave::debrief
