#pragma once
// Physics prediction inside a live particle effect (docs/physics.md, "Predicted particles in
// a session"; after Dupre, Argyriou and Greenhill). Every particle is simulated for its
// first `matched` steps; then its track is matched to the effect's trained model and, unless
// the rest of it could matter, the particle follows the predicted curve instead of being
// simulated. It matters -- and stays on the real code to the end -- when the box holding its
// predicted rest enters something the game tests particles against (a burning surface's
// columns, a solid the droplets would bounce off) or comes within `near_head_m` of the
// tracked head (the paper's "distance from the camera": near the eye an error shows). A
// predicted particle the head comes near later goes back to the simulation, with the
// curve's velocity. Everything is a function of the session's own state: deterministic.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "cave/core/hash.hpp"
#include "cave/core/math.hpp"
#include "cave/physics_predict/trajectory_model.hpp"

namespace cave::training {

struct PredictionPolicy {
    // Nearer than this to the head, a particle is simulated: within arm's length, where a
    // stream's or a droplet's every centimetre shows (a stream reaches its match ~1.7 m out).
    float near_head_m = 1.0f;
    // Grown around a predicted rest's box before it is tested: the curve between the
    // samples the box is made of, and the prediction's error (the paper's Table 2 error
    // is ~1 % of the effect's size; its worst particles a few cm).
    float margin_m = 0.25f;
    // For `cave predict-check --session` only: every particle predicted after its match,
    // whatever its rest would meet -- what a predicted particle costs where prediction
    // applies, against the simulation (never in a session: the game would lose agent).
    bool predict_everything = false;
};

// What a particle's prediction stands at; kept beside the effect's own per-particle arrays.
struct ParticleTrack {
    vec3 start{0.0f};  // where it was emitted
    vec3 half{0.0f};  // at sample matched / 2, relative to the start
    std::uint16_t sample = 0;  // steps since it was emitted
    static constexpr std::int32_t simulating = -1, simulated_to_the_end = -2;
    std::int32_t track = simulating;  // >= 0: it follows that predicted track
    bool predicted() const { return track >= 0; }
};

// Counts over an effect's life (the session's report and the benchmark read them).
struct PredictionCounts {
    std::uint64_t matched = 0;  // particles that reached the match
    std::uint64_t predicted = 0;  // of those, handed to the curve
    std::uint64_t kept_for_the_game = 0;  // kept simulated: the rest would meet what the game tests
    std::uint64_t kept_near_the_head = 0;  // kept simulated: the rest comes near the head
    std::uint64_t back_near_the_head = 0;  // predicted, then simulated again as the head came near
};

class ParticlePredictor {
public:
    // `dt`: the effect's step, which must be the model's (checked by whoever makes one).
    ParticlePredictor(std::shared_ptr<const predict::TrajectoryModel> model, PredictionPolicy policy, float dt);

    // After a particle has been simulated one step to `position`: counts the step and, at
    // the match, decides whether it goes on predicted. `matters`: what the game tests its
    // particles against; `head`: the tracked head.
    void after_simulated_step(ParticleTrack& t, vec3 position, std::span<const Aabb> matters, vec3 head);
    // A predicted particle's step: its position on the curve. Returns false when the head
    // came near and the particle is simulated again from here (`velocity` then set).
    bool predicted_step(ParticleTrack& t, vec3& position, vec3& velocity, vec3 head);
    // A particle that leaves the effect (landed, burnt out) gives its track back.
    void release(ParticleTrack& t);

    const PredictionCounts& counts() const { return counts_; }
    std::size_t live_tracks() const { return tracks_.size() - free_.size(); }
    const predict::TrajectoryModel& model() const { return *model_; }

private:
    std::shared_ptr<const predict::TrajectoryModel> model_;
    PredictionPolicy policy_;
    float dt_;
    std::size_t matched_, last_sample_;
    std::vector<predict::PredictedTrack> tracks_;
    std::vector<std::int32_t> free_;  // tracks_ slots no particle follows (reused last-freed first: deterministic)
    std::vector<Aabb> segments_, near_boxes_;  // scratch: the rest of the track being decided, what its box meets
    PredictionCounts counts_;
};

// The counts into an effect's state hash.
void hash_counts(StateHasher& h, const PredictionCounts& c);

// Distance from a point to a box (0 inside).
float distance_to_box(vec3 p, const Aabb& box);
bool boxes_overlap(const Aabb& a, const Aabb& b);

}  // namespace cave::training
