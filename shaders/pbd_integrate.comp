#version 450
#extension GL_GOOGLE_include_directive : require
// Gravity, external forces and wind; the speed bound; the predicted positions (pbd.cpp integrate()).
#include "pbd_common.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    vec4 p = state[i];
    if (p.w == 0.0) {
        work[i] = p;
        return;
    }
    vec3 v0 = velocity[i].xyz;
    precise vec3 v = v0 + pc.h * (pc.gravity.xyz + force[i].xyz * p.w + pc.wind.w * (pc.wind.xyz - v0));
    precise float speed = length(v);
    if (!(speed <= pc.max_speed)) v = speed > 0.0 && !isinf(speed) && !isnan(speed) ? v * (pc.max_speed / speed) : vec3(0.0);
    velocity[i] = vec4(v, 0.0);
    precise vec3 x = p.xyz + pc.h * v;
    work[i] = vec4(x, p.w);
}
