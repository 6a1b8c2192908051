#version 450
#extension GL_GOOGLE_include_directive : require
// Forward pass: one instanced draw per (mesh primitive, material) batch.
#include "forward_interface.glsl"

void main() {
    emit(in_model, in_position, in_normal);
}
