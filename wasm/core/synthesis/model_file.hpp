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

#include <nlohmann/json_fwd.hpp>

#include <string>

namespace anechoic {

constexpr const char* kModelFormat = "anechoic-lab-model";
constexpr int kModelVersion = 1;

std::string synthesisModelToJson(const SynthesisModel& model);

// Throws InputError naming the file (line and column for malformed JSON, the field for a missing
// or wrong one); a document of another format, or of a newer version than kModelVersion, is
// refused with a message that says so.
SynthesisModel synthesisModelFromJson(const std::string& text, const std::string& fileName = "model.json");

// The JSON of the model's parts (nlohmann, found by ADL), as the document above holds them. The
// readers throw json_read::FieldError (io/json_read.hpp) with paths inside the value; the
// SynthesisModel reader also checks every style's table sizes against the model, but not the
// Synthesizer's own checks (joint indices, channel layout), which synthesisModelFromJson adds.
// A StyleTables object carries no "style" name: the model writes it beside the tables.
void to_json(nlohmann::json& j, const FootPoint& point);
void from_json(const nlohmann::json& j, FootPoint& point);
void to_json(nlohmann::json& j, const GroundContact& ground);
void from_json(const nlohmann::json& j, GroundContact& ground);
void to_json(nlohmann::json& j, const SynthesisDof& dof);
void from_json(const nlohmann::json& j, SynthesisDof& dof);
void to_json(nlohmann::json& j, const StyleTables& tables);
void from_json(const nlohmann::json& j, StyleTables& tables);
void to_json(nlohmann::json& j, const FullBodySummary& summary);
void from_json(const nlohmann::json& j, FullBodySummary& summary);
void to_json(nlohmann::json& j, const SynthesisModel& model);  // without "format" and "version"
void from_json(const nlohmann::json& j, SynthesisModel& model);

}  // namespace anechoic
