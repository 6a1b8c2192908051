#pragma once
// Runs the devices and hands their samples to the simulation. Each device has its own
// bounded queue (drop-oldest, counted); threaded devices read on their own thread and
// reconnect by themselves after a loss, polled ones are driven by poll() from the
// simulation thread. drain() hands everything queued to the caller in host-time order
// (ties broken by stream and sequence, so the order is the same on every run) without
// allocating. Device faults are states (status()), never exceptions into the game.
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "cave/core/function_ref.hpp"
#include "cave/hal/device.hpp"
#include "cave/hal/sample_queue.hpp"

namespace cave {

struct HubOptions {
    std::uint32_t queue_capacity = 4096;  // per device, power of two
    Nanoseconds reconnect_interval = 1'000'000'000;
    Nanoseconds read_timeout = 100'000'000;  // threaded devices: how long read() may block
    std::uint32_t depth_frames = 8;
    std::uint32_t depth_width = 640, depth_height = 480;
};

// Per-device overrides of the hub's defaults (a depth camera wants a short queue of big
// frames, a 1 kHz sensor a long one; a wireless remote reconnects less eagerly).
struct DeviceOptions {
    std::uint32_t queue_capacity = 0;  // 0: the hub's
    Nanoseconds reconnect_interval = 0;  // 0: the hub's
};

struct HubStream {
    std::string device;  // the device's id
    std::uint16_t device_index = 0;
    StreamInfo info;
    std::string channel() const { return device + "/" + info.name; }
};

struct DeviceStatus {
    std::string id;
    DeviceState state = DeviceState::absent;
    std::uint64_t samples = 0;  // delivered into the queue
    std::uint64_t dropped = 0;  // oldest dropped from a full queue, or never made (no free frame)
    std::uint64_t reconnects = 0;
    std::string last_error;
};

class DeviceHub {
public:
    explicit DeviceHub(const TimeSource& clock, HubOptions options = {});
    ~DeviceHub();
    DeviceHub(const DeviceHub&) = delete;
    DeviceHub& operator=(const DeviceHub&) = delete;

    std::uint16_t add(std::unique_ptr<Device> device, DeviceOptions options = {});  // before start()
    void start();
    void stop();

    // Drives the polled devices up to `now` (connect, read, reconnect after a loss).
    void poll(Nanoseconds now);
    // Every queued sample, oldest first. Depth frames are released after `visit` returns;
    // retain them from depth_pool() to keep them. Returns the number of samples.
    std::size_t drain(FunctionRef<void(const Sample&)> visit);

    const std::vector<HubStream>& streams() const { return streams_; }
    std::size_t device_count() const { return devices_.size(); }
    DeviceStatus status(std::uint16_t device) const;
    bool all_finished() const;  // every polled device reported `finished` (a replay at its end)
    DepthFramePool& depth_pool() { return pool_; }

private:
    struct Slot;
    bool try_connect(Slot& slot);
    bool read_once(Slot& slot, Nanoseconds now, Nanoseconds timeout);
    void run_threaded(Slot& slot);
    void step_polled(Slot& slot, Nanoseconds now);
    void set_state(Slot& slot, DeviceState s, const std::string& error = {});

    const TimeSource& clock_;
    HubOptions options_;
    DepthFramePool pool_;
    std::vector<std::unique_ptr<Slot>> devices_;
    std::vector<HubStream> streams_;
    std::vector<Sample> drained_;  // reused by drain()
    std::atomic<bool> running_{false};
    std::mutex wake_mutex_;
    std::condition_variable wake_;
};

}  // namespace cave
