#pragma once
// The projectors' correction on the GPU (engine/warp's maps): after the rig's views are
// drawn into an image of the whole output, each screen's viewport is drawn again into the
// target through its warp and blend -- texel by texel as correct_image does on the CPU, so
// the identity is bit for bit -- and the output outside the screens is black. On lavapipe as
// on a GPU; the offscreen target and the window each run it when their display corrects.
#include <cstdint>
#include <map>
#include <vector>

#include "cave/core/view.hpp"
#include "cave/render/context.hpp"
#include "cave/render/gpu_resources.hpp"
#include "cave/warp/correction.hpp"

namespace cave {

class WarpPass {
public:
    struct Screen {
        PixelRect viewport;  // in the output (the drawn image and the target alike)
        ScreenCorrection correction;  // no maps: the viewport as drawn
    };
    WarpPass(GpuContext& gpu, VkFormat color_format, std::vector<Screen> screens);
    WarpPass(const WarpPass&) = delete;
    WarpPass& operator=(const WarpPass&) = delete;

    // `drawn` (in SHADER_READ_ONLY_OPTIMAL) through the screens' corrections into `target`
    // (in COLOR_ATTACHMENT_OPTIMAL, cleared to black first), both `extent` in size.
    void record(VkCommandBuffer cmd, VkImageView drawn, VkImageView target, VkExtent2D extent);

    std::size_t screens() const { return screens_.size(); }

private:
    struct Push {
        std::int32_t target[4], source[4], warp[4], blend[4], black[4];
    };
    VkDescriptorSet set_for(VkImageView drawn);

    GpuContext& gpu_;
    std::vector<Screen> screens_;
    std::vector<Push> pushes_;
    GpuBuffer maps_;
    UniqueSampler sampler_;
    UniqueDescriptorSetLayout set_layout_;
    UniqueDescriptorPool pool_;
    UniquePipelineLayout layout_;
    UniquePipeline pipeline_;
    std::map<VkImageView, VkDescriptorSet> sets_;  // one per drawn image (a frame slot's, a window's since its last rebuild)
};

}  // namespace cave
