#include "cave/physics_gpu/vulkan_pbd.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "cave/render/pipeline.hpp"
#include "cave/shaders/pbd_bending.comp.h"
#include "cave/shaders/pbd_collide.comp.h"
#include "cave/shaders/pbd_finish.comp.h"
#include "cave/shaders/pbd_integrate.comp.h"
#include "cave/shaders/pbd_normals.comp.h"
#include "cave/shaders/pbd_stretch.comp.h"
#include "cave/shaders/pbd_volume.comp.h"

namespace cave {

namespace {

constexpr std::uint32_t group_size = 64;  // local_size_x of every PBD shader

// pbd_common.glsl's push constants.
struct Push {
    std::uint32_t first = 0, count = 0, lambda_offset = 0, collider_count = 0;
    float h = 0, alpha = 0, damping = 1, max_speed = 0;
    float gravity[4] = {};
    float wind[4] = {};
    float margin = 0;
    std::uint32_t last_iteration = 0, unused0 = 0, unused1 = 0;
};
static_assert(sizeof(Push) == 80);

struct GpuStretch {
    std::uint32_t a, b;
    float rest, unused;
};
struct GpuBending {
    std::uint32_t p[4];
    float k[4];
};
struct GpuTetra {
    std::uint32_t p[4];
    float rest[4];
};
struct GpuCollider {
    float a[4], b[4], shape[4];
};

enum Kernel { integrate, stretch, bending, volume, collide, finish, kernel_count };

// One colour's dispatch: which kernel, which constraints, where their multipliers are.
struct ColourPass {
    Kernel kernel;
    std::uint32_t first, count, lambda_offset;
};

UniquePipeline make_pipeline(VkDevice device, VkPipelineLayout layout, const std::uint32_t* code, std::size_t bytes) {
    const UniqueShaderModule module = make_shader(device, code, bytes);
    VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    info.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT, module.get(), "main", nullptr};
    info.layout = layout;
    VkPipeline pipeline = VK_NULL_HANDLE;
    vk_check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline), "PBD compute pipeline");
    return UniquePipeline(device, pipeline);
}

struct DescriptorBundle {
    UniqueDescriptorSetLayout set_layout;
    UniquePipelineLayout layout;
    UniqueDescriptorPool pool;
    VkDescriptorSet set = VK_NULL_HANDLE;
};

// A set of `buffers.size()` storage buffers at bindings 0..n-1 and a push-constant range.
DescriptorBundle make_descriptors(VkDevice device, std::span<const VkBuffer> buffers, std::uint32_t push_bytes) {
    DescriptorBundle d;
    std::vector<VkDescriptorSetLayoutBinding> bindings;
    for (std::uint32_t i = 0; i < buffers.size(); ++i)
        bindings.push_back({i, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr});
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = static_cast<std::uint32_t>(bindings.size());
    set_info.pBindings = bindings.data();
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    vk_check(vkCreateDescriptorSetLayout(device, &set_info, nullptr, &set_layout), "PBD descriptor set layout");
    d.set_layout = UniqueDescriptorSetLayout(device, set_layout);
    const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout;
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &range;
    VkPipelineLayout layout = VK_NULL_HANDLE;
    vk_check(vkCreatePipelineLayout(device, &layout_info, nullptr, &layout), "PBD pipeline layout");
    d.layout = UniquePipelineLayout(device, layout);
    const VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, static_cast<std::uint32_t>(buffers.size())};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = 1;
    pool_info.poolSizeCount = 1;
    pool_info.pPoolSizes = &size;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    vk_check(vkCreateDescriptorPool(device, &pool_info, nullptr, &pool), "PBD descriptor pool");
    d.pool = UniqueDescriptorPool(device, pool);
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &set_layout;
    vk_check(vkAllocateDescriptorSets(device, &alloc, &d.set), "PBD descriptor set");
    std::vector<VkDescriptorBufferInfo> infos;
    for (VkBuffer b : buffers) infos.push_back({b, 0, VK_WHOLE_SIZE});
    std::vector<VkWriteDescriptorSet> writes(buffers.size(), VkWriteDescriptorSet{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET});
    for (std::uint32_t i = 0; i < buffers.size(); ++i) {
        writes[i].dstSet = d.set;
        writes[i].dstBinding = i;
        writes[i].descriptorCount = 1;
        writes[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        writes[i].pBufferInfo = &infos[i];
    }
    vkUpdateDescriptorSets(device, static_cast<std::uint32_t>(writes.size()), writes.data(), 0, nullptr);
    return d;
}

// Compute (or a fill) before the next compute pass or a copy.
void barrier(VkCommandBuffer cmd) {
    memory_barrier(
        cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
        VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT);
}

std::uint32_t groups_for(std::uint32_t count) { return (count + group_size - 1) / group_size; }

template <class T>
VkDeviceSize bytes_of(const std::vector<T>& v) {
    return std::max<VkDeviceSize>(16, v.size() * sizeof(T));  // Vulkan has no empty buffers
}

}  // namespace

struct VulkanPbdSolver::Impl {
    GpuContext& gpu;
    PbdSystem& system;
    std::uint32_t particles = 0;
    GpuBuffer state, work, velocity, force, stretch, bending, tetra, lambda, colliders, staging;
    std::size_t collider_capacity = 0;
    std::vector<GpuCollider> collider_upload;  // reused each step: no allocation per frame once grown
    DescriptorBundle descriptors;
    std::array<UniquePipeline, kernel_count> pipelines;
    std::vector<ColourPass> passes;  // one iteration's colours, in the reference's order
    VkDeviceSize lambda_bytes = 0;
    UniqueCommandPool pool;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    UniqueFence fence;
    bool in_flight = false;
    // The attached mesh's normals pass.
    GpuBuffer normals, offsets, incident, indices;
    DescriptorBundle normal_descriptors;
    UniquePipeline normal_pipeline;
    std::uint32_t index_count = 0;

    Impl(GpuContext& g, PbdSystem& s) : gpu(g), system(s) {}

    GpuBuffer device_buffer(VkDeviceSize bytes, VkBufferUsageFlags usage) const {
        return GpuBuffer(gpu, bytes, usage | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                         false);
    }

    // Copies host data into a device-local buffer through a temporary staging buffer.
    void upload_to(const GpuBuffer& target, const void* data, VkDeviceSize bytes) {
        if (bytes == 0) return;
        GpuBuffer stage(gpu, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
        stage.write(data, bytes);
        gpu.submit_and_wait([&](VkCommandBuffer c) {
            const VkBufferCopy region{0, 0, bytes};
            vkCmdCopyBuffer(c, stage.get(), target.get(), 1, &region);
        });
    }

    void wait_in_flight() {
        if (!in_flight) return;
        const VkFence f = fence.get();
        // Bounded, as the renderer's frame waits are: a hung GPU is an error, not a hang.
        const VkResult waited = vkWaitForFences(gpu.device(), 1, &f, VK_TRUE, 60'000'000'000ull);
        in_flight = false;  // whatever happened, nothing of ours is left to wait for
        if (waited == VK_TIMEOUT) throw RenderError("the GPU did not finish a PBD step within 60 s (" + gpu.device_name() + ")");
        vk_check(waited, "PBD step fence");
    }

    void dispatch(Kernel k, const Push& push, std::uint32_t count) {
        vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipelines[k].get());
        vkCmdPushConstants(cmd, descriptors.layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof push, &push);
        vkCmdDispatch(cmd, groups_for(count), 1, 1);
        barrier(cmd);
    }
};

VulkanPbdSolver::VulkanPbdSolver(GpuContext& gpu, PbdSystem& system) : impl_(std::make_unique<Impl>(gpu, system)) {
    Impl& m = *impl_;
    // The CPU solvers finalise lazily; the GPU needs the colours now.
    if (system.stretch.colour_start.empty() && system.stretch.size() + system.bending.size() + system.volume.size() > 0)
        throw std::invalid_argument("VulkanPbdSolver: finalize() the PbdSystem first");
    m.particles = static_cast<std::uint32_t>(system.particles.size());
    const VkDeviceSize particle_bytes = std::max<VkDeviceSize>(16, VkDeviceSize{m.particles} * 16);
    m.state = m.device_buffer(particle_bytes, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    m.work = m.device_buffer(particle_bytes, 0);
    m.velocity = m.device_buffer(particle_bytes, 0);
    m.force = m.device_buffer(particle_bytes, 0);
    m.staging = GpuBuffer(gpu, 3 * particle_bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);

    std::vector<GpuStretch> stretch(system.stretch.size());
    for (std::size_t c = 0; c < stretch.size(); ++c)
        stretch[c] = {system.stretch.particles[2 * c], system.stretch.particles[2 * c + 1], system.stretch.rest[c], 0.0f};
    std::vector<GpuBending> bending(system.bending.size());
    for (std::size_t c = 0; c < bending.size(); ++c)
        for (int j = 0; j < 4; ++j)
            bending[c].p[j] = system.bending.particles[4 * c + static_cast<std::size_t>(j)],
            bending[c].k[j] = system.bending.k[c][static_cast<std::size_t>(j)];
    std::vector<GpuTetra> tetra(system.volume.size());
    for (std::size_t c = 0; c < tetra.size(); ++c) {
        for (int j = 0; j < 4; ++j) tetra[c].p[j] = system.volume.particles[4 * c + static_cast<std::size_t>(j)];
        tetra[c].rest[0] = system.volume.rest[c];
    }
    m.stretch = m.device_buffer(bytes_of(stretch), 0);
    m.bending = m.device_buffer(bytes_of(bending), 0);
    m.tetra = m.device_buffer(bytes_of(tetra), 0);
    m.upload_to(m.stretch, stretch.data(), stretch.size() * sizeof(GpuStretch));
    m.upload_to(m.bending, bending.data(), bending.size() * sizeof(GpuBending));
    m.upload_to(m.tetra, tetra.data(), tetra.size() * sizeof(GpuTetra));
    const auto lambdas = static_cast<std::uint32_t>(stretch.size() + bending.size() + tetra.size());
    m.lambda_bytes = std::max<VkDeviceSize>(16, VkDeviceSize{lambdas} * 4);
    m.lambda = m.device_buffer(m.lambda_bytes, 0);
    m.collider_capacity = std::max<std::size_t>(4, system.colliders.size());
    m.colliders = GpuBuffer(gpu, m.collider_capacity * sizeof(GpuCollider), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);

    // The reference's order: stage by stage; in a stage stretch, bending, then volume colours.
    const auto add_passes = [&](Kernel kernel, const std::vector<std::uint32_t>& colour_start, const std::array<std::uint32_t, 4>& stages,
                                std::uint32_t stage, std::uint32_t lambda_offset) {
        if (colour_start.empty()) return;
        for (std::uint32_t k = stages[stage]; k < stages[stage + 1]; ++k)
            if (colour_start[k + 1] > colour_start[k])
                m.passes.push_back({kernel, colour_start[k], colour_start[k + 1] - colour_start[k], lambda_offset});
    };
    for (std::uint32_t stage = 0; stage < 3; ++stage) {
        add_passes(Kernel::stretch, system.stretch.colour_start, system.stretch.stage_colour_start, stage, 0);
        add_passes(Kernel::bending, system.bending.colour_start, system.bending.stage_colour_start, stage,
                   static_cast<std::uint32_t>(stretch.size()));
        add_passes(Kernel::volume, system.volume.colour_start, system.volume.stage_colour_start, stage,
                   static_cast<std::uint32_t>(stretch.size() + bending.size()));
    }

    const VkBuffer buffers[] = {m.state.get(),   m.work.get(),  m.velocity.get(), m.force.get(),    m.stretch.get(),
                                m.bending.get(), m.tetra.get(), m.lambda.get(),   m.colliders.get()};
    m.descriptors = make_descriptors(gpu.device(), buffers, sizeof(Push));
    const VkDevice device = gpu.device();
    const VkPipelineLayout layout = m.descriptors.layout.get();
    m.pipelines[integrate] = make_pipeline(device, layout, spirv_pbd_integrate_comp, sizeof spirv_pbd_integrate_comp);
    m.pipelines[Kernel::stretch] = make_pipeline(device, layout, spirv_pbd_stretch_comp, sizeof spirv_pbd_stretch_comp);
    m.pipelines[Kernel::bending] = make_pipeline(device, layout, spirv_pbd_bending_comp, sizeof spirv_pbd_bending_comp);
    m.pipelines[Kernel::volume] = make_pipeline(device, layout, spirv_pbd_volume_comp, sizeof spirv_pbd_volume_comp);
    m.pipelines[collide] = make_pipeline(device, layout, spirv_pbd_collide_comp, sizeof spirv_pbd_collide_comp);
    m.pipelines[finish] = make_pipeline(device, layout, spirv_pbd_finish_comp, sizeof spirv_pbd_finish_comp);
    m.pool = make_command_pool(gpu, VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT);
    m.cmd = allocate_command_buffer(gpu, m.pool.get());
    m.fence = make_fence(gpu, false);
    upload();
}

VulkanPbdSolver::~VulkanPbdSolver() {
    if (impl_) {
        try {
            impl_->wait_in_flight();
        } catch (...) {
            // a lost device: nothing left to wait for
        }
    }
}

void VulkanPbdSolver::upload() {
    Impl& m = *impl_;
    m.wait_in_flight();
    const Particles& p = m.system.particles;
    const std::size_t n = m.particles;
    std::vector<float> data(12 * n);
    for (std::size_t i = 0; i < n; ++i) {
        const float record[12] = {p.position[i].x, p.position[i].y, p.position[i].z, p.inv_mass[i],
                                  p.velocity[i].x, p.velocity[i].y, p.velocity[i].z, 0.0f,
                                  p.force[i].x,    p.force[i].y,    p.force[i].z,    0.0f};
        std::memcpy(&data[4 * i], record, 16);
        std::memcpy(&data[4 * (n + i)], record + 4, 16);
        std::memcpy(&data[4 * (2 * n + i)], record + 8, 16);
    }
    if (n == 0) return;
    m.staging.write(data.data(), data.size() * sizeof(float));
    const VkDeviceSize bytes = n * 16;
    m.gpu.submit_and_wait([&](VkCommandBuffer c) {
        const VkBufferCopy to_state{0, 0, bytes}, to_velocity{bytes, 0, bytes}, to_force{2 * bytes, 0, bytes};
        vkCmdCopyBuffer(c, m.staging.get(), m.state.get(), 1, &to_state);
        vkCmdCopyBuffer(c, m.staging.get(), m.velocity.get(), 1, &to_velocity);
        vkCmdCopyBuffer(c, m.staging.get(), m.force.get(), 1, &to_force);
    });
}

void VulkanPbdSolver::download() {
    Impl& m = *impl_;
    m.wait_in_flight();
    const std::size_t n = m.particles;
    if (n == 0) return;
    const VkDeviceSize bytes = n * 16;
    m.gpu.submit_and_wait([&](VkCommandBuffer c) {
        const VkBufferCopy from_state{0, 0, bytes}, from_velocity{0, bytes, bytes};
        vkCmdCopyBuffer(c, m.state.get(), m.staging.get(), 1, &from_state);
        vkCmdCopyBuffer(c, m.velocity.get(), m.staging.get(), 1, &from_velocity);
    });
    const auto* data = static_cast<const float*>(m.staging.mapped());
    Particles& p = m.system.particles;
    for (std::size_t i = 0; i < n; ++i) {
        p.position[i] = vec3(data[4 * i], data[4 * i + 1], data[4 * i + 2]);
        p.velocity[i] = vec3(data[4 * (n + i)], data[4 * (n + i) + 1], data[4 * (n + i) + 2]);
    }
}

void VulkanPbdSolver::step(bool wait) {
    Impl& m = *impl_;
    m.wait_in_flight();
    const PbdSystem& s = m.system;
    const PbdSettings& settings = s.settings;
    if (s.particles.size() != m.particles) throw std::invalid_argument("VulkanPbdSolver: particles were added after the solver was built");
    // Colliders as the reference reads them, each step (they may move).
    if (s.colliders.size() > m.collider_capacity) {
        m.collider_capacity = s.colliders.size();
        m.colliders = GpuBuffer(m.gpu, m.collider_capacity * sizeof(GpuCollider), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, true);
        const VkBuffer buffers[] = {m.state.get(),   m.work.get(),  m.velocity.get(), m.force.get(),    m.stretch.get(),
                                    m.bending.get(), m.tetra.get(), m.lambda.get(),   m.colliders.get()};
        m.descriptors = make_descriptors(m.gpu.device(), buffers, sizeof(Push));
    }
    std::vector<GpuCollider>& colliders = m.collider_upload;
    colliders.clear();
    for (const Collider& c : s.colliders) {
        const auto kind = static_cast<float>(static_cast<int>(c.kind));  // 0 plane ... 4 cylinder, as the shader reads them
        colliders.push_back({{c.a.x, c.a.y, c.a.z, 0}, {c.b.x, c.b.y, c.b.z, 0}, {kind, c.radius, c.friction, 0}});
    }
    if (!colliders.empty()) m.colliders.write(colliders.data(), colliders.size() * sizeof(GpuCollider));

    const int substeps = std::max(1, settings.substeps);
    const float h = settings.dt / static_cast<float>(substeps);
    const float h2 = h * h;
    Push base;
    base.collider_count = static_cast<std::uint32_t>(colliders.size());
    base.h = h;
    base.damping = std::clamp(1.0f - settings.damping * h, 0.0f, 1.0f);
    base.max_speed = settings.max_speed;
    base.gravity[0] = settings.gravity.x, base.gravity[1] = settings.gravity.y, base.gravity[2] = settings.gravity.z;
    base.wind[0] = settings.wind.x, base.wind[1] = settings.wind.y, base.wind[2] = settings.wind.z, base.wind[3] = settings.wind_drag;
    base.margin = settings.collision_margin;
    const float alpha[kernel_count] = {0.0f, s.stretch.compliance / h2, s.bending.compliance / h2, s.volume.compliance / h2, 0.0f, 0.0f};

    vk_check(vkResetCommandBuffer(m.cmd, 0), "PBD command buffer reset");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    vk_check(vkBeginCommandBuffer(m.cmd, &begin), "PBD command buffer");
    // The renderer may have drawn the state since the last step (its vertex reads must end
    // before we write), and copies or the last step may have written it.
    memory_barrier(m.cmd, VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                   VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                   VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT);
    const VkDescriptorSet set = m.descriptors.set;
    vkCmdBindDescriptorSets(m.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.descriptors.layout.get(), 0, 1, &set, 0, nullptr);
    for (int sub = 0; sub < substeps; ++sub) {
        Push p = base;
        p.count = m.particles;
        m.dispatch(integrate, p, m.particles);
        vkCmdFillBuffer(m.cmd, m.lambda.get(), 0, VK_WHOLE_SIZE, 0);  // 0.0f is all zero bits
        barrier(m.cmd);
        for (int it = 0; it < settings.iterations; ++it) {
            for (const ColourPass& pass : m.passes) {
                Push q = base;
                q.first = pass.first;
                q.count = pass.count;
                q.lambda_offset = pass.lambda_offset;
                q.alpha = alpha[pass.kernel];
                m.dispatch(pass.kernel, q, pass.count);
            }
            if (!colliders.empty()) {
                Push q = base;
                q.count = m.particles;
                q.last_iteration = it + 1 == settings.iterations ? 1u : 0u;
                m.dispatch(collide, q, m.particles);
            }
        }
        m.dispatch(finish, p, m.particles);
    }
    if (m.normal_pipeline) {
        vkCmdBindPipeline(m.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.normal_pipeline.get());
        const VkDescriptorSet nset = m.normal_descriptors.set;
        vkCmdBindDescriptorSets(m.cmd, VK_PIPELINE_BIND_POINT_COMPUTE, m.normal_descriptors.layout.get(), 0, 1, &nset, 0, nullptr);
        const std::uint32_t count = m.particles;
        vkCmdPushConstants(m.cmd, m.normal_descriptors.layout.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof count, &count);
        vkCmdDispatch(m.cmd, groups_for(count), 1, 1);
    }
    // Our writes before the renderer's vertex fetch (it also puts a barrier at frame start) and copies.
    memory_barrier(m.cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_VERTEX_ATTRIBUTE_INPUT_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                   VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT);
    vk_check(vkEndCommandBuffer(m.cmd), "PBD command buffer");
    const VkFence f = m.fence.get();
    vk_check(vkResetFences(m.gpu.device(), 1, &f), "PBD fence reset");
    VkCommandBufferSubmitInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
    cmd_info.commandBuffer = m.cmd;
    VkSubmitInfo2 submit{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
    submit.commandBufferInfoCount = 1;
    submit.pCommandBufferInfos = &cmd_info;
    vk_check(vkQueueSubmit2(m.gpu.queue(), 1, &submit, f), "PBD submit");
    m.in_flight = true;
    if (wait) m.wait_in_flight();
}

ExternalMeshDesc VulkanPbdSolver::attach_mesh(std::span<const std::uint32_t> triangle_indices) {
    Impl& m = *impl_;
    m.wait_in_flight();
    if (triangle_indices.empty() || triangle_indices.size() % 3 != 0)
        throw std::invalid_argument("VulkanPbdSolver::attach_mesh: the index count must be a positive multiple of 3");
    const std::uint32_t n = m.particles;
    for (std::uint32_t i : triangle_indices)
        if (i >= n) throw std::invalid_argument("VulkanPbdSolver::attach_mesh: index " + std::to_string(i) + " names no particle");
    // Per particle, the triangles it belongs to (CSR).
    std::vector<std::uint32_t> offsets(n + 1u, 0), incident(triangle_indices.size());
    for (std::uint32_t i : triangle_indices) ++offsets[i + 1u];
    for (std::size_t i = 1; i < offsets.size(); ++i) offsets[i] += offsets[i - 1];
    std::vector<std::uint32_t> fill(offsets.begin(), offsets.end() - 1);
    for (std::size_t k = 0; k < triangle_indices.size(); ++k) incident[fill[triangle_indices[k]]++] = static_cast<std::uint32_t>(k / 3);
    m.normals = m.device_buffer(VkDeviceSize{n} * 16, VK_BUFFER_USAGE_VERTEX_BUFFER_BIT);
    m.offsets = m.device_buffer(bytes_of(offsets), 0);
    m.incident = m.device_buffer(bytes_of(incident), 0);
    m.indices = m.device_buffer(triangle_indices.size() * 4, VK_BUFFER_USAGE_INDEX_BUFFER_BIT);
    m.upload_to(m.offsets, offsets.data(), offsets.size() * 4);
    m.upload_to(m.incident, incident.data(), incident.size() * 4);
    m.upload_to(m.indices, triangle_indices.data(), triangle_indices.size() * 4);
    const VkBuffer buffers[] = {m.state.get(), m.normals.get(), m.offsets.get(), m.incident.get(), m.indices.get()};
    m.normal_descriptors = make_descriptors(m.gpu.device(), buffers, sizeof(std::uint32_t));
    m.normal_pipeline = make_pipeline(m.gpu.device(), m.normal_descriptors.layout.get(), spirv_pbd_normals_comp, sizeof spirv_pbd_normals_comp);
    m.index_count = static_cast<std::uint32_t>(triangle_indices.size());
    ExternalMeshDesc desc;
    desc.positions = m.state.get();
    desc.normals = m.normals.get();
    desc.indices = m.indices.get();
    desc.vertex_count = n;
    desc.index_count = m.index_count;
    // Conservative bounds: where the particles are now, grown by a metre.
    for (const vec3& p : m.system.particles.position) desc.bounds.add(p);
    desc.bounds.add(desc.bounds.min - vec3(1.0f));
    desc.bounds.add(desc.bounds.max + vec3(1.0f));
    return desc;
}

VkBuffer VulkanPbdSolver::state_buffer() const { return impl_->state.get(); }

std::uint32_t VulkanPbdSolver::dispatches_per_step() const {
    const PbdSettings& settings = impl_->system.settings;
    const std::size_t per_iteration = impl_->passes.size() + (impl_->system.colliders.empty() ? 0 : 1);
    const auto substeps = static_cast<std::size_t>(std::max(1, settings.substeps));
    const auto iterations = static_cast<std::size_t>(std::max(settings.iterations, 0));
    return static_cast<std::uint32_t>(substeps * (2 + iterations * per_iteration) + (impl_->normal_pipeline ? 1u : 0u));
}

}  // namespace cave
