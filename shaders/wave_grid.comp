#version 450
// A travelling wave over an N x N grid of vertices, written straight into vertex
// buffers (positions and normals as vec4). The renderer's test of drawing from
// GPU-written buffers, and a stand-in for the PBD solver until it lands.
layout(local_size_x = 64) in;

layout(std430, set = 0, binding = 0) writeonly buffer Positions { vec4 positions[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Normals { vec4 normals[]; };

layout(push_constant) uniform Push {
    uint n;          // vertices per side
    float size;      // edge length of the grid in metres
    float time;      // seconds
    float amplitude; // metres
} pc;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= pc.n * pc.n) return;
    uint x = i % pc.n, z = i / pc.n;
    vec2 p = (vec2(x, z) / float(pc.n - 1) - 0.5) * pc.size;
    float k = 6.2831853 / (pc.size * 0.5);
    float phase = k * (p.x + 0.5 * p.y) - 3.0 * pc.time;
    float y = pc.amplitude * sin(phase);
    // Normal of y = a sin(k (x + z/2) - w t): (-dy/dx, 1, -dy/dz).
    float d = pc.amplitude * k * cos(phase);
    positions[i] = vec4(p.x, y, p.y, 1.0);
    normals[i] = vec4(normalize(vec3(-d, 1.0, -0.5 * d)), 0.0);
}
