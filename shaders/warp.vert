#version 450
// The projectors' correction pass: one triangle over the whole target; the viewport and
// scissor keep it to one screen's viewport (cave/render/warp_pass.hpp).
void main() {
    const vec2 corner = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
    gl_Position = vec4(corner * 2.0 - 1.0, 0.0, 1.0);
}
