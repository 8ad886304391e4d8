// api_desc.h - tc_cloth_desc to native parameters, with every range checked.
#pragma once

#include "api_guard.h"

namespace tc::api {
tc_status params_from_desc(const tc_cloth_desc* desc_or_null, SolverParams& sp, CutParams& cp);
}
