// api_desc.cpp - defaults of the cloth and grid descs, and their translation
// (with range checks) into the native parameter structs.
#include <cmath>
#include <cstring>

#include "api_desc.h"

using namespace tc::api;

extern "C" {

TC_API void tc_cloth_desc_init(tc_cloth_desc* out, uint32_t struct_size) {
    if (!out || struct_size < sizeof(uint32_t)) return;
    tc_cloth_desc full;
    tc_cloth_desc* d = &full;
    const tc::SolverParams sp;
    const tc::CutParams cp;
    *d = tc_cloth_desc{};
    d->struct_size = sizeof(tc_cloth_desc);
    d->density = sp.density;
    d->stretch_stiffness = sp.stretch_stiffness;
    d->bend_stiffness = sp.bend_stiffness;
    d->strain_min = sp.strain_min;
    d->strain_max = sp.strain_max;
    d->damping = sp.damping;
    d->gravity[0] = sp.gravity.x;
    d->gravity[1] = sp.gravity.y;
    d->gravity[2] = sp.gravity.z;
    d->substeps = sp.substeps;
    d->iterations = sp.iterations;
    d->chebyshev_rho = sp.chebyshev_rho;
    d->chebyshev_delay = sp.chebyshev_delay;
    d->relaxation = sp.relaxation;
    d->ground_enabled = sp.ground_enabled;
    d->ground_height = sp.ground_height;
    d->friction = sp.friction;
    d->collision_margin = sp.collision_margin;
    d->max_speed = sp.max_speed;
    d->cut_snap = cp.snap;
    d->cut_face_margin = cp.face_margin;
    d->tear_strain = sp.tear_strain;
    d->tear_per_step = sp.tear_per_step;
    d->heat_diffusivity = sp.heat_diffusivity;
    d->heat_cooling = sp.heat_cooling;
    d->ambient_temperature = sp.ambient_temperature;
    d->shrink_temperature = sp.shrink_temperature;
    d->melt_temperature = sp.melt_temperature;
    d->shrink_max = sp.shrink_max;
    d->heat_iterations = sp.heat_iterations;
    d->tether_scale = sp.tether_scale;
    d->tear_speed = sp.tear_speed;
    d->max_faces = cp.max_faces;
    d->max_vertices = cp.max_vertices;
    write_struct_prefix(out, full, struct_size);
}

// The 1.0 ABI's entry point: its hosts' struct ends at tear_per_step.
TC_API void tc_cloth_desc_default(tc_cloth_desc* d) { tc_cloth_desc_init(d, TC_CLOTH_DESC_SIZE_1_0); }

// The first struct_size bytes of what the 1.0 default writes (these structs
// have not grown since).
TC_API void tc_grid_desc_init(tc_grid_desc* g, uint32_t struct_size) {
    tc_grid_desc full;
    tc_grid_desc_default(&full);
    write_struct_prefix(g, full, struct_size);
}
TC_API void tc_context_desc_init(tc_context_desc* c, uint32_t struct_size) {
    tc_context_desc full;
    tc_context_desc_default(&full);
    write_struct_prefix(c, full, struct_size);
}

TC_API void tc_grid_desc_default(tc_grid_desc* g) {
    if (!g) return;
    *g = tc_grid_desc{};
    g->struct_size = sizeof(tc_grid_desc);
    g->width = 1.0f;
    g->height = 1.0f;
    g->res_u = 32;
    g->res_v = 32;
    g->axis_u[0] = 1.0f;
    g->axis_v[1] = 1.0f;
}

}  // extern "C"

namespace tc::api {

namespace {
void full_cloth_defaults(tc_cloth_desc* d) { tc_cloth_desc_init(d, sizeof *d); }

tc_status bad(const char* field, const char* rule) {
    return error(TC_ERROR_INVALID_ARGUMENT, std::string("tc_cloth_desc.") + field + " " + rule);
}
}  // namespace

tc_status params_from_desc(const tc_cloth_desc* in, SolverParams& sp, CutParams& cp) {
    tc_cloth_desc d;
    if (tc_status s = read_desc(in, d, full_cloth_defaults, "tc_cloth_desc", TC_CLOTH_DESC_SIZE_1_0)) return s;
    const float fs[] = {d.density,          d.stretch_stiffness, d.bend_stiffness, d.strain_min,
                        d.strain_max,       d.damping,           d.gravity[0],     d.gravity[1],
                        d.gravity[2],       d.chebyshev_rho,     d.relaxation,     d.ground_height,
                        d.friction,         d.collision_margin,  d.max_speed,      d.cut_snap,
                        d.cut_face_margin,  d.tear_strain,       d.heat_diffusivity, d.heat_cooling,
                        d.ambient_temperature, d.shrink_temperature, d.melt_temperature, d.shrink_max,
                        d.tether_scale,     d.tear_speed};
    for (float f : fs)
        if (!std::isfinite(f)) return error(TC_ERROR_NON_FINITE, "tc_cloth_desc holds a NaN or infinite number");
    if (!(d.density > 0)) return bad("density", "must be > 0");
    if (!(d.stretch_stiffness >= 0)) return bad("stretch_stiffness", "must be >= 0");
    if (!(d.bend_stiffness >= 0)) return bad("bend_stiffness", "must be >= 0");
    if (!(d.strain_min > 0 && d.strain_min <= 1)) return bad("strain_min", "must lie in (0, 1]");
    if (!(d.strain_max >= 1)) return bad("strain_max", "must be >= 1");
    if (!(d.damping >= 0 && d.damping < 1)) return bad("damping", "must lie in [0, 1)");
    if (d.substeps < 1 || d.substeps > 64) return bad("substeps", "must lie in [1, 64]");
    if (d.iterations < 1 || d.iterations > 10000) return bad("iterations", "must lie in [1, 10000]");
    if (!(d.chebyshev_rho >= 0 && d.chebyshev_rho < 1)) return bad("chebyshev_rho", "must lie in [0, 1)");
    if (!(d.relaxation > 0 && d.relaxation <= 1)) return bad("relaxation", "must lie in (0, 1]");
    if (d.ground_enabled > 1) return bad("ground_enabled", "must be 0 or 1");
    if (!(d.friction >= 0 && d.friction <= 1)) return bad("friction", "must lie in [0, 1]");
    if (!(d.collision_margin >= 0)) return bad("collision_margin", "must be >= 0");
    if (!(d.max_speed > 0)) return bad("max_speed", "must be > 0");
    if (!(d.cut_snap >= 0 && d.cut_snap <= 0.45f)) return bad("cut_snap", "must lie in [0, 0.45]");
    if (!(d.cut_face_margin >= 0 && d.cut_face_margin <= 0.3f)) return bad("cut_face_margin", "must lie in [0, 0.3]");
    if (!(d.tear_strain == 0 || d.tear_strain > 1)) return bad("tear_strain", "must be 0 (no tearing) or > 1");
    if (d.tear_per_step < 1 || d.tear_per_step > 64) return bad("tear_per_step", "must lie in [1, 64]");
    if (!(d.heat_diffusivity >= 0)) return bad("heat_diffusivity", "must be >= 0");
    if (!(d.heat_cooling >= 0)) return bad("heat_cooling", "must be >= 0");
    if (!(d.melt_temperature > d.shrink_temperature))
        return bad("melt_temperature", "must be above shrink_temperature");
    if (!(d.shrink_max >= 0 && d.shrink_max <= 0.9f)) return bad("shrink_max", "must lie in [0, 0.9]");
    if (d.heat_iterations < 1 || d.heat_iterations > 64) return bad("heat_iterations", "must lie in [1, 64]");
    if (!(d.tether_scale == 0 || d.tether_scale >= 1)) return bad("tether_scale", "must be 0 (no tethers) or >= 1");
    if (!(d.tear_speed > 0)) return bad("tear_speed", "must be > 0");
    sp.density = d.density;
    sp.stretch_stiffness = d.stretch_stiffness;
    sp.bend_stiffness = d.bend_stiffness;
    sp.strain_min = d.strain_min;
    sp.strain_max = d.strain_max;
    sp.damping = d.damping;
    sp.gravity = vec3{d.gravity[0], d.gravity[1], d.gravity[2]};
    sp.substeps = d.substeps;
    sp.iterations = d.iterations;
    sp.chebyshev_rho = d.chebyshev_rho;
    sp.chebyshev_delay = d.chebyshev_delay;
    sp.relaxation = d.relaxation;
    sp.ground_enabled = d.ground_enabled;
    sp.ground_height = d.ground_height;
    sp.friction = d.friction;
    sp.collision_margin = d.collision_margin;
    sp.max_speed = d.max_speed;
    sp.tear_strain = d.tear_strain;
    sp.tear_per_step = d.tear_per_step;
    sp.heat_diffusivity = d.heat_diffusivity;
    sp.heat_cooling = d.heat_cooling;
    sp.ambient_temperature = d.ambient_temperature;
    sp.shrink_temperature = d.shrink_temperature;
    sp.melt_temperature = d.melt_temperature;
    sp.shrink_max = d.shrink_max;
    sp.heat_iterations = d.heat_iterations;
    sp.tether_scale = d.tether_scale;
    sp.tear_speed = d.tear_speed;
    cp.snap = d.cut_snap;
    cp.face_margin = d.cut_face_margin;
    cp.max_faces = d.max_faces;
    cp.max_vertices = d.max_vertices;
    return TC_OK;
}

}  // namespace tc::api
