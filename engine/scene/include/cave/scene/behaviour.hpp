#pragma once
// Behaviours are the scripting hook, like Unity's MonoBehaviour: small objects with
// start/update that get the world and their entity. Scenes name them by type; a
// registry maps type names to factories that read their parameters from JSON.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "cave/core/config.hpp"
#include "cave/ecs/schedule.hpp"

namespace cave {

class BehaviourScript {
public:
    virtual ~BehaviourScript() = default;
    virtual void start(World&, Entity) {}
    // Runs in the fixed-update phase, context.dt is the fixed step. Structural changes
    // to the world go through world.commands().
    virtual void update(World&, Entity, const FrameContext&) {}
};

struct Behaviour {
    std::vector<std::unique_ptr<BehaviourScript>> scripts;
    bool started = false;
};

class BehaviourRegistry {
public:
    using Factory = std::function<std::unique_ptr<BehaviourScript>(const ConfigNode& params)>;

    // A registry with the engine's built-in behaviours ("spin", "bob").
    static BehaviourRegistry with_builtins();

    void add(std::string type, Factory factory);
    bool contains(const std::string& type) const { return factories_.count(type) != 0; }
    // Throws ConfigError naming `params` if the type is unknown or its parameters are bad.
    std::unique_ptr<BehaviourScript> create(const std::string& type, const ConfigNode& params) const;
    std::vector<std::string> types() const;

private:
    std::map<std::string, Factory> factories_;
};

// Calls start() once, then update() every fixed step, on every Behaviour.
void run_behaviours(World& world, const FrameContext& context);

}  // namespace cave
