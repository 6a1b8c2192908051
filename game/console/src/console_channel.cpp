#include "cave/console/console_channel.hpp"

namespace cave {

const std::vector<std::string>& console_actions() {
    static const std::vector<std::string> all = {"pause", "resume", "escalate", "rekindle", "fail_extinguisher", "restore_extinguisher",
                                                 "reset", "keep"};
    return all;
}

void ConsoleChannel::publish(std::string state, std::vector<std::string> new_events) {
    auto text = std::make_shared<const std::string>(std::move(state));  // built outside the lock
    {
        const std::lock_guard lock(mutex_);
        latest_.state = std::move(text);
        ++latest_.version;
        latest_.actions_applied = taken_;
        for (std::string& e : new_events) events_.push_back(std::move(e));
    }
    changed_.notify_all();
}

std::vector<std::string> ConsoleChannel::take_actions() {
    std::vector<std::string> out;
    const std::lock_guard lock(mutex_);
    while (!queued_.empty()) {
        out.push_back(std::move(queued_.front()));
        queued_.pop_front();
    }
    taken_ += out.size();
    return out;
}

void ConsoleChannel::close() {
    {
        const std::lock_guard lock(mutex_);
        latest_.closed = true;
        ++latest_.version;
        latest_.actions_applied = taken_;
    }
    changed_.notify_all();
}

void ConsoleChannel::set_accepts_actions(bool accepts) {
    const std::lock_guard lock(mutex_);
    accepts_actions_ = accepts;
}

ConsoleChannel::Update ConsoleChannel::latest() const {
    const std::lock_guard lock(mutex_);
    return latest_;
}

ConsoleChannel::Update ConsoleChannel::wait_newer(std::uint64_t seen, std::chrono::milliseconds timeout) const {
    std::unique_lock lock(mutex_);
    changed_.wait_for(lock, timeout, [&] { return latest_.version > seen || latest_.closed; });
    return latest_;
}

std::vector<std::string> ConsoleChannel::events_from(std::uint64_t from, std::uint64_t& next) const {
    const std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (std::uint64_t i = from; i < events_.size(); ++i) out.push_back(events_[i]);
    next = events_.size();
    return out;
}

std::optional<std::uint64_t> ConsoleChannel::push_action(const std::string& action) {
    const std::lock_guard lock(mutex_);
    if (latest_.closed || !accepts_actions_ || queued_.size() >= 64) return std::nullopt;
    queued_.push_back(action);
    return ++pushed_;
}

void ConsoleChannel::set_wall_image(const std::string& wall, std::shared_ptr<const std::string> png) {
    const std::lock_guard lock(mutex_);
    for (auto& [name, image] : walls_)
        if (name == wall) {
            image = std::move(png);
            return;
        }
    walls_.emplace_back(wall, std::move(png));
}

std::shared_ptr<const std::string> ConsoleChannel::wall_image(const std::string& wall) const {
    const std::lock_guard lock(mutex_);
    for (const auto& [name, image] : walls_)
        if (name == wall) return image;
    return nullptr;
}

std::vector<std::string> ConsoleChannel::walls() const {
    const std::lock_guard lock(mutex_);
    std::vector<std::string> out;
    for (const auto& [name, png] : walls_) out.push_back(name);
    return out;
}

}  // namespace cave
