#include "cave/sim_devices/depth_sequence_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "cave/render/image.hpp"
#include "cave/visuals/depth_picture.hpp"
#include "cave/sim_devices/depth_sequences.hpp"
#include "cave/sim_devices/synthetic_depth_camera.hpp"

namespace cave {

DepthSequenceReport run_depth_sequence(GpuContext& gpu, const std::string& name, const DepthSequenceOptions& o) {
    DepthSequenceReport r;
    r.sequence = name;
    const double duration = depth_sequence_duration(name);
    const std::uint32_t w = 640, h = 480;
    SyntheticDepthCamera camera(gpu, o.tracker.pose, o.intrinsics, w, h, o.sensor, o.seed);
    HeadTracker tracker(o.tracker);
    tracker.set_correction(o.correction);
    std::vector<std::uint16_t> mm(static_cast<std::size_t>(w) * h);
    const DepthIntrinsics told = o.tracker_intrinsics.value_or(o.intrinsics);
    for (int i = 0; i < 5; ++i) {
        camera.capture_empty(mm);
        tracker.learn_background(DepthImage{mm, w, h, told});
    }
    if (o.pictures) std::filesystem::create_directories(*o.pictures);

    double sum_measured = 0, sum_filtered = 0, tracking_s = 0, sum_jitter_measured = 0, sum_jitter_filtered = 0;
    std::uint32_t jitter_pairs = 0;
    bool have_previous = false;
    vec3 previous_truth{0.0f}, previous_measured{0.0f}, previous_filtered{0.0f};
    const auto frames = static_cast<std::uint32_t>(std::floor(duration * o.rate_hz)) + 1;
    for (std::uint32_t k = 0; k < frames; ++k) {
        const double t = k / o.rate_hz;
        const DepthSequenceFrame f = depth_sequence_at(name, t);
        camera.capture(f.people, f.dark, mm);
        const auto t0 = std::chrono::steady_clock::now();
        const HeadEstimate e = tracker.update(DepthImage{mm, w, h, told}, t);
        tracking_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++r.frames;
        if (e.state == HeadTrackState::lost || e.state == HeadTrackState::fading) ++r.frames_lost_state;
        if (o.pictures && k % static_cast<std::uint32_t>(std::max(1, o.picture_every)) == 0) {
            char file[64];
            std::snprintf(file, sizeof file, "%s-%04u.png", name.c_str(), k);
            write_png(*o.pictures / file, depth_picture(DepthImage{mm, w, h, told}, tracker.detections()));
        }
        const bool was_detected = have_previous;
        have_previous = false;
        if (!f.trainee) continue;
        // In view: the true head centre projects inside the image, clear of its edges.
        const vec3 truth = head_centre(f.people[*f.trainee]);
        const vec3 c = glm::transpose(o.tracker.pose.rotation) * (truth - o.tracker.pose.position);
        if (c.z <= 0.0f) continue;
        const vec2 px = DepthImage{mm, w, h, o.intrinsics}.project(c);
        const float margin = 0.1f * o.intrinsics.fx / c.z;  // a head's width
        if (px.x < margin || px.y < margin || px.x > static_cast<float>(w) - margin || px.y > static_cast<float>(h) - margin) continue;
        ++r.frames_with_trainee;
        if (f.dark > 0.5f) ++r.frames_dark;
        if (!e.detected) continue;
        ++r.detected;
        const float err = glm::distance(e.measured, truth);
        // Whose head is it? The nearest true head of anyone in the frame.
        for (std::size_t p = 0; p < f.people.size(); ++p)
            if (p != *f.trainee && glm::distance(e.measured, head_centre(f.people[p])) < err) {
                ++r.wrong_person;
                break;
            }
        for (const vec3& fist : fist_centres(f.people[*f.trainee]))
            if (glm::distance(e.measured, fist) < err) {
                ++r.took_a_hand;
                break;
            }
        if (was_detected) {
            const vec3 dm = (e.measured - previous_measured) - (truth - previous_truth);
            const vec3 df = (e.position - previous_filtered) - (truth - previous_truth);
            sum_jitter_measured += double{glm::dot(dm, dm)};
            sum_jitter_filtered += double{glm::dot(df, df)};
            ++jitter_pairs;
        }
        have_previous = true, previous_truth = truth, previous_measured = e.measured, previous_filtered = e.position;
        sum_measured += double{err} * double{err};
        const vec3 d = e.position - truth;
        sum_filtered += double{glm::dot(d, d)};
        r.max_measured_m = std::max(r.max_measured_m, double{err});
    }
    if (r.detected) {
        r.rms_measured_m = std::sqrt(sum_measured / r.detected);
        r.rms_filtered_m = std::sqrt(sum_filtered / r.detected);
    }
    if (jitter_pairs) {
        r.jitter_measured_m = std::sqrt(sum_jitter_measured / jitter_pairs);
        r.jitter_filtered_m = std::sqrt(sum_jitter_filtered / jitter_pairs);
    }
    r.last = tracker.last();
    r.ms_per_frame_tracking = 1000.0 * tracking_s / r.frames;
    return r;
}

}  // namespace cave
