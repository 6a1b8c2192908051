#version 450
#extension GL_GOOGLE_include_directive : require
// Planes, spheres and capsules, in order; friction in the last iteration (pbd.cpp collide()).
#include "pbd_common.glsl"

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    vec4 p = work[i];
    if (p.w == 0.0) return;
    precise vec3 x = p.xyz;
    for (uint k = 0; k < pc.collider_count; ++k) {
        Collider c = colliders[k];
        precise vec3 normal;
        precise float depth;
        if (c.shape.x == 0.0) {
            normal = c.b.xyz;
            depth = pc.margin - dot(x - c.a.xyz, normal);
        } else {
            precise vec3 centre = c.a.xyz;
            if (c.shape.x == 2.0) {
                precise vec3 ab = c.b.xyz - c.a.xyz;
                precise float t = clamp(dot(x - c.a.xyz, ab) * (1.0 / max(dot(ab, ab), 1e-12)), 0.0, 1.0);
                centre = c.a.xyz + t * ab;
            }
            precise vec3 d = x - centre;
            precise float reach = c.shape.y + pc.margin;
            if (dot(d, d) >= reach * reach) continue;
            precise float len = length(d);
            normal = len > 1e-9 ? d * (1.0 / len) : vec3(0.0, 1.0, 0.0);
            depth = reach - len;
        }
        if (depth <= 0.0) continue;
        x += depth * normal;
        if (pc.last_iteration != 0u) {
            precise vec3 moved = x - state[i].xyz;
            precise vec3 tangential = moved - dot(moved, normal) * normal;
            x -= c.shape.z * tangential;
        }
    }
    work[i] = vec4(x, p.w);
}
