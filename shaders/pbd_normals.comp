#version 450
// Vertex normals of a mesh drawn straight from the PBD state buffer: per particle, the
// area-weighted sum of its triangles' normals (the same rule as the CPU's soft-body mesh).
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) readonly buffer State { vec4 state[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Normals { vec4 normals[]; };
layout(std430, set = 0, binding = 2) readonly buffer Offsets { uint offsets[]; };  // per particle: its triangles in `incident`
layout(std430, set = 0, binding = 3) readonly buffer Incident { uint incident[]; };
layout(std430, set = 0, binding = 4) readonly buffer Triangles { uint indices[]; };

layout(push_constant) uniform Push { uint count; } pc;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.count) return;
    vec3 sum = vec3(0.0);
    for (uint k = offsets[i]; k < offsets[i + 1]; ++k) {
        uint t = incident[k];
        vec3 a = state[indices[3 * t]].xyz, b = state[indices[3 * t + 1]].xyz, c = state[indices[3 * t + 2]].xyz;
        sum += cross(b - a, c - a);
    }
    float len = length(sum);
    normals[i] = vec4(len > 1e-12 ? sum / len : vec3(0.0, 1.0, 0.0), 0.0);
}
