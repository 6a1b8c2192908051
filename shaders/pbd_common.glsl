// Shared by the PBD compute shaders (engine/physics_gpu): the solver's buffers and push
// constants. Each shader mirrors a function of the CPU reference (engine/physics/src/pbd.cpp)
// line for line; `precise` keeps the compiler from fusing or reordering what the reference
// computes separately, so the GPU stays within rounding of the CPU.
layout(local_size_x = 64) in;

struct Stretch { uint a; uint b; float rest; float unused; };
struct Bending { uvec4 p; vec4 k; };   // Q = k k^T
struct Tetra { uvec4 p; vec4 rest; };  // rest.x: signed rest volume
struct Collider { vec4 a; vec4 b; vec4 shape; };  // shape: kind (0 plane, 1 sphere, 2 capsule), radius, friction

// state: the particles (xyz, inverse mass) at the start of the substep, and after it (the
// finish pass writes them back); the renderer draws this buffer. work: the predicted
// positions the constraints and collisions move.
layout(std430, set = 0, binding = 0) buffer State { vec4 state[]; };
layout(std430, set = 0, binding = 1) buffer Work { vec4 work[]; };
layout(std430, set = 0, binding = 2) buffer Velocity { vec4 velocity[]; };
layout(std430, set = 0, binding = 3) readonly buffer Force { vec4 force[]; };
layout(std430, set = 0, binding = 4) readonly buffer StretchSet { Stretch stretch[]; };
layout(std430, set = 0, binding = 5) readonly buffer BendingSet { Bending bending[]; };
layout(std430, set = 0, binding = 6) readonly buffer TetraSet { Tetra tetra[]; };
layout(std430, set = 0, binding = 7) buffer Lambda { float lambda[]; };  // stretch, then bending, then tetrahedra
layout(std430, set = 0, binding = 8) readonly buffer Colliders { Collider colliders[]; };

layout(push_constant) uniform Push {
    uint first;          // first constraint of the colour (constraint passes)
    uint count;          // constraints of the colour, or particles
    uint lambda_offset;  // where this type's multipliers start
    uint collider_count;
    float h;             // substep, s
    float alpha;         // compliance / h^2
    float damping;       // velocity factor of the substep
    float max_speed;
    vec4 gravity;
    vec4 wind;           // xyz m/s, w drag 1/s
    float margin;        // collision margin, m
    uint last_iteration;
    uint unused0;
    uint unused1;
} pc;
