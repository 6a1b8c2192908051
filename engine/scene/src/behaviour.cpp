#include "cave/scene/behaviour.hpp"

#include <cmath>

#include "cave/scene/transform.hpp"

namespace cave {

namespace {

// Rotates the entity about a local axis at a constant rate.
class Spin final : public BehaviourScript {
public:
    Spin(vec3 axis, float degrees_per_second) : axis_(glm::normalize(axis)), rate_(glm::radians(degrees_per_second)) {}
    void update(World& world, Entity e, const FrameContext& context) override {
        auto& t = world.get<Transform>(e);
        t.set_rotation(glm::normalize(t.rotation() * glm::angleAxis(rate_ * static_cast<float>(context.dt), axis_)));
    }

private:
    vec3 axis_;
    float rate_;
};

// Moves the entity up and down around where it started: a sine of the simulation time.
class Bob final : public BehaviourScript {
public:
    Bob(float amplitude, float frequency) : amplitude_(amplitude), frequency_(frequency) {}
    void start(World& world, Entity e) override { origin_ = world.get<Transform>(e).position(); }
    void update(World& world, Entity e, const FrameContext& context) override {
        const double t = context.time + context.dt;
        const auto offset = static_cast<float>(std::sin(2.0 * 3.14159265358979323846 * static_cast<double>(frequency_) * t));
        world.get<Transform>(e).set_position(origin_ + vec3(0.0f, amplitude_ * offset, 0.0f));
    }

private:
    float amplitude_;
    float frequency_;
    vec3 origin_{0.0f};
};

}  // namespace

BehaviourRegistry BehaviourRegistry::with_builtins() {
    BehaviourRegistry r;
    r.add("spin", [](const ConfigNode& p) -> std::unique_ptr<BehaviourScript> {
        p.expect_only({"type", "axis", "degrees_per_second"});
        const vec3 axis = p.get_or<vec3>("axis", vec3(0, 1, 0));
        if (glm::length(axis) < 1e-6f) p["axis"].fail("expected a non-zero axis");
        return std::make_unique<Spin>(axis, p.get_or<float>("degrees_per_second", 45.0f));
    });
    r.add("bob", [](const ConfigNode& p) -> std::unique_ptr<BehaviourScript> {
        p.expect_only({"type", "amplitude", "frequency"});
        return std::make_unique<Bob>(p.get_or<float>("amplitude", 0.1f), p.get_or<float>("frequency", 0.5f));
    });
    return r;
}

void BehaviourRegistry::add(std::string type, Factory factory) { factories_[std::move(type)] = std::move(factory); }

std::unique_ptr<BehaviourScript> BehaviourRegistry::create(const std::string& type, const ConfigNode& params) const {
    auto it = factories_.find(type);
    if (it == factories_.end()) {
        std::string known;
        for (const auto& t : types()) known += (known.empty() ? "" : ", ") + t;
        params["type"].fail("unknown behaviour type \"" + type + "\" (known: " + known + ")");
    }
    return it->second(params);
}

std::vector<std::string> BehaviourRegistry::types() const {
    std::vector<std::string> out;
    for (const auto& [name, factory] : factories_) out.push_back(name);
    return out;
}

void run_behaviours(World& world, const FrameContext& context) {
    world.view<Behaviour>().each([&](Entity e, Behaviour& b) {
        if (!b.started) {
            for (auto& s : b.scripts) s->start(world, e);
            b.started = true;
        }
        for (auto& s : b.scripts) s->update(world, e, context);
    });
}

}  // namespace cave
