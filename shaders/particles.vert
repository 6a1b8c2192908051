#version 450
// Camera-facing particle sprites: one instance per particle, six vertices per quad made
// here from the view's right and up vectors (no vertex buffer).
layout(location = 0) in vec4 in_position_size;  // per instance: xyz, w: size
layout(location = 1) in vec4 in_color;
layout(location = 2) in vec4 in_sprite;  // the flip-book's frame (< 0: none), columns, rows; soft distance (m)
layout(push_constant) uniform Push {
    mat4 view_projection;
    vec4 right;  // camera right in world space
    vec4 up;     // camera up in world space
    vec4 depth;  // the projection's z terms (for view distances), soft particles on (z)
} pc;
layout(location = 0) out vec2 out_offset;  // -1..1 across the sprite
layout(location = 1) out vec4 out_color;
layout(location = 2) flat out vec4 out_sprite;

const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(1, -1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(-1, 1));

void main() {
    vec2 c = corners[gl_VertexIndex];
    float half_size = in_position_size.w * 0.5;
    vec3 world = in_position_size.xyz + (pc.right.xyz * c.x + pc.up.xyz * c.y) * half_size;
    out_offset = c;
    out_color = in_color;
    out_sprite = in_sprite;
    gl_Position = pc.view_projection * vec4(world, 1.0);
}
