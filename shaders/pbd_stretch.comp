#version 450
#extension GL_GOOGLE_include_directive : require
// One colour of stretch constraints (the paper's eqs. 2-4 with XPBD compliance).
#include "pbd_common.glsl"

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id >= pc.count) return;
    uint c = pc.first + id;
    Stretch s = stretch[c];
    vec4 pa = work[s.a], pb = work[s.b];
    precise float w = pa.w + pb.w;
    if (w == 0.0) return;
    precise vec3 d = pa.xyz - pb.xyz;
    precise float len = length(d);
    if (len < 1e-9) return;
    precise vec3 n = d * (1.0 / len);
    precise float C = len - s.rest;
    uint l = pc.lambda_offset + c;
    precise float dl = (-C - pc.alpha * lambda[l]) / (w + pc.alpha);
    lambda[l] += dl;
    // In place, one particle after the other, as the reference (a repeated particle sees the first update).
    work[s.a] = vec4(work[s.a].xyz + (pa.w * dl) * n, pa.w);
    work[s.b] = vec4(work[s.b].xyz - (pb.w * dl) * n, pb.w);
}
