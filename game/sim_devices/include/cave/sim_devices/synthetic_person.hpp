#pragma once
// A posable stand-in person for the synthetic depth camera: boxes and ellipsoids sized
// like an adult (1.75 m by default, the head a 16 x 22 x 20 cm ellipsoid whose centre is
// the head position the tracker should report), standing, walking, squatting, bending
// forward and raising either arm. Pure geometry; the camera draws the parts.
#include <array>
#include <vector>

#include "cave/core/math.hpp"
#include "cave/depth/skeleton_tracker.hpp"

namespace cave {

struct PersonPose {
    vec3 feet{0.0f};  // the floor point between the feet, CAVE frame
    float yaw = 0.0f;  // radians about +y; 0 faces -z (the centre wall)
    float height = 1.75f;  // standing height, m; every length scales with it
    float crouch = 0.0f;  // 0 standing .. 1 squatting (the hips drop 0.42 m)
    float lean = 0.0f;  // the torso bent forward about the hips, radians
    float left_arm = 0.0f;  // arm raised from hanging, radians (pi: straight up)
    float right_arm = 0.0f;
    float arms_forward = 0.0f;  // 0 raised sideways .. 1 raised to the front
};

enum class BodyShape : std::uint8_t { box, ellipsoid };

struct BodyPart {
    BodyShape shape;
    vec3 centre;  // CAVE frame
    quat rotation;
    vec3 size;  // full extents along the part's axes, m
};

// Always the same number of parts in the same order, so a renderer can keep one entity per part.
std::vector<BodyPart> body_parts(const PersonPose& pose);
std::size_t body_part_count();
vec3 head_centre(const PersonPose& pose);  // the truth the tracker is measured against
std::array<vec3, 2> fist_centres(const PersonPose& pose);  // left, right: what must never be taken for the head
// The joints' centres, CAVE frame, in the skeleton tracker's order (SkeletonJoint): the
// truth its skeleton is measured against (a hand: the fist's centre; a foot: the foot's).
std::array<vec3, skeleton_joint_count> skeleton_joints(const PersonPose& pose);

}  // namespace cave
