#pragma once
// The transform hierarchy, Unity style: every placed entity has a Transform holding its
// local position/rotation/scale relative to its parent and a cached world matrix.
// Setters mark the transform dirty; update_world_transforms() recomputes the world
// matrices of dirty transforms and everything below them, once per frame.
#include <string_view>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/ecs/world.hpp"

namespace cave {

class Transform {
public:
    Transform() = default;
    Transform(vec3 position, quat rotation = quat(1, 0, 0, 0), vec3 scale = vec3(1)) : position_(position), rotation_(rotation), scale_(scale) {}

    vec3 position() const { return position_; }
    quat rotation() const { return rotation_; }
    vec3 scale() const { return scale_; }
    void set_position(vec3 p) {
        position_ = p;
        dirty_ = true;
    }
    void set_rotation(quat r) {
        rotation_ = r;
        dirty_ = true;
    }
    void set_scale(vec3 s) {
        scale_ = s;
        dirty_ = true;
    }
    void set_local(vec3 p, quat r, vec3 s) {
        position_ = p;
        rotation_ = r;
        scale_ = s;
        dirty_ = true;
    }
    // Decomposes an affine matrix (glTF nodes may give one) into position/rotation/scale.
    void set_local_matrix(const mat4& m);

    mat4 local_matrix() const;
    // Valid after update_world_transforms() when !dirty().
    const mat4& world_matrix() const { return world_; }
    vec3 world_position() const { return vec3(world_[3]); }
    bool dirty() const { return dirty_; }

    Entity parent() const { return parent_; }
    Entity first_child() const { return first_child_; }
    Entity next_sibling() const { return next_sibling_; }

private:
    friend void set_parent(World&, Entity, Entity, bool);
    friend void detach_from_parent(World&, Entity);
    friend void update_world_transforms(World&);

    vec3 position_{0.0f};
    quat rotation_{1.0f, 0.0f, 0.0f, 0.0f};
    vec3 scale_{1.0f};
    mat4 world_{1.0f};
    bool dirty_ = true;
    Entity parent_;
    Entity first_child_;
    Entity last_child_;
    Entity next_sibling_;
    Entity prev_sibling_;
};

// Makes `child` the last child of `parent` (null_entity: a root). With keep_world_pose
// the child's local transform is changed so its world pose stays the same. Throws
// std::invalid_argument if the change would make a cycle or either lacks a Transform.
void set_parent(World& world, Entity child, Entity parent, bool keep_world_pose = false);
void detach_from_parent(World& world, Entity child);

// Recomputes cached world matrices where a transform or one of its ancestors changed.
void update_world_transforms(World& world);

// The world matrix computed from the hierarchy now (ignores the cache).
mat4 compute_world_matrix(const World& world, Entity e);

std::vector<Entity> children_of(const World& world, Entity e);
// e and everything below it, parents before children.
std::vector<Entity> subtree_of(const World& world, Entity e);
// Destroys e and its descendants, unlinking e from its parent.
void destroy_subtree(World& world, Entity e);

}  // namespace cave
