#include "cave/training/particle_prediction.hpp"

#include <stdexcept>

namespace cave::training {

void hash_counts(StateHasher& h, const PredictionCounts& c) {
    h.value(c.matched).value(c.predicted).value(c.kept_for_the_game).value(c.kept_near_the_head).value(c.back_near_the_head);
}

float distance_to_box(vec3 p, const Aabb& box) { return glm::length(glm::max(glm::max(box.min - p, p - box.max), vec3(0.0f))); }

bool boxes_overlap(const Aabb& a, const Aabb& b) { return glm::all(glm::lessThanEqual(a.min, b.max)) && glm::all(glm::lessThanEqual(b.min, a.max)); }

ParticlePredictor::ParticlePredictor(std::shared_ptr<const predict::TrajectoryModel> model, PredictionPolicy policy, float dt)
    : model_(std::move(model)), policy_(policy), dt_(dt) {
    if (!model_) throw std::invalid_argument("ParticlePredictor needs a model");
    matched_ = model_->config().matched;
    last_sample_ = model_->config().samples - 1;
}

void ParticlePredictor::after_simulated_step(ParticleTrack& t, vec3 position, std::span<const Aabb> matters, vec3 head) {
    if (t.track != ParticleTrack::simulating) return;
    ++t.sample;
    if (t.sample == matched_ / 2) t.half = position - t.start;
    if (t.sample != matched_ - 1) return;
    ++counts_.matched;
    const predict::PredictedTrack track = model_->match(t.half, position - t.start);
    // The rest of the track piece by piece (relative to the start, so the tests move by it).
    model_->remaining_segments(track, matched_, policy_.margin_m, segments_, 6);
    const vec3 head_rel = head - t.start;
    // First the whole rest against each box (most are nowhere near), then the pieces.
    Aabb rest;
    for (const Aabb& piece : segments_) rest.add(piece);
    const Aabb rest_world{rest.min + t.start, rest.max + t.start};
    near_boxes_.clear();
    for (const Aabb& box : matters)
        if (boxes_overlap(rest_world, box)) near_boxes_.push_back({box.min - t.start, box.max - t.start});
    bool meets = false, near_head = false;
    const bool head_near_rest = distance_to_box(head_rel, rest) < policy_.near_head_m;
    for (const Aabb& piece : segments_) {
        for (const Aabb& box : near_boxes_) meets = meets || boxes_overlap(piece, box);
        near_head = near_head || (head_near_rest && distance_to_box(head_rel, piece) < policy_.near_head_m);
        if (meets) break;
    }
    if (!policy_.predict_everything && (meets || near_head)) {
        ++(meets ? counts_.kept_for_the_game : counts_.kept_near_the_head);
        t.track = ParticleTrack::simulated_to_the_end;
        return;
    }
    ++counts_.predicted;
    if (free_.empty()) {
        t.track = static_cast<std::int32_t>(tracks_.size());
        tracks_.push_back(track);
    } else {
        t.track = free_.back();
        free_.pop_back();
        tracks_[static_cast<std::size_t>(t.track)] = track;
    }
}

bool ParticlePredictor::predicted_step(ParticleTrack& t, vec3& position, vec3& velocity, vec3 head) {
    if (t.sample < last_sample_) ++t.sample;
    const vec3 next = t.start + model_->position(tracks_[static_cast<std::size_t>(t.track)], t.sample);
    const vec3 d = next - head;
    if (glm::dot(d, d) < policy_.near_head_m * policy_.near_head_m && !policy_.predict_everything) {
        // Back to the simulation: the curve's velocity over the last step (what semi-implicit
        // Euler's position update means by it).
        velocity = (next - position) / dt_;
        ++counts_.back_near_the_head;
        release(t);
        t.track = ParticleTrack::simulated_to_the_end;
        position = next;
        return false;
    }
    position = next;
    return true;
}

void ParticlePredictor::release(ParticleTrack& t) {
    if (!t.predicted()) return;
    free_.push_back(t.track);
    t.track = ParticleTrack::simulating;
}

}  // namespace cave::training
