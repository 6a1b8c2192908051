// The HAL's moving parts: the drop-oldest sample queue, the depth frame pool, and the hub
// driving a device through its lifecycle (absent, streaming, lost, reconnecting).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <new>
#include <thread>

#include "cave/hal/device_hub.hpp"
#include "cave/hal/simulated_devices.hpp"

using namespace cave;

namespace {

Sample numbered(std::uint32_t n) {
    Sample s;
    s.kind = SampleKind::buttons;
    s.sequence = n;
    s.data.buttons = n;
    return s;
}

}  // namespace

// A device fills one member of the union; the digest and the recordings take whole
// members, so the rest must be zero, not what the stack held (Clang's `{}` on a union
// zeroes its first member only: a pose's unset orientation made a replay's input digest
// depend on the thread count).
TEST(Sample, EveryByteOfItsDataStartsZero) {
    for (int i = 0; i < 3; ++i) {
        alignas(Sample) unsigned char storage[sizeof(Sample)];
        std::memset(storage, 0xA5, sizeof storage);  // what a reused stack slot may hold
        const Sample* s = new (storage) Sample;
        const auto* bytes = reinterpret_cast<const unsigned char*>(&s->data);
        for (std::size_t b = 0; b < sizeof s->data; ++b) ASSERT_EQ(bytes[b], 0u) << "byte " << b;
        EXPECT_EQ(s->data.pose.orientation[0], 0.0f);
    }
}

// Found by the recording fuzz target: a raw sample of no bytes copied from an empty
// span's null data() (undefined behaviour, reported by UBSan).
TEST(Sample, RawBytesMayBeEmpty) {
    Sample s;
    s.set_raw_bytes({});
    EXPECT_TRUE(s.raw_bytes().empty());
    const std::uint8_t bytes[3] = {1, 2, 3};
    s.set_raw_bytes(bytes);
    EXPECT_EQ(s.raw_bytes().size(), 3u);
}

TEST(SampleQueue, FifoAndDropsTheOldestWhenFull) {
    SampleQueue q(8);
    std::vector<std::uint32_t> dropped;
    q.set_on_drop([&](const Sample& s) { dropped.push_back(s.sequence); });
    for (std::uint32_t i = 0; i < 5; ++i) q.push(numbered(i));
    Sample s;
    ASSERT_TRUE(q.pop(s));
    EXPECT_EQ(s.sequence, 0u);
    for (std::uint32_t i = 5; i < 20; ++i) q.push(numbered(i));  // 4 left + 15 more, room for 8
    EXPECT_EQ(q.dropped(), 11u);
    EXPECT_EQ(dropped.front(), 1u);
    EXPECT_EQ(dropped.back(), 11u);
    for (std::uint32_t expect = 12; expect < 20; ++expect) {
        ASSERT_TRUE(q.pop(s));
        EXPECT_EQ(s.sequence, expect);  // the newest survive, in order
    }
    EXPECT_FALSE(q.pop(s));
    EXPECT_THROW(SampleQueue(6), std::invalid_argument);
}

TEST(SampleQueue, ProducerNeverBlocksAndNothingIsDuplicatedOrInvented) {
    SampleQueue q(64);
    constexpr std::uint32_t n = 200'000;
    std::atomic<bool> done{false};
    std::thread producer([&] {
        for (std::uint32_t i = 0; i < n; ++i) q.push(numbered(i));
        done = true;
    });
    std::uint64_t received = 0;
    std::int64_t last = -1;
    Sample s;
    const auto take = [&] {
        EXPECT_GT(static_cast<std::int64_t>(s.sequence), last);  // strictly increasing: no duplicates, no reordering
        last = s.sequence;
        ++received;
    };
    for (;;) {
        if (q.pop(s)) {
            take();
        } else if (done) {
            break;
        }
    }
    producer.join();
    while (q.pop(s)) take();
    EXPECT_EQ(received + q.dropped(), n);
}

TEST(DepthFramePool, HandsOutFramesAndTakesThemBack) {
    DepthFramePool pool(2, 4, 3);
    const DepthFrameHandle a = pool.acquire(), b = pool.acquire();
    ASSERT_TRUE(a.valid() && b.valid());
    EXPECT_EQ(pool.frame(a).depth_mm.size(), 12u);
    EXPECT_FALSE(pool.acquire().valid());  // exhausted: the device drops the frame, never waits
    pool.retain(a);
    pool.release(a);
    EXPECT_EQ(pool.in_use(), 2u);
    pool.release(a);
    pool.release(b);
    EXPECT_EQ(pool.in_use(), 0u);
}

namespace {

// Hardware that comes and goes: absent for the first tries, then streams `burst` samples
// and unplugs, over and over. A stand-in for the USB device, not for our code.
class FlakyDevice final : public Device {
public:
    explicit FlakyDevice(bool threaded) : threaded_(threaded) {}
    std::string id() const override { return "flaky.0"; }
    std::vector<StreamInfo> streams() const override { return {{"value", SampleKind::axes, 100.0, ""}}; }
    bool connect(std::string& error) override {
        if (++attempts < 3) {
            error = "not plugged in";
            return false;
        }
        sent = 0;
        return true;
    }
    ReadResult read(SampleSink& sink, Nanoseconds, Nanoseconds) override {
        if (sent == burst) return {ReadStatus::lost, "unplugged"};
        Sample s;
        s.data.axes.count = 1;
        s.data.axes.value[0] = static_cast<float>(sent++);
        sink.emit(0, s);
        if (threaded_) std::this_thread::sleep_for(std::chrono::microseconds(100));
        return {};
    }
    void disconnect() override {}
    bool threaded() const override { return threaded_; }
    std::atomic<int> attempts{0};
    int sent = 0;
    static constexpr int burst = 5;
    bool threaded_;
};

}  // namespace

TEST(DeviceHub, PolledDeviceLifecycle) {
    ManualTimeSource clock;
    HubOptions o;
    o.reconnect_interval = 10;
    DeviceHub hub(clock, o);
    hub.add(std::make_unique<FlakyDevice>(false));
    hub.start();
    EXPECT_EQ(hub.status(0).state, DeviceState::absent);
    hub.poll(0);
    EXPECT_EQ(hub.status(0).state, DeviceState::absent);
    EXPECT_EQ(hub.status(0).last_error, "not plugged in");
    hub.poll(5);  // before the retry interval: no new attempt
    hub.poll(10);
    EXPECT_EQ(hub.status(0).state, DeviceState::absent);
    hub.poll(20);  // third attempt connects and reads one sample
    EXPECT_EQ(hub.status(0).state, DeviceState::streaming);
    for (Nanoseconds t = 21; t < 26; ++t) hub.poll(t);
    EXPECT_EQ(hub.status(0).state, DeviceState::lost);
    EXPECT_EQ(hub.status(0).last_error, "unplugged");
    std::vector<float> values;
    hub.drain([&](const Sample& s) { values.push_back(s.data.axes.value[0]); });
    EXPECT_EQ(values, (std::vector<float>{0, 1, 2, 3, 4}));
    hub.poll(40);
    EXPECT_EQ(hub.status(0).state, DeviceState::streaming);
    EXPECT_EQ(hub.status(0).reconnects, 1u);
    hub.stop();
    EXPECT_EQ(hub.status(0).state, DeviceState::stopped);
}

TEST(DeviceHub, PerDeviceOptionsOverrideTheHubs) {
    ManualTimeSource clock;
    HubOptions o;
    o.reconnect_interval = 10;
    DeviceHub hub(clock, o);
    DeviceOptions slow;
    slow.reconnect_interval = 100;
    slow.queue_capacity = 2;
    hub.add(std::make_unique<FlakyDevice>(false), slow);
    hub.start();
    hub.poll(0);
    hub.poll(10);  // the hub's interval would retry here; this device waits 100
    hub.poll(50);
    EXPECT_EQ(hub.status(0).state, DeviceState::absent);
    hub.poll(100);
    hub.poll(200);  // third attempt connects
    EXPECT_EQ(hub.status(0).state, DeviceState::streaming);
    for (Nanoseconds t = 201; t < 205; ++t) hub.poll(t);
    EXPECT_EQ(hub.status(0).dropped, 3u);  // five samples into a queue of two
}

TEST(DeviceHub, ThreadedDeviceReconnectsByItself) {
    SteadyTimeSource clock;
    HubOptions o;
    o.reconnect_interval = 1'000'000;  // 1 ms
    DeviceHub hub(clock, o);
    hub.add(std::make_unique<FlakyDevice>(true));
    hub.start();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    std::uint64_t received = 0;
    while (hub.status(0).reconnects < 3 && std::chrono::steady_clock::now() < deadline) {
        hub.drain([&](const Sample&) { ++received; });
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    hub.stop();
    hub.drain([&](const Sample&) { ++received; });
    EXPECT_GE(hub.status(0).reconnects, 3u);
    EXPECT_GE(received, 15u);
    EXPECT_EQ(hub.status(0).state, DeviceState::stopped);
}

TEST(DeviceHub, DrainIsInHostTimeOrderAcrossDevices) {
    ManualTimeSource clock;
    DeviceHub hub(clock);
    for (const auto& name : simulated_device_names()) hub.add(make_simulated_device(name, 1));
    hub.start();
    Nanoseconds last = -1;
    std::map<std::string, std::size_t> per_stream;
    for (Nanoseconds t = 0; t <= 1'000'000'000; t += 10'000'000) {
        hub.poll(t);
        hub.drain([&](const Sample& s) {
            EXPECT_GE(s.host_time, last);
            last = s.host_time;
            ++per_stream[hub.streams()[s.stream].channel()];
        });
    }
    EXPECT_EQ(per_stream["kinect.0/depth"], 31u);
    EXPECT_EQ(per_stream["head.0/pose"], 31u);
    EXPECT_EQ(hub.depth_pool().in_use(), 0u);  // drain released every frame
    EXPECT_THROW(make_simulated_device("kinect.9", 1), std::invalid_argument);
}

TEST(DeviceHub, AConsumerThatHoldsEveryDepthFrameCostsFramesNotBlocking) {
    ManualTimeSource clock;
    DeviceHub hub(clock);
    hub.add(make_simulated_device("kinect.0", 1));
    hub.start();
    for (Nanoseconds t = 0; t <= 1'000'000'000; t += 10'000'000) hub.poll(t);  // nobody drains
    EXPECT_EQ(hub.depth_pool().in_use(), hub.depth_pool().capacity());
    EXPECT_EQ(hub.status(0).dropped, 31u - hub.depth_pool().capacity());
    std::uint32_t last = 0;
    hub.drain([&](const Sample& s) { last = s.sequence; });
    EXPECT_EQ(last, 7u);
    EXPECT_EQ(hub.depth_pool().in_use(), 0u);
}
