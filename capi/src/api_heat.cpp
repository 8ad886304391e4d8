// api_heat.cpp - heat sources and the temperature field.
#include <cmath>
#include <vector>

#include "api_guard.h"

using namespace tc::api;
using tc::vec3;

extern "C" {

TC_API tc_status tc_cloth_set_heat_sources(tc_cloth* cloth, const float* sources, uint32_t count) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        if (count > tc::kMaxHeatSources)
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_cloth_set_heat_sources: at most 64 heat sources");
        if (count) TC_REQUIRE_PTR(sources);
        std::vector<tc::HeatSource> s(count);
        for (uint32_t i = 0; i < count; ++i) {
            const float* q = sources + 5 * i;
            if (!finite3(q) || !std::isfinite(q[3]) || !std::isfinite(q[4]))
                return error(TC_ERROR_NON_FINITE,
                             "tc_cloth_set_heat_sources: source " + std::to_string(i) + " is not finite");
            if (!(q[3] > 0))
                return error(TC_ERROR_INVALID_ARGUMENT,
                             "tc_cloth_set_heat_sources: source " + std::to_string(i) + " needs a radius > 0");
            s[i] = tc::HeatSource{vec3{q[0], q[1], q[2]}, q[3], q[4]};
        }
        co->impl->set_heat_sources(s);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_set_temperatures(tc_cloth* cloth, const float* temperatures, uint32_t count) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(temperatures);
        const uint32_t n = co->impl->vertex_count();
        if (count != n)
            return error(TC_ERROR_INVALID_ARGUMENT, "tc_cloth_set_temperatures: count " + std::to_string(count) +
                                                        " is not the cloth's " + std::to_string(n) + " vertices");
        for (uint32_t i = 0; i < n; ++i)
            if (!std::isfinite(temperatures[i]))
                return error(TC_ERROR_NON_FINITE,
                             "tc_cloth_set_temperatures: temperature " + std::to_string(i) + " is not finite");
        co->impl->set_temperatures(temperatures);
        return TC_OK;
    });
}

TC_API tc_status tc_cloth_read_temperatures(const tc_cloth* cloth, float* out, uint32_t capacity_vertices) {
    return guarded(__func__, [&]() -> tc_status {
        TC_REQUIRE_CLOTH(cloth, co);
        TC_REQUIRE_PTR(out);
        if (tc_status s = check_capacity(capacity_vertices, co->impl->vertex_count(), current_function(), "vertices"))
            return s;
        co->impl->read_temperatures(out);
        return TC_OK;
    });
}

}  // extern "C"
