// Embind: joint roles, joint angles, gait cycles and the dataset X. Conversion only.
//
// Every function takes Motion handles (from parseBvh/readBvh, still owned by the caller) and
// returns plain JS values (copies), which need no deletion. Options objects may omit any field.
//   jointRoles(motion)                  -> {roles: {pelvis: {joint, index, source}, ...}, missing, message}
//   jointAngles(motion, options)        -> {columns, degrees: {rows, cols, data}, up, forward, left, ...}
//   analyseGait(motion, options)        -> gait summary (cycles, cadence, speed, usable, reason, notes)
//   buildDataset(motions, names, options) -> {X, rowMeans, rows, dofs, trials, neutralStyle}
// options: {roles: {role: jointName}, unitScale, useLoopingClips, maxDurationDeviation,
//           positionChannels: "auto" | "add" | "replace"}; buildDataset also takes
//           {dofs: "paper" | "all flexion" | "all angles" | "hip_l.flexion, ...", samples,
//            selection: "middle" | "mean" | "every" | "whole clip", labelPattern, neutralStyle,
//            roles: [per trial {role: jointName} or null], labels: [per trial {actor, style, take} or null]}.
//   viewerPositions(motion, options)    -> {positions: frames x (joints + end sites) x 3, positionsReplaceOffsets}
//   labelFromFileName(name, pattern)    -> {actor, style, take, matched}
//   parseLabels(names, rule)            -> per name {actor, style, take} or {error}; a bad rule throws
//   labelsFromFile(names, text, fileName) -> the same from a CSV/JSON label file; a bad file, or a
//                                          row naming none of the names, throws (labels.hpp)
#include "anatomy.hpp"
#include "convert.hpp"
#include "dataset.hpp"
#include "dataset_to_js.hpp"
#include "gait_cycles.hpp"
#include "joint_roles.hpp"
#include "labels.hpp"
#include "options_from_js.hpp"
#include "trial_input.hpp"

namespace anechoic::bindings {
namespace {

val vectorToJs(const Eigen::Vector3d& v) {
    val out = val::array();
    for (int k = 0; k < 3; ++k) out.call<void>("push", v[k]);
    return out;
}
val stringsToJs(const std::vector<std::string>& strings) {
    val out = val::array();
    for (const std::string& s : strings) out.call<void>("push", s);
    return out;
}

val rolesToJs(const Motion& motion, const JointRoles& roles) {
    val out = val::object(), table = val::object();
    std::vector<std::string> missing;
    for (int r = 0; r < kBodyRoleCount; ++r) {
        val entry = val::object();
        const int j = roles.joint[r];
        entry.set("joint", j >= 0 ? val(motion.joints[j].name) : val::null());
        entry.set("index", j);
        entry.set("source", std::string(roleSourceName(roles.source[r])));
        table.set(roleName(roleAt(r)), entry);
        if (j < 0) missing.push_back(roleName(roleAt(r)));
    }
    out.set("roles", table);
    out.set("missing", stringsToJs(missing));
    out.set("message", missingRolesMessage(roles, motion, requiredGaitRoles()));
    return out;
}

val gaitToJs(const GaitAnalysis& g) {
    val out = val::object(), cycles = val::array();
    for (const GaitCycle& c : g.cycles) {
        val cycle = val::object();
        cycle.set("startFrame", c.startFrame);
        cycle.set("endFrame", c.endFrame);
        cycle.set("duration", c.duration);
        cycle.set("speed", c.speed);
        cycle.set("startFoot", std::string(footName(c.startFoot)));
        cycle.set("otherContactPhase", c.otherContactPhase);
        cycle.set("kept", c.kept);
        cycle.set("rejection", c.rejection);
        cycles.call<void>("push", cycle);
    }
    out.set("method", std::string(cycleMethodName(g.method)));
    out.set("cycles", cycles);
    out.set("keptCycles", g.keptCycles);
    out.set("cycleDuration", g.cycleDuration);
    out.set("cadence", g.cadence);
    out.set("speed", g.speed);
    out.set("unitScale", g.unitScale);
    out.set("unitScaleInferred", g.unitScaleInferred);
    out.set("loopPeriod", g.loopPeriod);
    out.set("rightContacts", copyToTypedArray(g.rightContacts));
    out.set("leftContacts", copyToTypedArray(g.leftContacts));
    out.set("usable", g.usable);
    out.set("reason", g.reason);
    out.set("notes", stringsToJs(g.notes));
    return out;
}

val jointRoles(const Motion& motion) {
    return guarded([&] { return rolesToJs(motion, findJointRoles(motion)); });
}

val jointAngles(const Motion& motion, const val& options) {
    return guarded([&] {
        const JointRoles roles = rolesFrom(motion, has(options, "roles") ? options["roles"] : val::undefined());
        const SkeletonTrack track = sampleSkeleton(motion, positionChannelsFrom(options));
        const JointAngles a = computeJointAngles(motion, track, roles);
        val out = val::object(), columns = val::array(), available = val::array();
        for (int j = 0; j < kAngleJointCount; ++j) {
            for (int c = 0; c < kAngleComponentCount; ++c)
                columns.call<void>("push", std::string(angleJointName(static_cast<AngleJoint>(j))) + "." +
                                               angleComponentName(static_cast<AngleComponent>(c)));
            available.call<void>("push", static_cast<bool>(a.available[j]));
        }
        out.set("columns", columns);
        out.set("available", available);
        out.set("degrees", matrixToJs(a.degrees));
        out.set("up", vectorToJs(a.body.up));
        out.set("forward", vectorToJs(a.body.forward));
        out.set("left", vectorToJs(a.body.left));
        out.set("legLength", a.body.legLength);
        out.set("positionsReplaceOffsets", a.positionsReplaceOffsets);
        return out;
    });
}

val analyseGait(const Motion& motion, const val& options) {
    return guarded([&] {
        const JointRoles roles = rolesFrom(motion, has(options, "roles") ? options["roles"] : val::undefined());
        const SkeletonTrack track = sampleSkeleton(motion, positionChannelsFrom(options));
        return gaitToJs(analyseGait(track, roles, computeJointAngles(motion, track, roles), gaitOptionsFrom(options)));
    });
}

val labelOfFile(const std::string& fileName, const std::string& pattern) {
    return guarded([&] {
        bool matched = true;
        const TrialLabel label = labelFromFileName(fileName, pattern, &matched);
        val out = val::object();
        out.set("actor", label.actor);
        out.set("style", label.style);
        out.set("take", label.take);
        out.set("matched", matched);
        return out;
    });
}

val fileLabelsToJs(const std::vector<FileLabel>& labels) {
    val out = val::array();
    for (const FileLabel& f : labels) {
        val entry = val::object();
        if (f.ok()) {
            entry.set("actor", f.label.actor);
            entry.set("style", f.label.style);
            entry.set("take", f.label.take);
        } else {
            entry.set("error", f.error);
        }
        out.call<void>("push", entry);
    }
    return out;
}

val parseLabels(const val& names, const std::string& rule) {
    return guarded([&] { return fileLabelsToJs(labelFiles(emscripten::vecFromJSArray<std::string>(names), rule)); });
}

val labelsFromFile(const val& names, const std::string& text, const std::string& fileName) {
    return guarded([&] {
        return fileLabelsToJs(
            labelFilesFromTable(emscripten::vecFromJSArray<std::string>(names), readLabelTable(text, fileName)));
    });
}

// {positions: frames x (joints + end sites) x 3, positionsReplaceOffsets}: what the viewer draws,
// with the position-channel convention chosen as for the joint angles.
val viewerPositions(const Motion& motion, const val& options) {
    return guarded([&] {
        const SkeletonTrack track = sampleSkeleton(motion, positionChannelsFrom(options));
        val out = val::object();
        out.set("positions", copyToTypedArray(jointAndEndSitePositions(track, motion)));
        out.set("positionsReplaceOffsets", track.positionsReplaceOffsets);
        return out;
    });
}

val buildDatasetJs(const val& motions, const val& names, const val& options) {
    return guarded([&] {
        const DatasetOptions o = datasetOptionsFrom(options);
        const std::vector<TrialInput> inputs = trialInputsFrom(motions, names, options);
        const Dataset d = buildDataset(inputs, o);
        val out = datasetMatrixToJs(d);
        val trials = val::array();
        for (std::size_t t = 0; t < d.trials.size(); ++t) {
            const TrialSummary& s = d.trials[t];
            val trialJs = val::object(), label = val::object();
            label.set("actor", s.label.actor);
            label.set("style", s.label.style);
            label.set("take", s.label.take);
            trialJs.set("name", s.name);
            trialJs.set("label", label);
            trialJs.set("usable", s.usable);
            trialJs.set("reason", s.reason);
            trialJs.set("notes", stringsToJs(s.notes));
            trialJs.set("gait", gaitToJs(s.gait));
            trialJs.set("roles", rolesToJs(*inputs[t].motion, s.roles));
            trialJs.set("firstSample", s.firstSample);
            trialJs.set("sampleCount", s.sampleCount);
            trials.call<void>("push", trialJs);
        }
        out.set("trials", trials);
        return out;
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(gait) {
    emscripten::function("jointRoles", &jointRoles);
    emscripten::function("jointAngles", &jointAngles);
    emscripten::function("analyseGait", &analyseGait);
    emscripten::function("buildDataset", &buildDatasetJs);
    emscripten::function("viewerPositions", &viewerPositions);
    emscripten::function("labelFromFileName", &labelOfFile);
    emscripten::function("parseLabels", &parseLabels);
    emscripten::function("labelsFromFile", &labelsFromFile);
}

}  // namespace anechoic::bindings
