// The render cluster's side of a session (docs/cluster.md). Per presented frame:
//
//   master: [swap barrier of the frame before] -> broadcast packet k -> draw its own screens
//           -> simulate frame k+1 ...
//   node:   receive packet k -> draw its screens -> swap barrier k -> write its wall images
//
// The master meets frame k's swap barrier only when it is about to send k+1, so it simulates
// the next frame while the nodes draw this one; all ranks still call the collectives in one
// order (broadcast k, barrier k, broadcast k+1, ...).
#include <algorithm>
#include <cstdio>
#include <fstream>

#include <sys/resource.h>
#include <unistd.h>

#include "cave/cluster/mpi_link.hpp"
#include "cave/core/log.hpp"
#include "session_internals.hpp"

namespace cave {

namespace {

std::string frame_file(std::uint64_t frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05llu.png", static_cast<unsigned long long>(frame));
    return name;
}

// Atomically (a launcher may read it at any moment, and the job may die at any moment).
// "frame": k means every wall drew frame k and wrote every frame before it: a restart
// at k loses nothing.
void write_progress(const std::filesystem::path& file, std::uint64_t frame) {
    if (file.empty()) return;
    const std::filesystem::path tmp = file.string() + ".tmp";
    {
        std::ofstream out(tmp);
        out << "{\"frame\": " << frame << "}\n";
        if (!out) return;  // progress is advice for a restart; the session goes on without it
    }
    std::error_code ec;
    std::filesystem::rename(tmp, file, ec);
}

}  // namespace

Session::Cluster::Cluster(const ClusterSettings& s, const DisplayConfig& display)
    : settings(s), own_screens(screens_of_rank(display, s.screen_rank, s.link->rank())) {
    std::int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    bool any = false;
    for (const Screen& screen : display.screens) {
        if (!draws_screen(screen.name)) continue;
        const PixelRect& v = screen.viewport;
        const std::int32_t right = v.x + static_cast<std::int32_t>(v.width), bottom = v.y + static_cast<std::int32_t>(v.height);
        x0 = any ? std::min(x0, v.x) : v.x;
        y0 = any ? std::min(y0, v.y) : v.y;
        x1 = any ? std::max(x1, right) : right;
        y1 = any ? std::max(y1, bottom) : bottom;
        any = true;
    }
    own_rect = {x0, y0, static_cast<std::uint32_t>(x1 - x0), static_cast<std::uint32_t>(y1 - y0)};
}

void Session::write_wall_images(std::uint64_t frame, const ImageRgba8& image, bool all_screens) {
    for (const Screen& screen : config_.render->display->screens) {
        if (!all_screens && !cluster_->draws_screen(screen.name)) continue;
        const std::filesystem::path dir = config_.render->out_dir / ("wall-" + screen.name);
        std::filesystem::create_directories(dir);
        const PixelRect& v = screen.viewport;
        write_png(dir / frame_file(frame), crop_image(image, static_cast<std::uint32_t>(v.x), static_cast<std::uint32_t>(v.y), v.width, v.height));
        if (cluster_) ++cluster_->images;
    }
}

void Session::Cluster::draw(OffscreenTarget& target, const DrawList& draws, const std::vector<RenderView>& views) {
    own_views.clear();
    for (const RenderView& v : views)
        if (draws_screen(v.name)) own_views.push_back(v);
    target.submit(draws, own_views);
    target.finish();  // the swap barrier needs the image done
}

void Session::show_walls(std::uint64_t frame) {
    Cluster& c = *cluster_;
    if (c.writing.valid()) c.writing.get();  // one at a time; a write error surfaces here
    std::swap(c.drawn, c.showing);
    c.writing = std::async(std::launch::async, [this, frame] {
        // Background work: below the rank's own thread (drawing, receiving the next frame),
        // which is what the other ranks wait for.
        setpriority(PRIO_PROCESS, static_cast<id_t>(gettid()), 10);
        write_wall_images(frame, cluster_->showing, false);
    });
}

void Session::present_cluster(std::uint64_t frame, double simulation_time, bool head_tracked, const HeadPose& head, const mat4& rig) {
    Cluster& c = *cluster_;
    // A restarted job fast-forwards: the frames the walls already showed are simulated only.
    if (frame < c.settings.resume_frame) return;
    Presentation& p = *presentation_;
    if (c.unswapped) {
        if (c.writing.valid()) c.writing.get();  // as the nodes: the frame before is on disk
        c.settings.link->swap_barrier();
        if (c.drawn_pending) show_walls(*c.unswapped);
        write_progress(c.settings.progress_file, *c.unswapped);
        c.unswapped.reset();
        c.drawn_pending = false;
    }
    build_draw_list(world_, assets_, p.draws);
    FrameHeader h;
    h.frame = frame;
    h.simulation_time = simulation_time;
    h.head = head;
    h.head_tracked = head_tracked;
    h.rig_to_world = rig;
    const auto packet = c.encoder.encode(h, p.draws, assets_);
    c.settings.link->broadcast(packet);
    c.stats.packet_bytes.push_back(c.encoder.last().packet_bytes);
    c.stats.body_bytes.push_back(c.encoder.last().body_bytes);
    ++c.stats.frames_sent;
    c.unswapped = frame;
    if (!c.own_screens.empty()) {
        update_rig_views(head_tracked, head, rig);
        c.draw(*p.target, p.draws, rig_views_[0]);
        c.drawn_pending = true;
    }
}

void Session::finish_cluster(SessionResult& r) {
    Cluster& c = *cluster_;
    MpiLink& link = *c.settings.link;
    if (c.unswapped) {
        if (c.writing.valid()) c.writing.get();
        link.swap_barrier();
        if (c.drawn_pending) show_walls(*c.unswapped);
        write_progress(c.settings.progress_file, *c.unswapped);
    }
    if (c.writing.valid()) c.writing.get();
    FrameHeader end;
    end.end = true;
    link.broadcast(c.encoder.encode(end, DrawList{}, assets_));
    // The nodes' barrier waits, frame by frame: the smallest is the last rank to arrive,
    // whose wait is the barrier's own cost (the others also wait for it to finish drawing).
    c.stats.broadcast_s.assign(link.broadcast_seconds().begin(), link.broadcast_seconds().end() - 1);  // not the end packet
    c.stats.barrier_s = link.reduce_min(link.barrier_seconds());
    c.stats.images_per_rank = link.gather(c.images);
    c.stats.ranks = link.size();
    r.cluster = c.stats;
    r.images_written = 0;
    for (std::uint64_t n : c.stats.images_per_rank) r.images_written += n;
}

SessionResult Session::run_render_node() {
    Cluster& c = *cluster_;
    MpiLink& link = *c.settings.link;
    Presentation& p = *presentation_;
    for (;;) {
        link.receive(c.received);
        const FrameHeader h = c.decoder.decode(c.received, p.draws, assets_);
        if (h.end) break;
        update_rig_views(h.head_tracked, h.head, h.rig_to_world);
        if (p.window) {
            // A wall's window: its screens at their places within their bounds, shown when
            // every rank has drawn the frame (the swap barrier between render and present).
            p.window->poll_events();
            if (p.window->should_close()) throw RenderError("the window of wall(s) " + c.own_screens.front() + "... was closed");
            bool swapped = false;
            p.window->draw(
                *p.renderer, p.draws, [&](VkExtent2D size, std::vector<RenderView>& out) { p.layout.views(rig_views_[0], size, out); },
                [&] {
                    link.swap_barrier();
                    swapped = true;
                });
            if (!swapped) link.swap_barrier();  // nothing drawn (minimised): still in step with the others
            c.images = p.window->frames_presented();
            continue;
        }
        if (!c.own_screens.empty()) c.draw(*p.target, p.draws, rig_views_[0]);
        // The frame before is on disk before this barrier: once it passes, every wall has
        // written every frame before this one (what a restart relies on).
        if (c.writing.valid()) c.writing.get();
        link.swap_barrier();
        if (!c.own_screens.empty()) show_walls(h.frame);
    }
    if (c.writing.valid()) c.writing.get();
    link.reduce_min(link.barrier_seconds());
    link.gather(c.images);
    SessionResult r;
    r.scene_name = scene_.name;
    r.images_written = c.images;
    r.gpu_name = p.gpu.device_name();
    r.validation_errors = p.gpu.validation_errors();
    return r;
}

}  // namespace cave
