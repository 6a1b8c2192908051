#include "cave/sim_devices/depth_calibration.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "cave/sim_devices/synthetic_depth_camera.hpp"

namespace cave {

BodyPart board_prop(const Checkerboard& board, const TrackedBoardPose& pose) {
    const std::vector<vec3> corners = checkerboard_corners(board, pose);
    vec3 mid{0.0f};
    for (const vec3& c : corners) mid += c;
    mid /= static_cast<float>(corners.size());
    const mat3 board_to_tracker = glm::inverse(pose.rotation);  // the board's x right, y up, z its normal
    const float thickness = 0.01f;
    const vec3 normal = board_to_tracker[2];  // towards the camera for a board facing it
    return {BodyShape::box, mid - normal * (0.5f * thickness), glm::quat_cast(board_to_tracker),
            vec3{static_cast<float>(board.w + 1) * board.alpha_m, static_cast<float>(board.h + 1) * board.alpha_m, thickness}};
}

std::vector<DepthObservation> rendered_sweep(GpuContext& gpu, const SimulatedSweep& sweep,
                                             const std::function<void(std::uint32_t, std::uint32_t)>& progress) {
    const std::uint32_t w = 640, h = 480;
    SyntheticDepthCamera camera(gpu, sweep.camera, sweep.intrinsics, w, h, sweep.sensor, sweep.seed);
    const TrackerToCamera extrinsics = tracker_to_camera(sweep.camera);
    const std::vector<TrackedBoardPose> poses =
        sweep_board_poses(sweep.poses, sweep.seed, sweep.board, sweep.camera, sweep.intrinsics, w, h, sweep.volume);
    DepthFrame frame;
    frame.width = w, frame.height = h, frame.intrinsics = sweep.intrinsics;
    frame.depth_mm.resize(static_cast<std::size_t>(w) * h);
    std::vector<DepthObservation> all;
    for (std::uint32_t i = 0; i < poses.size(); ++i) {
        const BodyPart prop = board_prop(sweep.board, poses[i]);
        camera.capture({}, std::span<const BodyPart>(&prop, 1), 0.0f, frame.depth_mm);
        const auto seen = observe_corners(corners_in_camera(checkerboard_corners(sweep.board, poses[i]), extrinsics), frame);
        all.insert(all.end(), seen.begin(), seen.end());
        if (progress) progress(i + 1, static_cast<std::uint32_t>(poses.size()));
    }
    return all;
}

std::vector<DepthObservation> load_observations_csv(const std::filesystem::path& path) {
    std::ifstream f(path);
    if (!f) throw std::runtime_error(path.string() + ": cannot read");
    std::vector<DepthObservation> out;
    std::string line;
    for (int n = 1; std::getline(f, line); ++n) {
        if (line.empty() || line[0] == '#' || (n == 1 && line.find_first_of("0123456789") != 0)) continue;
        std::istringstream in(line);
        DepthObservation o{};
        char c1 = 0, c2 = 0, c3 = 0;
        if (!(in >> o.pixel.x >> c1 >> o.pixel.y >> c2 >> o.measured_mm >> c3 >> o.true_distance_m) || c1 != ',' || c2 != ',' || c3 != ',')
            throw std::runtime_error(path.string() + ": line " + std::to_string(n) + ": expected u,v,measured_mm,true_distance_m");
        if (!(o.measured_mm > 0.0f) || !(o.true_distance_m > 0.0f) || o.true_distance_m > 65.0f)
            throw std::runtime_error(path.string() + ": line " + std::to_string(n) + ": depths must be positive (mm, m)");
        out.push_back(o);
    }
    return out;
}

void save_observations_csv(const std::filesystem::path& path, const std::vector<DepthObservation>& observations) {
    std::ofstream f(path);
    if (!f) throw std::runtime_error(path.string() + ": cannot write");
    f << "u,v,measured_mm,true_distance_m\n";
    f.precision(9);  // floats round-trip exactly
    for (const DepthObservation& o : observations) f << o.pixel.x << ',' << o.pixel.y << ',' << o.measured_mm << ',' << o.true_distance_m << '\n';
}

ImageRgba8 coverage_picture(const DepthCorrectionTable& table, float near_mm, float far_mm) {
    const std::uint32_t nx = table.nodes_x(), ny = table.nodes_y(), nb = table.bins(), scale = 8;
    const CorrectionTableLayout& l = table.layout();
    const std::uint32_t b0 = static_cast<std::uint32_t>(std::max(0.0f, (near_mm - l.min_mm) / l.bin_mm));
    const std::uint32_t b1 = std::min(nb, static_cast<std::uint32_t>(std::max(0.0f, (far_mm - l.min_mm) / l.bin_mm)) + 1);
    const std::uint32_t strip = nb * 3;
    ImageRgba8 img{nx * scale + 16 + strip, std::max(ny * scale, 100u), {}};
    img.pixels.assign(static_cast<std::size_t>(img.width) * img.height * 4, 0);
    auto put = [&](std::uint32_t x, std::uint32_t y, float share) {
        std::uint8_t* p = &img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 4];
        p[0] = static_cast<std::uint8_t>(60.0f * (1.0f - share)), p[1] = static_cast<std::uint8_t>(40.0f + 215.0f * share), p[2] = 40, p[3] = 255;
    };
    for (std::uint32_t y = 0; y < ny; ++y)
        for (std::uint32_t x = 0; x < nx; ++x) {
            std::uint32_t seen = 0;
            for (std::uint32_t b = b0; b < b1; ++b) seen += table.observed(x, y, b);
            const float share = b1 > b0 ? static_cast<float>(seen) / static_cast<float>(b1 - b0) : 0.0f;
            for (std::uint32_t dy = 0; dy < scale; ++dy)
                for (std::uint32_t dx = 0; dx < scale; ++dx) put(x * scale + dx, y * scale + dy, share);
        }
    for (std::uint32_t b = 0; b < nb; ++b) {
        std::uint32_t seen = 0;
        for (std::uint32_t y = 0; y < ny; ++y)
            for (std::uint32_t x = 0; x < nx; ++x) seen += table.observed(x, y, b);
        const float share = static_cast<float>(seen) / static_cast<float>(nx * ny);
        const auto bar = static_cast<std::uint32_t>(share * static_cast<float>(img.height - 1));
        for (std::uint32_t y = 0; y < img.height; ++y)
            for (std::uint32_t dx = 0; dx < 3; ++dx) {
                const std::uint32_t x = nx * scale + 16 + b * 3 + dx;
                if (img.height - 1 - y <= bar) put(x, y, share);
                else img.pixels[(static_cast<std::size_t>(y) * img.width + x) * 4 + 3] = 255;
            }
    }
    return img;
}

}  // namespace cave
