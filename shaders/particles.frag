#version 450
// A soft round sprite: alpha falls off smoothly to the edge.
layout(location = 0) in vec2 in_offset;
layout(location = 1) in vec4 in_color;
layout(location = 0) out vec4 out_color;
void main() {
    float r = length(in_offset);
    if (r > 1.0) discard;
    float falloff = 1.0 - smoothstep(0.3, 1.0, r);
    out_color = vec4(in_color.rgb, in_color.a * falloff);
}
