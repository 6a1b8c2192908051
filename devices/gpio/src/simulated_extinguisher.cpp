// The extinguisher over the simulator's bouncing timeline, polled on the simulation
// thread: deterministic from the seed whatever the polling pattern.
#include <algorithm>

#include "cave/gpio/edge_timeline.hpp"
#include "cave/gpio/extinguisher_lines.hpp"
#include "cave/gpio/gpio_extinguisher.hpp"

namespace cave {

namespace {

class SimulatedGpioExtinguisher final : public Device {
public:
    SimulatedGpioExtinguisher(std::uint64_t seed, const GpioConfig& config, ContactScript contacts = {})
        : seed_(seed), with_hose_(config.hose.has_value()), lines_(config), sequence_(lines_.size(), 0), contacts_(std::move(contacts)) {}

    std::string id() const override { return gpio_extinguisher_id; }
    std::vector<StreamInfo> streams() const override { return lines_.streams(); }
    bool threaded() const override { return false; }
    bool connect(std::string&) override {
        if (contacts_) {
            // Closed loop: transitions as the contacts change, read by read.
            pending_.clear();
            held_ = {};
            timeline_.emplace(
                [this]() -> std::optional<RawGpioEdge> {
                    if (pending_.empty()) return std::nullopt;
                    const RawGpioEdge e = pending_.front();
                    pending_.erase(pending_.begin());
                    return e;
                },
                seed_, BounceModel{}, true);
        } else {
            timeline_.emplace(extinguisher_script(with_hose_), seed_);  // each connect replays the same script
        }
        started_ = false;
        return true;
    }
    void disconnect() override { timeline_.reset(); }

    ReadResult read(SampleSink& sink, Nanoseconds now, Nanoseconds) override {
        if (!timeline_) return {ReadStatus::lost, "the simulated extinguisher is not connected"};
        if (!started_) {
            started_ = true;
            start_ = now;
            lines_.reset({}, 0);  // everything inactive: pin in, lever released, hose in its holder
        }
        const Nanoseconds t = now - start_;  // the device clock: since connect
        if (contacts_) {
            const ExtinguisherContacts c = contacts_(now);
            const bool want[3] = {c.lever, c.pin, c.hose && with_hose_};
            bool* have[3] = {&held_.lever, &held_.pin, &held_.hose};
            for (std::uint16_t s = 0; s < (with_hose_ ? 3 : 2); ++s) {
                if (want[s] == *have[s]) continue;
                *have[s] = want[s];
                pending_.push_back({s, t, want[s]});
            }
        }
        // Bounded work per read, so a wild jump of `now` cannot stall the simulation;
        // the rest comes on the next reads.
        Nanoseconds flush_to = t;
        for (int n = 0;; ++n) {
            const std::optional<RawGpioEdge> e = timeline_->peek();
            if (!e || e->time > t) break;
            if (n == max_edges_per_read) {
                flush_to = e->time;
                break;
            }
            lines_.raw_edge(e->stream, e->time, e->active);
            timeline_->pop();
        }
        lines_.flush(flush_to);
        lines_.take([&](std::uint16_t stream, Sample& s, Nanoseconds settled) {
            s.host_time = start_ + settled;
            s.sequence = sequence_[stream]++;
            sink.emit_recorded(stream, s);
        });
        return {};
    }

private:
    static constexpr int max_edges_per_read = 10'000;
    std::uint64_t seed_;
    bool with_hose_;
    ExtinguisherLines lines_;
    std::vector<std::uint32_t> sequence_;
    std::optional<BouncingEdgeTimeline> timeline_;
    bool started_ = false;
    Nanoseconds start_ = 0;
    ContactScript contacts_;  // closed loop, when set
    ExtinguisherContacts held_;  // the contacts as last handed to the timeline
    std::vector<RawGpioEdge> pending_;
};

}  // namespace

std::unique_ptr<Device> make_simulated_gpio_extinguisher(std::uint64_t seed, const GpioConfig& config) {
    return std::make_unique<SimulatedGpioExtinguisher>(seed, config);
}

std::unique_ptr<Device> make_scripted_gpio_extinguisher(std::uint64_t seed, const GpioConfig& config, ContactScript script) {
    return std::make_unique<SimulatedGpioExtinguisher>(seed, config, std::move(script));
}

}  // namespace cave
