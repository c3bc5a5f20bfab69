// analyze --validate: the leave-one-actor-out validation (pipeline/validation.hpp) as text and as
// the "validation" member of the --json document (docs/cli.md).
#pragma once

#include "json_writer.hpp"
#include "validation.hpp"

namespace anechoic::cli {

void writeValidation(JsonWriter& json, const ActorValidation& v, double seconds);
void printValidation(const ActorValidation& v, double seconds);

}  // namespace anechoic::cli
