#include "cave/play/extinguisher_hose.hpp"

#include <cmath>

namespace cave {

ExtinguisherHose::ExtinguisherHose(vec3 body, vec3 nozzle, float length) : length_(length) {
    // Laid out as a hanging curve of the full length between the ends, so the rest lengths
    // are the hose's (not the current distance of the hands).
    const float span = glm::length(nozzle - body);
    const float sag = span < length ? 0.5f * std::sqrt(length * length - span * span) : 0.0f;
    for (std::uint32_t i = 0; i <= segments; ++i) {
        const float s = static_cast<float>(i) / static_cast<float>(segments);
        const vec3 straight = body + (nozzle - body) * s;
        const float drop = sag * 4.0f * s * (1.0f - s);
        const float inv_mass = i == 0 || i == segments ? 0.0f : 1.0f / 0.05f;  // ~50 g a segment; the ends are held
        pbd_.particles.add(straight - vec3(0, drop, 0), inv_mass);
    }
    for (std::uint32_t i = 0; i < segments; ++i) pbd_.add_stretch(i, i + 1);
    for (std::uint32_t i = 0; i + 2 <= segments; ++i) pbd_.add_stretch(i, i + 2);  // bending: links over two segments
    pbd_.stretch.compliance = 1e-6f;
    pbd_.settings.iterations = 8;
    pbd_.settings.damping = 2.0f;
    pbd_.colliders.push_back({Collider::Kind::plane, vec3(0.0f), vec3(0, 1, 0), 0.0f, 0.5f});
    pbd_.finalize();
}

void ExtinguisherHose::step(vec3 body, vec3 nozzle, float floor_y) {
    Particles& p = pbd_.particles;
    p.position.front() = p.previous.front() = body;
    p.position.back() = p.previous.back() = nozzle;
    pbd_.colliders[0].a = vec3(0.0f, floor_y + 0.01f, 0.0f);
    pbd_.step(PbdSolver::serial);
}

}  // namespace cave
