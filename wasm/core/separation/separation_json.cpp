#include "separation_json.hpp"

namespace anechoic {

using json_read::FieldError;
using nlohmann::json;

namespace {
// Periods beyond this are not a gait cycle's samples (and 2 * bandLimit stays an int).
constexpr int kMaxPeriod = 1 << 20;
}  // namespace

void to_json(json& j, const SourceSignals& s) {
    j = {{"period", s.period},
         {"bandLimit", s.bandLimit()},
         {"coefficients", json_read::complexRowsJson(s.coefficients)}};
}

void from_json(const json& j, SourceSignals& s) {
    s.period = json_read::integer(json_read::field(j, "period", ""), "period", 2, kMaxPeriod);
    // Harmonics up to the Nyquist bin: 2 K <= P (files written so far hold K < P / 2).
    const int bandLimit = json_read::integer(json_read::field(j, "bandLimit", ""), "bandLimit", 0, s.period / 2);
    const json& coefficients = json_read::field(j, "coefficients", "");
    if (!coefficients.is_array() || coefficients.empty())
        throw FieldError("coefficients", "must be a non-empty array (one row per source)");
    s.coefficients = json_read::complexRows(coefficients, "coefficients", coefficients.size(), bandLimit + 1);
}

}  // namespace anechoic
