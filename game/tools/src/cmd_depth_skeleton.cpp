// cave depth-skeleton: a person's skeleton in one depth frame (devices/depth's
// SkeletonTracker: geodesic extremes over the body's surface, the head-and-shoulders
// detector's head) -- for checking recorded frames by hand and from scripts.
#include <cstdio>
#include <iostream>

#include "cave/core/config.hpp"
#include "cave/depth/skeleton_tracker.hpp"
#include "cave/options/args.hpp"
#include "cave/options/render_options.hpp"
#include "cave/tools/tool_commands.hpp"
#include "depth_frame_file.hpp"

namespace cave {

namespace {

constexpr const char* depth_skeleton_usage = R"(usage: cave depth-skeleton --frame FILE [--size 640x480] [--format u16mm]
                           [--intrinsics FX,FY,CX,CY | --lens FILE] [--json]

Finds the largest person in one raw depth frame (no header; rows from the top; the
background removed, as a Kinect's user map leaves it) and prints their skeleton: 15 joints
with the pixel, the camera-frame position (x right, y down, z forward; m) and a confidence
(1 found, less where placed by a body's proportions, 0 not seen). Left and right are the
person's, facing the camera: their left hand is on the image's right. With --json:
  {"skeletons": [{"joints": {"head": {"pixel": [column, row], "position": [x, y, z],
   "confidence": c}, "neck": {...}, ...}}]}
(no person: "skeletons": []). Joints: head, neck, left_shoulder, right_shoulder,
left_elbow, right_elbow, left_hand, right_hand, torso, left_hip, right_hip, left_knee,
right_knee, left_foot, right_foot.

options:
  --frame FILE         the frame's bytes
  --size WxH           its size (default 640x480)
  --format F           u16mm (default), z16, y16 (little-endian 16-bit) or y10b
  --units-mm U         millimetres per unit for z16 / y16 (default 1)
  --intrinsics LIST    fx,fy,cx,cy in pixels (default: the Kinect v1's nominal depth
                       camera, 525,525,319.5,239.5, scaled to --size)
  --lens FILE          the camera's lens instead (cave calibrate-intrinsics writes it)
  --json               the JSON above instead of text
  -h, --help           this text
exit status: 0 when the frame was read (whether or not it shows a person), 1 when it
cannot be read or decoded, 2 for a usage error.
)";

}  // namespace

int cmd_depth_skeleton(const std::vector<std::string>& argv) {
    const cli::Args args(argv, {{"frame", "size", "format", "units-mm", "intrinsics", "lens"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << depth_skeleton_usage;
        return 0;
    }
    const DepthFrameArgs frame = parse_depth_frame_args(args);
    const std::uint32_t width = frame.width, height = frame.height;
    DepthIntrinsics intrinsics;
    std::vector<std::uint16_t> mm;
    try {
        intrinsics = parse_depth_intrinsics(args, width, height);
        mm = decode_depth_file(frame.path, frame.format, width, height, frame.decode);
    } catch (const cli::UsageError&) {
        throw;
    } catch (const std::exception& e) {
        std::cerr << "cave depth-skeleton: " << e.what() << "\n";
        return 1;
    }
    SkeletonTracker tracker;
    const std::optional<Skeleton> skeleton = tracker.detect(DepthImage{mm, width, height, intrinsics});
    if (args.flag("json")) {
        Json out = {{"skeletons", Json::array()}};
        if (skeleton) {
            Json joints = Json::object();
            for (std::size_t j = 0; j < skeleton_joint_count; ++j) {
                const JointEstimate& e = skeleton->joints[j];
                joints[to_string(static_cast<SkeletonJoint>(j))] = {
                    {"pixel", {e.pixel.x, e.pixel.y}}, {"position", {e.position.x, e.position.y, e.position.z}}, {"confidence", e.confidence}};
            }
            out["skeletons"].push_back({{"joints", joints}});
        }
        std::cout << out.dump() << "\n";
        return 0;
    }
    std::printf("%s: %s\n", frame.path.c_str(), skeleton ? "1 person" : "no person");
    if (skeleton)
        for (std::size_t j = 0; j < skeleton_joint_count; ++j) {
            const JointEstimate& e = skeleton->joints[j];
            std::printf("  %-15s pixel (%5.1f, %5.1f)  position (%6.3f, %6.3f, %6.3f) m  confidence %.2f\n", to_string(static_cast<SkeletonJoint>(j)),
                        double{e.pixel.x}, double{e.pixel.y}, double{e.position.x}, double{e.position.y}, double{e.position.z}, double{e.confidence});
        }
    return 0;
}

}  // namespace cave
