// cloth_desc_fields.h - every field of tc_cloth_desc, once: its kind, where
// it lives in the native parameters, and the rule its value must keep. The C
// layer derives the defaults, the range checks and both conversions from this
// table (api_desc.cpp), the Python module its keywords (bindings/python).
// A field added to the header is one row here.
//
//   X(kind, field, native, rule, what the rule says)
//
// kind: F32, U32 or VEC3 (float[3] <-> vec3); native: the member of the
// SolverParams sp or CutParams cp it becomes; rule: an expression over the
// desc d that must hold (NaN-safe: written so that a NaN fails it; every
// float is also checked finite first).
#pragma once

#define TC_CLOTH_DESC_FIELDS(X)                                                                              \
    X(F32, density, sp.density, d.density > 0, "must be > 0")                                                \
    X(F32, stretch_stiffness, sp.stretch_stiffness, d.stretch_stiffness >= 0, "must be >= 0")                \
    X(F32, bend_stiffness, sp.bend_stiffness, d.bend_stiffness >= 0, "must be >= 0")                         \
    X(F32, strain_min, sp.strain_min, d.strain_min > 0 && d.strain_min <= 1, "must lie in (0, 1]")           \
    X(F32, strain_max, sp.strain_max, d.strain_max >= 1, "must be >= 1")                                     \
    X(F32, damping, sp.damping, d.damping >= 0 && d.damping < 1, "must lie in [0, 1)")                       \
    X(VEC3, gravity, sp.gravity, true, "")                                                                   \
    X(U32, substeps, sp.substeps, d.substeps >= 1 && d.substeps <= 64, "must lie in [1, 64]")                \
    X(U32, iterations, sp.iterations, d.iterations >= 1 && d.iterations <= 10000, "must lie in [1, 10000]")  \
    X(F32, chebyshev_rho, sp.chebyshev_rho, d.chebyshev_rho >= 0 && d.chebyshev_rho < 1, "must lie in [0, 1)") \
    X(U32, chebyshev_delay, sp.chebyshev_delay, true, "")                                                    \
    X(F32, relaxation, sp.relaxation, d.relaxation > 0 && d.relaxation <= 1, "must lie in (0, 1]")           \
    X(U32, ground_enabled, sp.ground_enabled, d.ground_enabled <= 1, "must be 0 or 1")                       \
    X(F32, ground_height, sp.ground_height, true, "")                                                        \
    X(F32, friction, sp.friction, d.friction >= 0 && d.friction <= 1, "must lie in [0, 1]")                  \
    X(F32, collision_margin, sp.collision_margin, d.collision_margin >= 0, "must be >= 0")                   \
    X(F32, max_speed, sp.max_speed, d.max_speed > 0, "must be > 0")                                          \
    X(F32, cut_snap, cp.snap, d.cut_snap >= 0 && d.cut_snap <= 0.45f, "must lie in [0, 0.45]")               \
    X(F32, cut_face_margin, cp.face_margin, d.cut_face_margin >= 0 && d.cut_face_margin <= 0.3f,             \
      "must lie in [0, 0.3]")                                                                                \
    X(F32, tear_strain, sp.tear_strain, d.tear_strain == 0 || d.tear_strain > 1, "must be 0 (no tearing) or > 1") \
    X(U32, tear_per_step, sp.tear_per_step, d.tear_per_step >= 1 && d.tear_per_step <= 64, "must lie in [1, 64]") \
    X(F32, heat_diffusivity, sp.heat_diffusivity, d.heat_diffusivity >= 0, "must be >= 0")                   \
    X(F32, heat_cooling, sp.heat_cooling, d.heat_cooling >= 0, "must be >= 0")                               \
    X(F32, ambient_temperature, sp.ambient_temperature, true, "")                                            \
    X(F32, shrink_temperature, sp.shrink_temperature, true, "")                                              \
    X(F32, melt_temperature, sp.melt_temperature, d.melt_temperature > d.shrink_temperature,                 \
      "must be above shrink_temperature")                                                                    \
    X(F32, shrink_max, sp.shrink_max, d.shrink_max >= 0 && d.shrink_max <= 0.9f, "must lie in [0, 0.9]")     \
    X(U32, heat_iterations, sp.heat_iterations, d.heat_iterations >= 1 && d.heat_iterations <= 64,           \
      "must lie in [1, 64]")                                                                                 \
    X(F32, tether_scale, sp.tether_scale, d.tether_scale == 0 || d.tether_scale >= 1,                        \
      "must be 0 (no tethers) or >= 1")                                                                      \
    X(F32, tear_speed, sp.tear_speed, d.tear_speed > 0, "must be > 0")                                       \
    X(U32, max_faces, cp.max_faces, true, "")                                                                \
    X(U32, max_vertices, cp.max_vertices, true, "")
