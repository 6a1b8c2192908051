#pragma once
// Component storage as a sparse set: a paged sparse array maps an entity's index to a
// slot in dense arrays of entities and values. Add, remove (swap with the last) and get
// are O(1); iteration walks the dense arrays, which are contiguous.
// The dense entity array stores full handles, so a stale handle never matches.
#include <algorithm>
#include <cstdint>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cave/ecs/entity.hpp"
#include "cave/ecs/type_name.hpp"

namespace cave {

class PoolBase {
public:
    virtual ~PoolBase() = default;
    virtual bool remove(Entity e) = 0;  // false if absent
    virtual std::string_view component_name() const = 0;

    bool contains(Entity e) const {
        const std::uint32_t d = dense_index(e.index);
        return d != npos && entities_[d] == e;
    }
    std::size_t size() const { return entities_.size(); }
    std::span<const Entity> entities() const { return entities_; }

    // Views lock the pools they walk: a structural change to a locked pool is a
    // programming error (record it in World::commands() instead).
    void lock() { ++locks_; }
    void unlock() { --locks_; }
    bool locked() const { return locks_ > 0; }

protected:
    static constexpr std::uint32_t npos = 0xFFFFFFFFu;
    static constexpr std::uint32_t page_bits = 12;
    static constexpr std::uint32_t page_size = 1u << page_bits;

    std::uint32_t dense_index(std::uint32_t index) const {
        const std::uint32_t page = index >> page_bits;
        if (page >= pages_.size() || !pages_[page]) return npos;
        return pages_[page][index & (page_size - 1)];
    }
    std::uint32_t& sparse_slot(std::uint32_t index) {
        const std::uint32_t page = index >> page_bits;
        if (page >= pages_.size()) pages_.resize(page + 1);
        if (!pages_[page]) {
            pages_[page] = std::make_unique<std::uint32_t[]>(page_size);
            std::fill_n(pages_[page].get(), page_size, npos);
        }
        return pages_[page][index & (page_size - 1)];
    }
    void check_unlocked(const char* what) const {
        if (locked()) {
            throw std::logic_error(std::string("World: ") + what + " of " + std::string(component_name()) +
                                   " while a view iterates it; record it in World::commands() instead");
        }
    }

    std::vector<std::unique_ptr<std::uint32_t[]>> pages_;
    std::vector<Entity> entities_;
    int locks_ = 0;
};

template <class T>
class ComponentPool final : public PoolBase {
public:
    std::string_view component_name() const override { return type_name<T>(); }

    template <class... Args>
    T& add(Entity e, Args&&... args) {
        check_unlocked("add");
        if (contains(e)) throw std::logic_error("World: entity already has " + std::string(component_name()));
        std::uint32_t& slot = sparse_slot(e.index);
        if constexpr (std::is_aggregate_v<T>) values_.push_back(T{std::forward<Args>(args)...});
        else values_.emplace_back(std::forward<Args>(args)...);
        slot = static_cast<std::uint32_t>(entities_.size());
        entities_.push_back(e);
        return values_.back();
    }

    bool remove(Entity e) override {
        if (!contains(e)) return false;
        check_unlocked("remove");
        const std::uint32_t d = dense_index(e.index);
        const std::uint32_t last = static_cast<std::uint32_t>(entities_.size() - 1);
        if (d != last) {
            entities_[d] = entities_[last];
            values_[d] = std::move(values_[last]);
            sparse_slot(entities_[d].index) = d;
        }
        entities_.pop_back();
        values_.pop_back();
        sparse_slot(e.index) = npos;
        return true;
    }

    T* try_get(Entity e) {
        const std::uint32_t d = dense_index(e.index);
        return d != npos && entities_[d] == e ? &values_[d] : nullptr;
    }
    const T* try_get(Entity e) const { return const_cast<ComponentPool*>(this)->try_get(e); }

    T& get(Entity e) {
        if (T* p = try_get(e)) return *p;
        throw std::logic_error("World: entity " + std::to_string(e.index) + ":" + std::to_string(e.generation) + " has no " +
                               std::string(component_name()));
    }

    // Dense value i belongs to entities()[i].
    T& value_at(std::size_t i) { return values_[i]; }
    std::span<T> values() { return values_; }
    std::span<const T> values() const { return values_; }

    void reserve(std::size_t n) {
        entities_.reserve(n);
        values_.reserve(n);
    }

private:
    std::vector<T> values_;
};

}  // namespace cave
