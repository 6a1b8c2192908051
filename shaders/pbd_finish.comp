#version 450
#extension GL_GOOGLE_include_directive : require
// Velocities from the change of position, damped; the new positions become the state (pbd.cpp finish_substep()).
#include "pbd_common.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    vec4 p = work[i];
    precise vec3 v = (p.xyz - state[i].xyz) / pc.h * pc.damping;
    velocity[i] = p.w == 0.0 ? vec4(0.0) : vec4(v, 0.0);
    state[i] = p;
}
