#pragma once
// The World owns entities, their components and world-wide resources. Systems receive
// it by reference: there are no singletons.
//
//   World world;
//   Entity e = world.create();
//   world.add<Position>(e, 1.0f, 2.0f);
//   world.view<Position, Velocity>().each([](Entity, Position& p, Velocity& v) { ... });
//
// Structural changes (add/remove/destroy) to a pool that a view is iterating are
// rejected with std::logic_error; record them in commands() and they run at flush()
// (the schedule flushes after every system). Creating entities is always allowed.
#include <functional>
#include <memory>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

#include "cave/ecs/component_pool.hpp"
#include "cave/ecs/entity.hpp"

namespace cave {

class World;

// Deferred structural changes, applied in recording order by World::flush().
class CommandBuffer {
public:
    void destroy(Entity e);
    template <class T>
    void add(Entity e, T value);  // skipped if e is dead by then
    template <class T>
    void remove(Entity e);
    void call(std::function<void(World&)> fn) { commands_.push_back(std::move(fn)); }
    bool empty() const { return commands_.empty(); }
    std::size_t size() const { return commands_.size(); }

private:
    friend class World;
    std::vector<std::function<void(World&)>> commands_;
};

template <class... Ts>
class View;

class World {
public:
    World() = default;
    World(const World&) = delete;
    World& operator=(const World&) = delete;

    Entity create() { return entities_.create(); }
    // Removes every component and frees the handle; false for a dead/stale handle.
    bool destroy(Entity e);
    bool alive(Entity e) const { return entities_.alive(e); }
    std::size_t entity_count() const { return entities_.alive_count(); }
    const EntityRegistry& entities() const { return entities_; }
    EntityRegistry& entities_for_testing() { return entities_; }

    template <class T, class... Args>
    T& add(Entity e, Args&&... args) {
        require_alive(e, "add");
        return pool<T>().add(e, std::forward<Args>(args)...);
    }
    template <class T>
    bool remove(Entity e) {
        auto* p = find_pool<T>();
        return p != nullptr && p->remove(e);
    }
    template <class T>
    bool has(Entity e) const {
        const auto* p = find_pool<T>();
        return p != nullptr && p->contains(e);
    }
    template <class T>
    T* try_get(Entity e) {
        auto* p = find_pool<T>();
        return p ? p->try_get(e) : nullptr;
    }
    template <class T>
    const T* try_get(Entity e) const {
        const auto* p = find_pool<T>();
        return p ? p->try_get(e) : nullptr;
    }
    template <class T>
    T& get(Entity e) {
        return pool<T>().get(e);
    }
    template <class T>
    const T& get(Entity e) const {
        const T* p = try_get<T>(e);
        if (!p) throw std::logic_error("World: entity has no " + std::string(type_name<T>()));
        return *p;
    }

    template <class T>
    ComponentPool<T>& pool() {
        const auto id = type_id<T>();
        if (id >= pools_.size()) pools_.resize(id + 1);
        if (!pools_[id]) pools_[id] = std::make_unique<ComponentPool<T>>();
        return static_cast<ComponentPool<T>&>(*pools_[id]);
    }
    template <class T>
    ComponentPool<T>* find_pool() {
        const auto id = type_id<T>();
        return id < pools_.size() ? static_cast<ComponentPool<T>*>(pools_[id].get()) : nullptr;
    }
    template <class T>
    const ComponentPool<T>* find_pool() const {
        return const_cast<World*>(this)->find_pool<T>();
    }

    template <class... Ts>
    View<Ts...> view() {
        return View<Ts...>(find_pool<Ts>()...);
    }

    CommandBuffer& commands() { return commands_; }
    // Runs recorded commands (and any they record) until none are left.
    void flush();

    // World-wide resources by type (asset stores, the job system, ...). The World owns
    // values given to set_resource; set_resource_ref stores a pointer it does not own.
    template <class T>
    T& set_resource(T value) {
        auto owned = std::make_shared<T>(std::move(value));
        T& ref = *owned;
        resources_[type_id<T>()] = std::move(owned);
        return ref;
    }
    template <class T>
    void set_resource_ref(T& value) {
        resources_[type_id<T>()] = std::shared_ptr<T>(&value, [](T*) {});
    }
    template <class T>
    T* find_resource() {
        auto it = resources_.find(type_id<T>());
        return it == resources_.end() ? nullptr : static_cast<T*>(it->second.get());
    }
    template <class T>
    T& resource() {
        if (T* r = find_resource<T>()) return *r;
        throw std::logic_error("World: no resource " + std::string(type_name<T>()));
    }

private:
    void require_alive(Entity e, const char* what) const;

    EntityRegistry entities_;
    std::vector<std::unique_ptr<PoolBase>> pools_;
    std::unordered_map<std::uint32_t, std::shared_ptr<void>> resources_;
    CommandBuffer commands_;
};

template <class T>
void CommandBuffer::add(Entity e, T value) {
    commands_.emplace_back([e, v = std::move(value)](World& w) mutable {
        if (w.alive(e)) w.add<T>(e, std::move(v));
    });
}

template <class T>
void CommandBuffer::remove(Entity e) {
    commands_.emplace_back([e](World& w) { w.remove<T>(e); });
}

// Iterates entities that have all of Ts, walking the smallest of the pools.
template <class... Ts>
class View {
public:
    explicit View(ComponentPool<Ts>*... pools) : pools_(pools...) {}

    // fn(Entity, Ts&...) or fn(Ts&...).
    template <class Fn>
    void each(Fn&& fn) {
        if (!(std::get<ComponentPool<Ts>*>(pools_) && ...)) return;
        const std::size_t lead = smallest(std::index_sequence_for<Ts...>{});
        LockAll lock(pools_);
        dispatch(fn, lead, std::index_sequence_for<Ts...>{});
    }

    // Upper bound of the number of entities each() visits.
    std::size_t size_hint() const {
        if (!(std::get<ComponentPool<Ts>*>(pools_) && ...)) return 0;
        std::size_t n = static_cast<std::size_t>(-1);
        ((n = std::min(n, std::get<ComponentPool<Ts>*>(pools_)->size())), ...);
        return n;
    }

    // The entities visited, in order (allocates; for tests and tools).
    std::vector<Entity> entities() {
        std::vector<Entity> out;
        each([&](Entity e, Ts&...) { out.push_back(e); });
        return out;
    }

private:
    using Pools = std::tuple<ComponentPool<Ts>*...>;

    struct LockAll {
        explicit LockAll(Pools& p) : pools(p) {
            std::apply([](auto*... x) { (x->lock(), ...); }, pools);
        }
        ~LockAll() {
            std::apply([](auto*... x) { (x->unlock(), ...); }, pools);
        }
        Pools& pools;
    };

    template <std::size_t... Is>
    std::size_t smallest(std::index_sequence<Is...>) const {
        std::size_t best = 0, best_size = static_cast<std::size_t>(-1);
        ((std::get<Is>(pools_)->size() < best_size ? (best = Is, best_size = std::get<Is>(pools_)->size()) : 0), ...);
        return best;
    }

    template <class Fn, std::size_t... Is>
    void dispatch(Fn& fn, std::size_t lead, std::index_sequence<Is...>) {
        ((lead == Is ? (iterate<Is>(fn), 0) : 0), ...);
    }

    // Walks pool Lead densely; the other components come through their sparse arrays.
    template <std::size_t Lead, class Fn>
    void iterate(Fn& fn) {
        auto* lead_pool = std::get<Lead>(pools_);
        const auto entities = lead_pool->entities();
        for (std::size_t i = 0; i < entities.size(); ++i) {
            const Entity e = entities[i];
            std::tuple<Ts*...> values{fetch<Lead, Ts>(i, e)...};
            if (!(std::get<Ts*>(values) && ...)) continue;
            if constexpr (std::is_invocable_v<Fn&, Entity, Ts&...>) fn(e, *std::get<Ts*>(values)...);
            else fn(*std::get<Ts*>(values)...);
        }
    }

    template <std::size_t Lead, class T>
    T* fetch(std::size_t i, Entity e) {
        auto* pool = std::get<ComponentPool<T>*>(pools_);
        if constexpr (std::is_same_v<std::tuple_element_t<Lead, std::tuple<Ts...>>, T>) {
            return &pool->value_at(i);
        } else {
            // Components added together sit at the same dense index in both pools: check
            // that first and skip the sparse lookup (the common case for systems).
            const auto others = pool->entities();
            if (i < others.size() && others[i] == e) return &pool->value_at(i);
            return pool->try_get(e);
        }
    }

    Pools pools_;
};

}  // namespace cave
