// analyze --validate: the leave-one-actor-out validation (pipeline/validation.hpp) as text and as
// the "validation" member of the --json document (docs/cli.md).
#pragma once

#include "report_json.hpp"
#include "validation.hpp"

namespace anechoic::cli {

Json validationJson(const ActorValidation& v, double seconds);
void printValidation(const ActorValidation& v, double seconds);

}  // namespace anechoic::cli
