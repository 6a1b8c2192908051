#version 450
#extension GL_GOOGLE_include_directive : require
// One colour of isometric bending constraints, Q = k k^T (pbd.hpp).
#include "pbd_common.glsl"

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id >= pc.count) return;
    uint c = pc.first + id;
    Bending b = bending[c];
    vec4 x0 = work[b.p.x], x1 = work[b.p.y], x2 = work[b.p.z], x3 = work[b.p.w];
    precise vec3 v = b.k.x * x0.xyz + b.k.y * x1.xyz + b.k.z * x2.xyz + b.k.w * x3.xyz;
    precise float vv = dot(v, v);
    precise float C = 0.5 * vv;
    precise float wk = x0.w * (b.k.x * b.k.x) + x1.w * (b.k.y * b.k.y) + x2.w * (b.k.z * b.k.z) + x3.w * (b.k.w * b.k.w);
    precise float denom = wk * vv;
    if (denom + pc.alpha < 1e-12) return;
    uint l = pc.lambda_offset + c;
    precise float dl = (-C - pc.alpha * lambda[l]) / (denom + pc.alpha);
    lambda[l] += dl;
    work[b.p.x] = vec4(work[b.p.x].xyz + ((x0.w * dl) * b.k.x) * v, x0.w);
    work[b.p.y] = vec4(work[b.p.y].xyz + ((x1.w * dl) * b.k.y) * v, x1.w);
    work[b.p.z] = vec4(work[b.p.z].xyz + ((x2.w * dl) * b.k.z) * v, x2.w);
    work[b.p.w] = vec4(work[b.p.w].xyz + ((x3.w * dl) * b.k.w) * v, x3.w);
}
