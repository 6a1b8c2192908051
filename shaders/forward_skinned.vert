#version 450
#extension GL_GOOGLE_include_directive : require
// Forward pass for skinned meshes: linear blend skinning with a joint palette per
// instance (glTF: joint matrix = inverse(mesh world) * joint world * inverse bind).
#include "forward_interface.glsl"

layout(location = 9) in uvec4 in_instance_extra;  // x: first joint matrix of this instance
layout(location = 10) in uvec4 in_joints;
layout(location = 11) in vec4 in_weights;

layout(std430, set = 2, binding = 0) readonly buffer JointPalette {
    mat4 joint_matrices[];
};

void main() {
    uint base = in_instance_extra.x;
    mat4 skin = in_weights.x * joint_matrices[base + in_joints.x] + in_weights.y * joint_matrices[base + in_joints.y] +
                in_weights.z * joint_matrices[base + in_joints.z] + in_weights.w * joint_matrices[base + in_joints.w];
    emit(in_model * skin, in_position, in_normal);
}
