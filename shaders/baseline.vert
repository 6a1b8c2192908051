#version 450
// The benchmark's raw baseline: transform and nothing else.
layout(location = 0) in vec3 in_position;
layout(push_constant) uniform Push {
    mat4 view_projection;
} pc;
void main() {
    gl_Position = pc.view_projection * vec4(in_position, 1.0);
}
