// A fitted synthesis model as a versioned JSON document, so a model can be saved, shared and
// loaded without the recordings:
//
//   {"format": "anechoic-lab-model", "version": 1, "skeleton": {...}, "styles": [...],
//    "dofs": [...], "sources": {...}, "emotion": {...}, "perStyle": [...], "preprocessing": {...}}
//
// Numbers are written with 17 significant digits, so save -> load gives identical poses.
// Full field list: docs/synthesis.md.
#pragma once

#include "synthesis.hpp"

#include <string>

namespace anechoic {

constexpr const char* kModelFormat = "anechoic-lab-model";
constexpr int kModelVersion = 1;

std::string synthesisModelToJson(const SynthesisModel& model);

// Throws InputError naming the file (line and column for malformed JSON, the field for a missing
// or wrong one); a document of another format, or of a newer version than kModelVersion, is
// refused with a message that says so.
SynthesisModel synthesisModelFromJson(const std::string& text, const std::string& fileName = "model.json");

}  // namespace anechoic
