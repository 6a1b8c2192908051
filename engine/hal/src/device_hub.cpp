#include "cave/hal/device_hub.hpp"

#include <algorithm>
#include <stdexcept>

#include "cave/core/log.hpp"

namespace cave {

const char* to_string(DeviceState s) {
    switch (s) {
        case DeviceState::absent: return "absent";
        case DeviceState::connecting: return "connecting";
        case DeviceState::streaming: return "streaming";
        case DeviceState::lost: return "lost";
        case DeviceState::reconnecting: return "reconnecting";
        case DeviceState::stopped: return "stopped";
    }
    return "?";
}

struct DeviceHub::Slot final : SampleSink {
    Slot(DeviceHub& h, std::unique_ptr<Device> d, std::uint16_t index, std::uint16_t first, std::uint32_t capacity)
        : hub(h), device(std::move(d)), device_index(index), first_stream(first), queue(capacity) {
        streams = device->streams();
        sequence.assign(streams.size(), 0);
        queue.set_on_drop([this](const Sample& s) {
            if (s.kind == SampleKind::depth_frame) hub.pool_.release(s.data.depth);
        });
    }
    void emit(std::uint16_t local, Sample& s) override {
        s.host_time = hub.clock_.now();
        s.sequence = sequence.at(local)++;
        emit_recorded(local, s);
    }
    void emit_recorded(std::uint16_t local, Sample& s) override {
        s.stream = static_cast<std::uint16_t>(first_stream + local);
        s.kind = streams.at(local).kind;
        queue.push(s);
        samples.fetch_add(1, std::memory_order_relaxed);
    }
    DepthFramePool& depth_pool() override { return hub.pool_; }
    void count_dropped(std::uint64_t n) override { never_made.fetch_add(n, std::memory_order_relaxed); }

    DeviceHub& hub;
    std::unique_ptr<Device> device;
    std::uint16_t device_index, first_stream;
    std::vector<StreamInfo> streams;
    std::vector<std::uint32_t> sequence;
    SampleQueue queue;
    std::atomic<std::uint64_t> samples{0}, never_made{0}, reconnects{0};
    mutable std::mutex status_mutex;
    DeviceState state = DeviceState::absent;
    std::string last_error;
    bool ever_connected = false;
    bool finished = false;
    Nanoseconds retry_at = 0;  // polled devices
    Nanoseconds reconnect_interval = 0;
    std::thread thread;
};

DeviceHub::DeviceHub(const TimeSource& clock, HubOptions options)
    : clock_(clock), options_(options), pool_(options.depth_frames, options.depth_width, options.depth_height) {}

DeviceHub::~DeviceHub() { stop(); }

std::uint16_t DeviceHub::add(std::unique_ptr<Device> device, DeviceOptions options) {
    if (running_) throw std::logic_error("DeviceHub::add after start()");
    const auto index = static_cast<std::uint16_t>(devices_.size());
    const auto first = static_cast<std::uint16_t>(streams_.size());
    auto slot =
        std::make_unique<Slot>(*this, std::move(device), index, first, options.queue_capacity ? options.queue_capacity : options_.queue_capacity);
    slot->reconnect_interval = options.reconnect_interval ? options.reconnect_interval : options_.reconnect_interval;
    for (const StreamInfo& s : slot->streams) streams_.push_back({slot->device->id(), index, s});
    devices_.push_back(std::move(slot));
    return index;
}

void DeviceHub::set_state(Slot& slot, DeviceState s, const std::string& error) {
    std::lock_guard lock(slot.status_mutex);
    if (slot.state != s) {
        if (s == DeviceState::lost) log_warn("hal", "{} lost: {}", slot.device->id(), error);
        if (s == DeviceState::streaming && slot.ever_connected) log_info("hal", "{} reconnected", slot.device->id());
    }
    slot.state = s;
    if (!error.empty()) slot.last_error = error;
}

void DeviceHub::start() {
    if (running_.exchange(true)) return;
    for (auto& slot : devices_) {
        if (slot->device->threaded()) slot->thread = std::thread([this, s = slot.get()] { run_threaded(*s); });
    }
}

void DeviceHub::stop() {
    if (!running_.exchange(false)) return;
    wake_.notify_all();
    for (auto& slot : devices_) {
        if (slot->thread.joinable()) slot->thread.join();
        if (!slot->device->threaded() && slot->state == DeviceState::streaming) slot->device->disconnect();
        set_state(*slot, DeviceState::stopped);
    }
}

// One connection attempt, for both kinds of device: the state it leaves is
// streaming, or absent / reconnecting with the reason.
bool DeviceHub::try_connect(Slot& slot) {
    std::string error;
    bool connected = false;
    try {
        connected = slot.device->connect(error);
    } catch (const std::exception& e) {
        error = e.what();
    }
    if (!connected) {
        set_state(slot, slot.ever_connected ? DeviceState::reconnecting : DeviceState::absent, error);
        return false;
    }
    if (slot.ever_connected) slot.reconnects.fetch_add(1, std::memory_order_relaxed);
    set_state(slot, DeviceState::streaming);
    slot.ever_connected = true;
    return true;
}

// One read; false when the device is no longer streaming (lost, or a finished replay),
// with the device disconnected and the state set.
bool DeviceHub::read_once(Slot& slot, Nanoseconds now, Nanoseconds timeout) {
    ReadResult r;
    try {
        r = slot.device->read(slot, now, timeout);
    } catch (const std::exception& e) {
        r = {ReadStatus::lost, e.what()};
    }
    if (r.status == ReadStatus::ok) return true;
    slot.device->disconnect();
    if (r.status == ReadStatus::finished) {
        slot.finished = true;
        set_state(slot, DeviceState::stopped);
    } else {
        set_state(slot, DeviceState::lost, r.error);
    }
    return false;
}

void DeviceHub::run_threaded(Slot& slot) {
    while (running_ && !slot.finished) {
        if (!slot.ever_connected) set_state(slot, DeviceState::connecting);
        if (!try_connect(slot)) {
            std::unique_lock lock(wake_mutex_);
            wake_.wait_for(lock, std::chrono::nanoseconds(slot.reconnect_interval), [this] { return !running_; });
            continue;
        }
        while (running_ && read_once(slot, clock_.now(), options_.read_timeout)) {}
    }
    if (slot.state == DeviceState::streaming) slot.device->disconnect();
}

void DeviceHub::step_polled(Slot& slot, Nanoseconds now) {
    if (slot.finished) return;
    if (slot.state != DeviceState::streaming) {
        if (now < slot.retry_at) return;
        if (!try_connect(slot)) {
            slot.retry_at = now + slot.reconnect_interval;
            return;
        }
    }
    if (!read_once(slot, now, 0)) slot.retry_at = now + slot.reconnect_interval;
}

void DeviceHub::poll(Nanoseconds now) {
    for (auto& slot : devices_) {
        if (!slot->device->threaded()) step_polled(*slot, now);
    }
}

std::size_t DeviceHub::drain(FunctionRef<void(const Sample&)> visit) {
    drained_.clear();
    for (auto& slot : devices_) {
        Sample s;
        while (slot->queue.pop(s)) {
            if (drained_.size() == drained_.capacity()) drained_.reserve(std::max<std::size_t>(256, drained_.capacity() * 2));
            drained_.push_back(s);
        }
    }
    std::sort(drained_.begin(), drained_.end(), [](const Sample& a, const Sample& b) {
        if (a.host_time != b.host_time) return a.host_time < b.host_time;
        if (a.stream != b.stream) return a.stream < b.stream;
        return a.sequence < b.sequence;
    });
    for (const Sample& s : drained_) {
        visit(s);
        if (s.kind == SampleKind::depth_frame) pool_.release(s.data.depth);
    }
    return drained_.size();
}

DeviceStatus DeviceHub::status(std::uint16_t device) const {
    const Slot& slot = *devices_.at(device);
    DeviceStatus s;
    s.id = slot.device->id();
    s.samples = slot.samples.load(std::memory_order_relaxed);
    s.dropped = slot.queue.dropped() + slot.never_made.load(std::memory_order_relaxed);
    s.reconnects = slot.reconnects.load(std::memory_order_relaxed);
    std::lock_guard lock(slot.status_mutex);
    s.state = slot.state;
    s.last_error = slot.last_error;
    return s;
}

bool DeviceHub::all_finished() const {
    for (const auto& slot : devices_)
        if (!slot->device->threaded() && !slot->finished) return false;
    return !devices_.empty();
}

}  // namespace cave
