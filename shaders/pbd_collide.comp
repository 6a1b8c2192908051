#version 450
#extension GL_GOOGLE_include_directive : require
// Planes, spheres, capsules, boxes and cylinders, in order; friction in the last iteration (pbd.cpp collide()).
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
        } else if (c.shape.x == 3.0) {
            // Box from a (min) to b (max): outside, away from its nearest point; inside,
            // out through the nearest face (-x, +x, -y, +y, -z, +z; ties: the first).
            precise vec3 d = x - clamp(x, c.a.xyz, c.b.xyz);
            precise float dd = dot(d, d);
            if (dd > 0.0) {
                if (dd >= pc.margin * pc.margin) continue;
                precise float len = sqrt(dd);
                normal = d * (1.0 / len);
                depth = pc.margin - len;
            } else {
                float faces[6] = float[6](x.x - c.a.x, c.b.x - x.x, x.y - c.a.y, c.b.y - x.y, x.z - c.a.z, c.b.z - x.z);
                int nearest = 0;
                for (int f = 1; f < 6; ++f)
                    if (faces[f] < faces[nearest]) nearest = f;
                normal = vec3(0.0);
                normal[nearest / 2] = (nearest % 2) == 0 ? -1.0 : 1.0;
                depth = faces[nearest] + pc.margin;
            }
        } else if (c.shape.x == 4.0) {
            // Cylinder with flat caps, axis a-b: out through the nearest cap or the side.
            precise vec3 ab = c.b.xyz - c.a.xyz;
            precise float len = length(ab);
            if (len < 1e-9) continue;
            precise vec3 axis = ab * (1.0 / len);
            precise float along = dot(x - c.a.xyz, axis);
            precise vec3 radial = (x - c.a.xyz) - along * axis;
            precise float r = length(radial);
            if (along <= -pc.margin || along >= len + pc.margin || r >= c.shape.y + pc.margin) continue;
            precise float top = len + pc.margin - along, bottom = along + pc.margin, side = c.shape.y + pc.margin - r;
            if (top <= bottom && top <= side) {
                normal = axis;
                depth = top;
            } else if (bottom <= side) {
                normal = -axis;
                depth = bottom;
            } else {
                normal = r > 1e-9 ? radial * (1.0 / r) : (abs(axis.y) < 0.9 ? normalize(cross(axis, vec3(0.0, 1.0, 0.0))) : vec3(1.0, 0.0, 0.0));
                depth = side;
            }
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
