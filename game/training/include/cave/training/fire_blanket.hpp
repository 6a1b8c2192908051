#pragma once
// A fire blanket (EN 1869) as a PBD cloth (engine/physics, XPBD): it waits folded in its
// holder on the wall; taken, it hangs from its two tabs, which the trainee holds out along
// the aim ray (the hand in the CAVE, the mouse's ray on a desktop); let go, it falls and
// drapes over what is under it -- the pan, the stove, the counters, the floor -- and the
// hand pushes it about. cover() says how much of a pan's rim it lies on: a blanket that
// covers the whole rim starves the oil's flames (oil_pan.hpp). Taken again where it lies,
// it is lifted by its tabs. Stepped by the game's fixed step with the serial solver, so it
// is the same on any thread count and in the state hash.
#include <cstdint>
#include <memory>
#include <vector>

#include "cave/physics/pbd.hpp"

namespace cave::training {

struct FireBlanketSpec {
    vec3 holder{0.0f};  // where its tabs hang in the holder, world
    float size_m = 1.0f;  // square
    std::uint32_t particles = 12;  // per side
    float mass_kg = 0.5f;
    float hold_distance_m = 0.9f;  // the tabs, held out at arm's length along the aim from the hand
    float reach_m = 1.1f;  // how near the holder (or the blanket lying) the hand must be to take it
};

class FireBlanket {
public:
    enum class State : std::uint8_t { stowed, held, laid };

    // `colliders`: what it drapes over (planes, boxes, cylinders); the hand is added to them.
    FireBlanket(FireBlanketSpec spec, std::vector<Collider> colliders);

    // Takes it by the tabs: from the holder (it unfolds hanging from the hands) or from where
    // it lies. The aim is the direction the tabs are held out along.
    void take(vec3 hand, vec3 aim);
    void release();  // let go: it falls where it is
    void step(float dt, vec3 hand, vec3 aim);
    // Whether the hand can take it: near the holder while stowed, near its tabs once laid.
    bool in_reach(vec3 hand) const;

    // The share of a pan's rim (a circle at rim_centre) under the blanket, lying on it:
    // 16 points round the rim and its centre, each covered where the cloth above it lies
    // within a few centimetres of the rim's height.
    double cover(vec3 rim_centre, float radius) const;

    State state() const { return state_; }
    const FireBlanketSpec& spec() const { return spec_; }
    const Particles& particles() const { return cloth_.particles; }  // none while stowed
    const std::vector<std::uint32_t>& triangles() const { return triangles_; }
    std::uint32_t columns() const { return spec_.particles; }
    std::uint64_t state_hash() const;

private:
    void hold_points(vec3 hand, vec3 aim, vec3& left, vec3& right);
    void pin_tabs(vec3 left, vec3 right, bool moving);  // moving: from where they were, stopped by what they meet
    vec3 move_tab(vec3 from, vec3 to) const;

    FireBlanketSpec spec_;
    PbdSystem cloth_;
    std::vector<std::uint32_t> triangles_;
    State state_ = State::stowed;
    vec3 side_{1.0f, 0.0f, 0.0f};  // the tabs' line, kept when the aim is vertical
    float tab_inverse_mass_ = 0;
    std::size_t hand_collider_ = 0;
};

}  // namespace cave::training
