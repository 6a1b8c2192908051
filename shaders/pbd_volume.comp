#version 450
#extension GL_GOOGLE_include_directive : require
// One colour of tetrahedral volume constraints (the paper's eqs. 5-14).
#include "pbd_common.glsl"

void main() {
    uint id = gl_GlobalInvocationID.x;
    if (id >= pc.count) return;
    uint c = pc.first + id;
    Tetra t = tetra[c];
    vec4 q1 = work[t.p.x], q2 = work[t.p.y], q3 = work[t.p.z], q4 = work[t.p.w];
    precise vec3 p21 = q2.xyz - q1.xyz, p31 = q3.xyz - q1.xyz, p41 = q4.xyz - q1.xyz;
    const float sixth = 1.0 / 6.0;
    precise vec3 g1 = cross(p31, p41) * sixth;
    precise vec3 g2 = cross(p41, p21) * sixth;
    precise vec3 c3 = cross(p21, p31);
    precise vec3 g3 = c3 * sixth;
    precise vec3 g0 = -(g1 + g2 + g3);
    precise float C = dot(c3, p41) * sixth - t.rest.x;
    precise float denom = q1.w * dot(g0, g0) + q2.w * dot(g1, g1) + q3.w * dot(g2, g2) + q4.w * dot(g3, g3);
    if (denom < 1e-18) return;
    uint l = pc.lambda_offset + c;
    precise float dl = (-C - pc.alpha * lambda[l]) / (denom + pc.alpha);
    lambda[l] += dl;
    work[t.p.x] = vec4(work[t.p.x].xyz + (q1.w * dl) * g0, q1.w);
    work[t.p.y] = vec4(work[t.p.y].xyz + (q2.w * dl) * g1, q2.w);
    work[t.p.z] = vec4(work[t.p.z].xyz + (q3.w * dl) * g2, q3.w);
    work[t.p.w] = vec4(work[t.p.w].xyz + (q4.w * dl) * g3, q4.w);
}
