// cave depth-head: the heads in one depth frame, through the same detector the live
// tracker runs -- for checking recorded or captured frames by hand and from scripts.
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

#include "cave/depth/camera_pose.hpp"
#include "cave/depth/head_tracker.hpp"
#include "cave/depth/pixel_formats.hpp"
#include "cave/options/args.hpp"
#include "cave/tools/tool_commands.hpp"
#include "depth_frame_file.hpp"
#include "cave/visuals/depth_picture.hpp"
#include "cave/options/render_options.hpp"

namespace cave {

namespace {

constexpr const char* depth_head_usage = R"(usage: cave depth-head --frame FILE [--size 640x480] [--format u16mm]
                       [--intrinsics FX,FY,CX,CY | --lens FILE] [--extrinsics FILE]
                       [--background FILE]
                       [--json] [--png FILE]

Finds the heads in one raw depth frame (no header; rows from the top) by their
head-and-shoulders shape and prints them best first. With --json:
  {"heads": [{"pixel": [column, row], "position": [x, y, z], "confidence": c}]}
pixel from the top-left; position the head centre in metres, in the camera frame (x right,
y down, z forward) or, with --extrinsics, in the CAVE frame (y up, origin on the floor at
the cube's centre).

options:
  --frame FILE         the frame's bytes
  --size WxH           its size (default 640x480)
  --format F           u16mm (default), z16, y16 (little-endian 16-bit) or y10b (V4L2
                       Y10BPACK, a Kinect v1 through gspca_kinect: raw disparity)
  --units-mm U         millimetres per unit for z16 / y16 (default 1; 0.1 for 100 um)
  --intrinsics LIST    fx,fy,cx,cy in pixels (default: the Kinect v1's nominal depth
                       camera, 525,525,319.5,239.5, scaled to --size)
  --lens FILE          the camera's lens instead: what cave calibrate-intrinsics writes
                       (fx, fy, cx, cy and the distortion, undone before unprojecting)
  --extrinsics FILE    the camera's pose in the CAVE, JSON: {"position": [x, y, z],
                       "look_at": [x, y, z]} or {"position": ..., "rotation": [[...], ...]};
                       gravity then comes from the pose, else it is the image's down
  --background FILE    a frame of the empty scene in the same format: only what is nearer
                       counts (frames whose background is removed need none)
  --png FILE           the frame as a picture with the heads ringed (best in green)
  --json               the JSON above instead of text
  -h, --help           this text
exit status: 0 when the frame was read (whether or not it shows a head), 1 when it cannot
be read or decoded, 2 for a usage error.
)";

}  // namespace

int cmd_depth_head(const std::vector<std::string>& argv) {
    const cli::Args args(argv,
                         {{"frame", "size", "format", "units-mm", "intrinsics", "lens", "extrinsics", "background", "png"}, {"help", "json"}, 0});
    if (args.flag("help")) {
        std::cout << depth_head_usage;
        return 0;
    }
    const DepthFrameArgs frame = parse_depth_frame_args(args);
    const std::uint32_t width = frame.width, height = frame.height;
    const DepthIntrinsics intrinsics = parse_depth_intrinsics(args, width, height);

    HeadTrackerParams params;
    const bool in_cave = args.value("extrinsics").has_value();
    try {
        if (in_cave) {
            params.pose = load_camera_pose(*args.value("extrinsics"));
        } else {
            // A level camera at the origin: the image's down is gravity.
            params.pose = camera_looking_at(vec3(0.0f), vec3(0.0f, 0.0f, -1.0f));
        }
    } catch (const ConfigError& e) {
        std::cerr << "cave depth-head: " << e.what() << "\n";
        return 1;
    }

    std::vector<std::uint16_t> mm, background;
    try {
        mm = decode_depth_file(frame.path, frame.format, width, height, frame.decode);
        if (auto b = args.value("background")) background = decode_depth_file(*b, frame.format, width, height, frame.decode);
    } catch (const std::exception& e) {
        std::cerr << "cave depth-head: " << e.what() << "\n";
        return 1;
    }
    const DepthImage image{mm, width, height, intrinsics};
    HeadTracker tracker(params);
    if (!background.empty()) tracker.learn_background(DepthImage{background, width, height, intrinsics});
    tracker.update(image, 0.0);
    const std::vector<HeadDetection>& heads = tracker.detections();

    if (auto png = args.value("png")) write_png(*png, depth_picture(image, heads));
    if (args.flag("json")) {
        Json out = {{"heads", Json::array()}};
        for (const HeadDetection& h : heads) {
            const vec3 p = in_cave ? params.pose.to_cave(h.position) : h.position;
            out["heads"].push_back({{"pixel", {h.pixel.x, h.pixel.y}}, {"position", {p.x, p.y, p.z}}, {"confidence", h.confidence}});
        }
        std::cout << out.dump() << "\n";
    } else {
        std::printf("%s: %zu head%s (%s frame)\n", frame.path.c_str(), heads.size(), heads.size() == 1 ? "" : "s", in_cave ? "CAVE" : "camera");
        for (const HeadDetection& h : heads) {
            const vec3 p = in_cave ? params.pose.to_cave(h.position) : h.position;
            std::printf("  pixel (%.1f, %.1f)  position (%.3f, %.3f, %.3f) m  confidence %.2f\n", double{h.pixel.x}, double{h.pixel.y}, double{p.x},
                        double{p.y}, double{p.z}, double{h.confidence});
        }
    }
    return 0;
}

}  // namespace cave
