#pragma once
// Headless rendering into offscreen images, read back to the CPU.
//
// Frames are pipelined: with N slots (default 2), frame k records while frames k-1..k-N+1
// are still on the GPU; a slot's image is read back when the slot comes round again (or
// at finish()), and handed to the image sink in frame order.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "cave/core/function_ref.hpp"
#include "cave/render/image.hpp"
#include "cave/render/renderer.hpp"
#include "cave/render/warp_pass.hpp"

namespace cave {

class OffscreenTarget {
public:
    using ImageSink = std::function<void(std::uint64_t frame, const ImageRgba8& image)>;

    OffscreenTarget(GpuContext& gpu, Renderer& renderer, std::uint32_t width, std::uint32_t height);
    ~OffscreenTarget();
    OffscreenTarget(const OffscreenTarget&) = delete;
    OffscreenTarget& operator=(const OffscreenTarget&) = delete;

    void set_sink(ImageSink sink) { sink_ = std::move(sink); }
    // Also read back the depth buffer: window-space depth (0 near .. 1 far, 1 where nothing
    // was drawn), row-major from the top-left, per frame in frame order. The synthetic
    // depth camera turns it into a sensor's millimetres. Set before submitting.
    using DepthSink = std::function<void(std::uint64_t frame, std::span<const float> depth)>;
    void set_depth_sink(DepthSink sink);
    // Frames through the projectors' correction (engine/warp): the views are drawn into an
    // image of their own, then each screen through `warp` into the frame. Set before submitting.
    void set_warp(std::shared_ptr<WarpPass> warp);

    // Records and submits one frame; returns its frame number. May first deliver the image
    // of the frame that last used this slot.
    std::uint64_t submit(const DrawList& draws, std::span<const RenderView> views);
    // The same, with the drawing recorded by `record(cmd, slot, color, depth, extent)` in
    // place of the renderer (benchmark baselines).
    using RecordFn = FunctionRef<FrameStats(VkCommandBuffer, std::uint32_t, VkImageView, VkImageView, VkExtent2D)>;
    std::uint64_t submit_recorded(RecordFn record);

    // Waits for every frame in flight and delivers their images.
    void finish();

    // Convenience: one frame, rendered and returned.
    ImageRgba8 render(const DrawList& draws, std::span<const RenderView> views);

    std::uint32_t width() const { return width_; }
    std::uint32_t height() const { return height_; }
    const FrameStats& last_stats() const { return last_stats_; }

private:
    struct Slot {
        GpuImage color;
        GpuImage depth;
        GpuImage drawn;  // with a warp: the views before the correction
        GpuBuffer readback;
        GpuBuffer depth_readback;  // only with a depth sink
        VkCommandBuffer cmd = VK_NULL_HANDLE;
        UniqueFence fence;
        bool pending = false;
        std::uint64_t frame = 0;
    };
    void complete(std::uint32_t slot_index);

    GpuContext& gpu_;
    Renderer& renderer_;
    std::uint32_t width_, height_;
    UniqueCommandPool pool_;
    std::vector<Slot> slots_;
    std::uint64_t next_frame_ = 0;
    ImageSink sink_;
    ImageRgba8 scratch_;
    DepthSink depth_sink_;
    std::shared_ptr<WarpPass> warp_;
    std::vector<float> depth_scratch_;
    FrameStats last_stats_;
};

}  // namespace cave
