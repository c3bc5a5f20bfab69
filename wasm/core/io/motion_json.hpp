// JSON of a skeleton's parts (motion.hpp), as the model file holds them:
//   Joint   {"name": "Hips", "parent": -1, "offset": [x, y, z], "channels": ["Xposition", ...]}
//   EndSite {"parent": 4, "offset": [x, y, z]}
// from_json checks types and sizes only (FieldError, json_read.hpp): whether a parent names an
// earlier joint, and each joint's firstChannel, depend on the whole skeleton (skeletonFromJson).
#pragma once

#include "json_read.hpp"
#include "motion.hpp"

namespace anechoic {

void to_json(nlohmann::json& j, const Joint& joint);
void from_json(const nlohmann::json& j, Joint& joint);
void to_json(nlohmann::json& j, const EndSite& site);
void from_json(const nlohmann::json& j, EndSite& site);

// Joints and end sites (arrays of the above) as a Motion without frames: parents must name
// earlier joints (end sites: any joint), channels are numbered in joint order.
Motion skeletonFromJson(const nlohmann::json& joints, const nlohmann::json& endSites);

}  // namespace anechoic
