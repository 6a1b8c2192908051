#pragma once
// The PBD solver on the GPU (issue 5's third solver): every particle and constraint
// resident in storage buffers, one compute dispatch per colour per iteration, in the CPU
// reference's order (stage by stage; per stage stretch, bending, volume colours; then the
// collisions), so its results stay within rounding of the CPU's (tested: 1e-4 of the
// object's size after 100 frames on lavapipe).
//
// Buffers: `state` holds each particle as vec4 (x, y, z, inverse mass) -- the renderer
// draws it as the vertex positions (ExternalMeshDesc; w is ignored), no CPU copy; `work`
// holds the predicted positions the constraints move during a substep (the pair is the
// paper's ping-pong: the state stays the previous positions until the finish pass writes
// the new ones back); velocities, forces, constraints, multipliers, colliders.
//
// The PbdSystem stays the owner of the description: step() reads its settings, colliders
// and compliances each time; upload() sends its particles again (after a teleport, a
// change of pins or forces); download() brings positions and velocities back (tests,
// state hashes). The system must be finalize()d first and its constraints not changed
// afterwards (build a new solver).
#include <cstdint>
#include <memory>
#include <span>

#include "cave/physics/pbd.hpp"
#include "cave/render/context.hpp"
#include "cave/render/gpu_resources.hpp"
#include "cave/render/renderer.hpp"

namespace cave {

class VulkanPbdSolver {
public:
    // Throws RenderError (device, memory, pipelines) or std::invalid_argument (not finalised).
    VulkanPbdSolver(GpuContext& gpu, PbdSystem& system);
    ~VulkanPbdSolver();
    VulkanPbdSolver(const VulkanPbdSolver&) = delete;
    VulkanPbdSolver& operator=(const VulkanPbdSolver&) = delete;

    // One step of system.settings.dt (its substeps and iterations), submitted to the
    // device's queue; waits for it unless `wait` is false (then the next call, download()
    // or the renderer's next frame on the same queue sees it in order).
    void step(bool wait = true);
    void upload();
    void download();

    // A triangle mesh over the particles (indices into the particle array) drawn straight
    // from the state buffer: after each step a pass writes its vertex normals. Returns what
    // Renderer::add_external_mesh takes.
    ExternalMeshDesc attach_mesh(std::span<const std::uint32_t> triangle_indices);

    VkBuffer state_buffer() const;
    std::uint32_t dispatches_per_step() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace cave
