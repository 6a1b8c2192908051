#include "cave/sim_devices/synthetic_person.hpp"

#include <algorithm>
#include <cmath>

namespace cave {

namespace {

constexpr vec3 up{0.0f, 1.0f, 0.0f};

// The body's frame and its trunk's joints: what every part and joint is placed from.
struct Frame {
    quat yaw, torso;  // the body's turn, and the torso's (turn and lean)
    vec3 feet;
    float s;  // scale: height / 1.75 m
    vec3 hip, shoulders, head;  // person frame (feet at the origin, facing -z)

    vec3 world(vec3 local) const { return feet + yaw * local; }
};

Frame skeleton(const PersonPose& p) {
    Frame k;
    k.s = p.height / 1.75f;
    k.yaw = glm::angleAxis(p.yaw, up);
    const quat lean = glm::angleAxis(-p.lean, vec3{1.0f, 0.0f, 0.0f});  // the head goes towards -z
    k.torso = k.yaw * lean;
    k.feet = p.feet;
    const float crouch = std::clamp(p.crouch, 0.0f, 1.0f);
    // Squatting drops the hips and moves them back over the heels.
    k.hip = vec3{0.0f, 0.92f - 0.42f * crouch, 0.12f * crouch} * k.s;
    k.shoulders = k.hip + lean * up * (0.50f * k.s);
    k.head = k.shoulders + lean * up * (0.20f * k.s);
    return k;
}

// A box from a to b (person frame), `thick` across.
BodyPart limb(const Frame& k, vec3 a, vec3 b, vec2 thick) {
    const vec3 d = b - a;
    const float length = glm::length(d);
    const quat along = length > 1e-6f ? quat(up, d / length) : quat(1, 0, 0, 0);
    return {BodyShape::box, k.world(0.5f * (a + b)), k.yaw * along, vec3{thick.x, length, thick.y}};
}

// The arm's direction for a raise angle: sideways (away from the body) blended to forwards.
vec3 arm_direction(float raise, float forward, float side) {
    const float plane = std::clamp(forward, 0.0f, 1.0f) * 1.5707963f;
    return {side * std::sin(raise) * std::cos(plane), -std::cos(raise), -std::sin(raise) * std::sin(plane)};
}

// An arm's joints (person frame) and its direction; `side` -1 is the person's left (-x).
struct Arm {
    vec3 shoulder, elbow, wrist, direction;
};
Arm arm(const Frame& k, const PersonPose& p, const quat& lean, float side) {
    Arm a;
    a.shoulder = k.shoulders + lean * vec3{side * 0.19f * k.s, -0.03f * k.s, 0.0f};
    a.direction = lean * arm_direction(side < 0 ? p.left_arm : p.right_arm, p.arms_forward, side);
    a.elbow = a.shoulder + a.direction * (0.30f * k.s);
    a.wrist = a.elbow + a.direction * (0.26f * k.s);
    return a;
}

struct Leg {
    vec3 hip, knee, ankle;
};
Leg leg(const Frame& k, float side) {
    Leg l;
    l.hip = k.hip + vec3{side * 0.10f * k.s, 0.0f, 0.0f};
    l.ankle = vec3{side * 0.11f * k.s, 0.07f * k.s, 0.0f};
    const float bone = 0.44f * k.s, reach = glm::length(l.ankle - l.hip);
    // The knee bends forwards, as far as the two leg bones allow.
    const float bend = reach < 2.0f * bone ? std::sqrt(bone * bone - 0.25f * reach * reach) : 0.0f;
    l.knee = 0.5f * (l.hip + l.ankle) + vec3{0.0f, 0.0f, -bend};
    return l;
}

}  // namespace

std::size_t body_part_count() { return 17; }

vec3 head_centre(const PersonPose& pose) {
    const Frame k = skeleton(pose);
    return k.world(k.head);
}

std::array<vec3, 2> fist_centres(const PersonPose& pose) {
    const std::vector<BodyPart> parts = body_parts(pose);
    return {parts[6].centre, parts[10].centre};  // head, neck, torso, then per arm: shoulder, upper, fore, fist
}

std::array<vec3, skeleton_joint_count> skeleton_joints(const PersonPose& p) {
    // The same construction as body_parts (below), its joints rather than its parts.
    const Frame k = skeleton(p);
    const float s = k.s;
    const quat lean = glm::inverse(k.yaw) * k.torso;
    std::array<vec3, skeleton_joint_count> j{};
    const auto set = [&](SkeletonJoint which, vec3 local) { j[static_cast<std::size_t>(which)] = k.world(local); };
    set(SkeletonJoint::head, k.head);
    set(SkeletonJoint::neck, k.shoulders + lean * up * (0.05f * s));
    set(SkeletonJoint::torso, k.hip + lean * up * (0.26f * s));
    for (float side : {-1.0f, 1.0f}) {
        const bool left = side < 0;  // facing -z, the person's left is -x
        const Arm a = arm(k, p, lean, side);
        set(left ? SkeletonJoint::left_shoulder : SkeletonJoint::right_shoulder, a.shoulder);
        set(left ? SkeletonJoint::left_elbow : SkeletonJoint::right_elbow, a.elbow);
        set(left ? SkeletonJoint::left_hand : SkeletonJoint::right_hand, a.wrist + a.direction * (0.05f * s));
        const Leg l = leg(k, side);
        set(left ? SkeletonJoint::left_hip : SkeletonJoint::right_hip, l.hip);
        set(left ? SkeletonJoint::left_knee : SkeletonJoint::right_knee, l.knee);
        set(left ? SkeletonJoint::left_foot : SkeletonJoint::right_foot, l.ankle + vec3{0.0f, -0.035f * s, -0.06f * s});
    }
    return j;
}

std::vector<BodyPart> body_parts(const PersonPose& p) {
    const Frame k = skeleton(p);
    const float s = k.s;
    const quat lean = glm::inverse(k.yaw) * k.torso;
    std::vector<BodyPart> parts;
    parts.reserve(body_part_count());

    parts.push_back({BodyShape::ellipsoid, k.world(k.head), k.torso, vec3{0.16f, 0.22f, 0.20f} * s});
    parts.push_back(limb(k, k.shoulders - lean * up * (0.02f * s), k.shoulders + lean * up * (0.11f * s), vec2{0.11f, 0.11f} * s));  // neck
    parts.push_back({BodyShape::box, k.world(k.hip + lean * up * (0.26f * s)), k.torso, vec3{0.36f, 0.52f, 0.22f} * s});  // torso
    for (float side : {-1.0f, 1.0f}) {
        const Arm a = arm(k, p, lean, side);
        parts.push_back({BodyShape::ellipsoid, k.world(a.shoulder), k.torso, vec3{0.13f, 0.11f, 0.13f} * s});  // the shoulder's round
        parts.push_back(limb(k, a.shoulder, a.elbow, vec2{0.10f, 0.10f} * s));
        parts.push_back(limb(k, a.elbow, a.wrist, vec2{0.08f, 0.08f} * s));
        parts.push_back({BodyShape::ellipsoid, k.world(a.wrist + a.direction * (0.05f * s)), k.torso, vec3{0.09f, 0.10f, 0.09f} * s});  // fist
    }
    for (float side : {-1.0f, 1.0f}) {
        const Leg l = leg(k, side);
        parts.push_back(limb(k, l.hip, l.knee, vec2{0.15f, 0.16f} * s));
        parts.push_back(limb(k, l.knee, l.ankle, vec2{0.11f, 0.12f} * s));
        parts.push_back({BodyShape::box, k.world(l.ankle + vec3{0.0f, -0.035f * s, -0.06f * s}), k.yaw, vec3{0.10f, 0.07f, 0.26f} * s});
    }
    return parts;
}

}  // namespace cave
