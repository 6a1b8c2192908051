#pragma once
// What passes between a running session and its instructor console, both ways, without
// the session ever waiting on the server: the session publishes its state (a JSON text,
// swapped in under a lock held for a pointer's copy) and its new events, and takes the
// instructor's actions queued since its last step; the server's threads read the latest
// state, wait for the next one, and queue actions.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace cave {

// The actions an instructor's console sends (POST /api/instructor {"action": ...}); a
// live session gets them as the lines of the "console.0" device, the F-keys' twins.
const std::vector<std::string>& console_actions();

class ConsoleChannel {
public:
    struct Update {
        std::uint64_t version = 0;  // 0: nothing published yet
        std::shared_ptr<const std::string> state;  // the state as JSON (GET /api/state)
        std::uint64_t actions_applied = 0;  // actions the session had taken in when it published this
        bool closed = false;  // the session has ended: no newer state will come
    };

    // The session's side. publish() takes the state and the events that happened since the
    // last call (each a JSON object's text); applied: actions taken in so far.
    void publish(std::string state, std::vector<std::string> new_events);
    // The actions queued since the last call, oldest first (the console device's read()).
    std::vector<std::string> take_actions();
    // The session has ended: waiters wake, actions are refused.
    void close();
    // Whether the session takes actions at all (a replay does not: its recording holds them).
    void set_accepts_actions(bool accepts);

    // The server's side.
    Update latest() const;
    // Waits until a version newer than `seen` is published, the channel closes, or `timeout`.
    Update wait_newer(std::uint64_t seen, std::chrono::milliseconds timeout) const;
    // Events with a sequence number >= `from` (numbered from 0), and the next number.
    std::vector<std::string> events_from(std::uint64_t from, std::uint64_t& next) const;
    // Queues an action; its ticket is the count of actions taken in once it has been (wait
    // for an update with actions_applied >= ticket). None when refused (closed, a replay).
    std::optional<std::uint64_t> push_action(const std::string& action);

    // The latest image of each wall (PNG bytes), when the session renders.
    void set_wall_image(const std::string& wall, std::shared_ptr<const std::string> png);
    std::shared_ptr<const std::string> wall_image(const std::string& wall) const;
    std::vector<std::string> walls() const;

private:
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    Update latest_;
    std::vector<std::string> events_;
    std::deque<std::string> queued_;
    std::uint64_t pushed_ = 0, taken_ = 0;
    bool accepts_actions_ = true;
    std::vector<std::pair<std::string, std::shared_ptr<const std::string>>> walls_;  // in the display's order
};

}  // namespace cave
