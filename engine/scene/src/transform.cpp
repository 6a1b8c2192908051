#include "cave/scene/transform.hpp"

#include <stdexcept>

#include <glm/gtx/matrix_decompose.hpp>

namespace cave {

mat4 Transform::local_matrix() const {
    mat4 m = glm::mat4_cast(rotation_);
    m[0] *= scale_.x;
    m[1] *= scale_.y;
    m[2] *= scale_.z;
    m[3] = vec4(position_, 1.0f);
    return m;
}

void Transform::set_local_matrix(const mat4& m) {
    vec3 scale, translation, skew;
    vec4 perspective;
    quat rotation;
    if (!glm::decompose(m, scale, rotation, translation, skew, perspective)) {
        throw std::invalid_argument("Transform: matrix cannot be decomposed (singular)");
    }
    set_local(translation, glm::normalize(rotation), scale);
}

void detach_from_parent(World& world, Entity child) {
    auto& t = world.get<Transform>(child);
    if (t.parent_.is_null()) return;
    auto& parent = world.get<Transform>(t.parent_);
    if (t.prev_sibling_.is_null()) parent.first_child_ = t.next_sibling_;
    else world.get<Transform>(t.prev_sibling_).next_sibling_ = t.next_sibling_;
    if (t.next_sibling_.is_null()) parent.last_child_ = t.prev_sibling_;
    else world.get<Transform>(t.next_sibling_).prev_sibling_ = t.prev_sibling_;
    t.parent_ = t.prev_sibling_ = t.next_sibling_ = null_entity;
    t.dirty_ = true;
}

void set_parent(World& world, Entity child, Entity parent, bool keep_world_pose) {
    if (!world.has<Transform>(child)) throw std::invalid_argument("set_parent: child has no Transform");
    if (!parent.is_null()) {
        if (!world.has<Transform>(parent)) throw std::invalid_argument("set_parent: parent has no Transform");
        for (Entity a = parent; !a.is_null(); a = world.get<Transform>(a).parent()) {
            if (a == child) throw std::invalid_argument("set_parent: would make an entity its own ancestor");
        }
    }
    const mat4 world_before = compute_world_matrix(world, child);
    detach_from_parent(world, child);
    if (!parent.is_null()) {
        auto& p = world.get<Transform>(parent);
        auto& t = world.get<Transform>(child);
        t.parent_ = parent;
        t.prev_sibling_ = p.last_child_;
        if (p.last_child_.is_null()) p.first_child_ = child;
        else world.get<Transform>(p.last_child_).next_sibling_ = child;
        p.last_child_ = child;
    }
    auto& t = world.get<Transform>(child);
    if (keep_world_pose) {
        const mat4 parent_world = parent.is_null() ? mat4(1.0f) : compute_world_matrix(world, parent);
        t.set_local_matrix(glm::inverse(parent_world) * world_before);
    }
    t.dirty_ = true;
}

mat4 compute_world_matrix(const World& world, Entity e) {
    mat4 m(1.0f);
    for (Entity cur = e; !cur.is_null();) {
        const auto& t = world.get<Transform>(cur);
        m = t.local_matrix() * m;
        cur = t.parent();
    }
    return m;
}

void update_world_transforms(World& world) {
    auto* pool = world.find_pool<Transform>();
    if (!pool) return;
    // Depth-first from each root, carrying "an ancestor changed". An explicit stack keeps
    // deep hierarchies off the call stack; it is reused between frames by being static
    // per thread (no allocation in steady state).
    struct Item {
        Entity e;
        bool parent_changed;
    };
    thread_local std::vector<Item> stack;
    const auto entities = pool->entities();
    for (std::size_t i = 0; i < entities.size(); ++i) {
        Transform& root = pool->value_at(i);
        if (!root.parent_.is_null()) continue;
        stack.clear();
        stack.push_back({entities[i], false});
        while (!stack.empty()) {
            const Item item = stack.back();
            stack.pop_back();
            Transform& t = pool->get(item.e);
            const bool changed = item.parent_changed || t.dirty_;
            if (changed) {
                t.world_ = t.parent_.is_null() ? t.local_matrix() : pool->get(t.parent_).world_ * t.local_matrix();
                t.dirty_ = false;
            }
            for (Entity c = t.first_child_; !c.is_null(); c = pool->get(c).next_sibling_) stack.push_back({c, changed});
        }
    }
}

std::vector<Entity> children_of(const World& world, Entity e) {
    std::vector<Entity> out;
    for (Entity c = world.get<Transform>(e).first_child(); !c.is_null(); c = world.get<Transform>(c).next_sibling()) {
        out.push_back(c);
    }
    return out;
}

std::vector<Entity> subtree_of(const World& world, Entity e) {
    std::vector<Entity> out{e};
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (!world.has<Transform>(out[i])) continue;
        for (Entity c : children_of(world, out[i])) out.push_back(c);
    }
    return out;
}

void destroy_subtree(World& world, Entity e) {
    if (!world.alive(e)) return;
    if (world.has<Transform>(e)) detach_from_parent(world, e);
    for (Entity d : subtree_of(world, e)) world.destroy(d);
}

}  // namespace cave
