// params.h - the native mirror of tc_cloth_desc: plain values, validated once
// by the C API layer.
#pragma once

#include <cstdint>

#include "core/math.h"

namespace tc {

struct SolverParams {
    float density = 0.2f;
    float stretch_stiffness = 2000.0f;
    float bend_stiffness = 0.002f;
    float strain_min = 1.0f;
    float strain_max = 1.0f;
    float damping = 0.1f;
    vec3 gravity{0.0f, -9.81f, 0.0f};
    // Measured on the scene meshes hanging from two corners: small substeps
    // with a few accelerated iterations each converge far better than one
    // step of many iterations for the same work (docs/solver.md).
    uint32_t substeps = 10;
    uint32_t iterations = 8;
    float chebyshev_rho = 0.8f;
    uint32_t chebyshev_delay = 5;
    float relaxation = 1.0f;
    uint32_t ground_enabled = 0;
    float ground_height = 0.0f;
    float friction = 0.3f;
    float collision_margin = 0.005f;
    float max_speed = 1000.0f;
    // Tearing: a face whose largest principal stretch passes tear_strain tears
    // through, perpendicular to it; at most tear_per_step tears a step. 0 = off.
    float tear_strain = 0.0f;
    uint32_t tear_per_step = 1;
    // How fast a crack runs (m/s): each step a loaded tip moves on by one mean
    // edge length while tear_speed * dt (accumulated) allows.
    float tear_speed = 3.0f;
    // Heat (active once a heat source or a temperature field is set): implicit
    // diffusion over the rest shape, Newton cooling towards the ambient
    // temperature, shrinking between shrink_temperature and melt_temperature
    // (down to 1 - shrink_max of the rest size, never undone), and melting
    // above melt_temperature: the cloth is cut along that isoline and the hot
    // side removed. The diffusivity is game-scale (heat visibly spreads in
    // seconds), not a fabric's.
    float heat_diffusivity = 2e-3f;  // m^2/s
    float heat_cooling = 0.05f;      // 1/s
    float ambient_temperature = 20.0f;
    float shrink_temperature = 120.0f;
    float melt_temperature = 250.0f;
    float shrink_max = 0.3f;
    uint32_t heat_iterations = 8;
    // Tethers (solver/tethers.h): a vertex stays within tether_scale times
    // its shortest rest path to the nearest pin (times tear_strain where the
    // cloth tears, so that it can stretch far enough to). 0 = no tethers.
    float tether_scale = 1.1f;
    // Not a desc field: set by the cloth from its mesh at creation. A pull
    // (external force) accelerates a vertex as if it weighed at least this
    // much (kg): a vertex a cut left with a sliver's mass would otherwise fly
    // off at the first gentle pull.
    float pull_mass_floor = 0.0f;
};

struct CutParams {
    float snap = 0.1f;
    float face_margin = 0.1f;
    // The most faces the cloth may have (0: four times its faces at creation,
    // and at least those plus 16384; see face_budget).
    uint32_t max_faces = 0;
    // The most vertices, the same way (see vertex_budget).
    uint32_t max_vertices = 0;
    // Not a desc field: set by the cloth from its mesh at creation. Its mean
    // edge length (m, rest shape): the scale of what lies "a hair" beside a
    // boundary (kAlongBoundary); 0 measures that by each face alone.
    float mean_edge = 0.0f;

    // The values the remesh uses (tearcloth.h documents these floors): a
    // snap below 1e-3 of an edge and a margin below 0.01 would make slivers
    // of float-rounding size.
    float snap_used() const { return snap > 1e-3f ? snap : 1e-3f; }
    float face_margin_used() const { return face_margin > 0.3f ? 0.3f : (face_margin > 0.01f ? face_margin : 0.01f); }
    // The budgets refine_mesh checks (kNone-like: none).
    uint32_t face_limit() const { return max_faces ? max_faces : 0xffffffffu; }
    uint32_t vertex_limit() const { return max_vertices ? max_vertices : 0xffffffffu; }
};

// The face budget a cloth created with `created_faces` faces has.
inline uint32_t default_budget(uint32_t created) {
    const uint64_t b = created * 4ull > created + 16384ull ? created * 4ull : created + 16384ull;
    return b > 0xfffffff0ull ? 0xfffffff0u : uint32_t(b);
}
inline uint32_t face_budget(const CutParams& cp, uint32_t created_faces) {
    return cp.max_faces ? cp.max_faces : default_budget(created_faces);
}
// The vertex budget a cloth created with `created_vertices` vertices has.
inline uint32_t vertex_budget(const CutParams& cp, uint32_t created_vertices) {
    return cp.max_vertices ? cp.max_vertices : default_budget(created_vertices);
}

constexpr uint32_t kMaxSpheres = 64;

struct Sphere {
    vec3 c;
    float r;
};

constexpr uint32_t kMaxHeatSources = 64;

// Heats vertices within r of c by rate * (1 - d^2/r^2)^2 degrees per second.
struct HeatSource {
    vec3 c;
    float r;
    float rate;
};

}  // namespace tc
