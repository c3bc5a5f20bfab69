// Conversion of the per-trial parts of JS options (edited joint roles and labels), shared by
// the gait and analysis bindings.
#pragma once

#include "convert.hpp"
#include "dataset.hpp"
#include "joint_roles.hpp"

namespace anechoic::bindings {

// Roles found automatically, then the user's edits {role: jointName | null} on top.
inline JointRoles rolesFrom(const Motion& motion, const val& edits) {
    JointRoles roles = findJointRoles(motion);
    if (edits.isUndefined() || edits.isNull()) return roles;
    const val keys = val::global("Object").call<val>("keys", edits);
    for (int i = 0; i < keys["length"].as<int>(); ++i) {
        const std::string key = keys[i].as<std::string>();
        BodyRole role;
        if (!roleFromName(key, role)) throw std::invalid_argument("unknown role \"" + key + "\"");
        assignRole(roles, motion, role, edits[key].isNull() ? std::string() : edits[key].as<std::string>());
    }
    return roles;
}

// {actor, style, take}: missing fields are empty.
inline TrialLabel labelFrom(const val& label) {
    const auto text = [&](const char* key) {
        return label[key].isUndefined() || label[key].isNull() ? std::string() : label[key].as<std::string>();
    };
    return TrialLabel{text("actor"), text("style"), text("take")};
}

// motions[i] (Motion handles, owned by the caller) named names[i], with options.roles[i] and
// options.labels[i] applied when given.
inline std::vector<TrialInput> trialInputsFrom(const val& motions, const val& names, const val& options) {
    const int count = motions["length"].as<int>();
    if (names["length"].as<int>() != count) throw std::invalid_argument("one name per motion is needed");
    const bool isObject = options.typeOf().as<std::string>() == "object" && !options.isNull();
    const val roles = isObject ? options["roles"] : val::undefined();
    const val labels = isObject ? options["labels"] : val::undefined();
    const auto entry = [](const val& list, int i) {
        return list.isUndefined() || list.isNull() ? val::undefined() : list[i];
    };
    std::vector<TrialInput> inputs;
    for (int i = 0; i < count; ++i) {
        TrialInput input;
        input.name = names[i].as<std::string>();
        input.motion = motions[i].as<Motion*>(emscripten::allow_raw_pointers());
        const val edits = entry(roles, i);
        if (!edits.isUndefined() && !edits.isNull()) input.roles = rolesFrom(*input.motion, edits);
        const val label = entry(labels, i);
        if (!label.isUndefined() && !label.isNull()) input.label = labelFrom(label);
        inputs.push_back(input);
    }
    return inputs;
}

}  // namespace anechoic::bindings
