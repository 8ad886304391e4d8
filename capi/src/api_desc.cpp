// api_desc.cpp - defaults of the cloth and grid descs, and their translation
// (with range checks) into the native parameter structs.
#include <cmath>
#include <cstring>

#include "api_desc.h"
#include "cloth_desc_fields.h"

using namespace tc::api;

namespace {

// One desc field to or from its native member (the table's kinds).
inline void desc_field_set(float& out, float v) { out = v; }
inline void desc_field_set(uint32_t& out, uint32_t v) { out = v; }
inline void desc_field_set(float (&out)[3], tc::vec3 v) {
    out[0] = v.x;
    out[1] = v.y;
    out[2] = v.z;
}
inline void desc_field_get(float& out, float v) { out = v; }
inline void desc_field_get(uint32_t& out, uint32_t v) { out = v; }
inline void desc_field_get(tc::vec3& out, const float (&v)[3]) { out = tc::vec3{v[0], v[1], v[2]}; }
inline bool desc_field_finite(float v) { return std::isfinite(v); }
inline bool desc_field_finite(uint32_t) { return true; }
inline bool desc_field_finite(const float (&v)[3]) {
    return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

extern "C" {

TC_API void tc_cloth_desc_init(tc_cloth_desc* out, uint32_t struct_size) {
    tc_cloth_desc full{};
    full.struct_size = sizeof(tc_cloth_desc);
    tc_cloth_desc& d = full;
    const tc::SolverParams sp;  // the defaults are the native ones
    const tc::CutParams cp;
#define TC_DEFAULT(kind, field, native, rule, says) desc_field_set(d.field, native);
    TC_CLOTH_DESC_FIELDS(TC_DEFAULT)
#undef TC_DEFAULT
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
#define TC_FINITE(kind, field, native, rule, says) \
    if (!desc_field_finite(d.field)) return error(TC_ERROR_NON_FINITE, "tc_cloth_desc." #field " is a NaN or infinite");
    TC_CLOTH_DESC_FIELDS(TC_FINITE)
#undef TC_FINITE
#define TC_RULE(kind, field, native, rule, says) \
    if (!(rule)) return bad(#field, says);
    TC_CLOTH_DESC_FIELDS(TC_RULE)
#undef TC_RULE
#define TC_CONVERT(kind, field, native, rule, says) desc_field_get(native, d.field);
    TC_CLOTH_DESC_FIELDS(TC_CONVERT)
#undef TC_CONVERT
    return TC_OK;
}

}  // namespace tc::api
