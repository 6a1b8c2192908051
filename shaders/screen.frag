#version 450
// The screen layer: the vertex colour times the texture (a font atlas's coverage in alpha).
layout(location = 0) in vec2 in_uv;
layout(location = 1) in vec4 in_color;
layout(set = 1, binding = 0) uniform sampler2D image;
layout(location = 0) out vec4 out_color;
void main() {
    out_color = in_color * texture(image, in_uv);
}
