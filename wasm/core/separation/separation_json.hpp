// JSON of the separation's results, one form for every writer (model file, CLI, bindings):
//   SourceSignals {"period": P, "bandLimit": K, "coefficients": [[re_0, im_0, ..., re_K, im_K], ...]}
// (one row per source: S_j(k), k = 0..K, interleaved). from_json checks types, ranges and sizes
// and throws json_read::FieldError with the path inside the object ("coefficients[1] has ...").
#pragma once

#include "json_read.hpp"
#include "separation.hpp"

namespace anechoic {

void to_json(nlohmann::json& j, const SourceSignals& sources);
void from_json(const nlohmann::json& j, SourceSignals& sources);

}  // namespace anechoic
