// Reading the option objects the bindings take, one way for every binding that takes them:
// a field counts when it is present and not null; anything left out keeps the core's default.
#pragma once

#include "anatomy.hpp"
#include "convert.hpp"
#include "dataset.hpp"
#include "gait_cycles.hpp"
#include "separation.hpp"

#include <stdexcept>
#include <string>

namespace anechoic::bindings {

inline bool has(const val& options, const char* key) {
    return options.typeOf().as<std::string>() == "object" && !options.isNull() && !options[key].isUndefined() &&
           !options[key].isNull();
}

// options[name], which must be there (`function` names the caller in the error).
inline val requiredField(const val& options, const char* name, const char* function) {
    const val value = options[name];
    if (value.isUndefined() || value.isNull())
        throw std::invalid_argument(std::string(function) + ": options." + name + " is required");
    return value;
}

// {data, rows, cols}
inline Eigen::MatrixXd matrixArgument(const val& m) {
    return matrixFromJs(m["data"], m["rows"].as<int>(), m["cols"].as<int>());
}

// {unitScale, useLoopingClips, maxDurationDeviation}
inline GaitOptions gaitOptionsFrom(const val& options) {
    GaitOptions g;
    if (has(options, "unitScale")) g.unitScale = options["unitScale"].as<double>();
    if (has(options, "useLoopingClips")) g.useLoopingClips = options["useLoopingClips"].as<bool>();
    if (has(options, "maxDurationDeviation")) g.maxDurationDeviation = options["maxDurationDeviation"].as<double>();
    return g;
}

// positionChannels: "auto" (default) | "add" | "replace"
inline PositionChannels positionChannelsFrom(const val& options) {
    if (!has(options, "positionChannels")) return PositionChannels::Auto;
    const std::string mode = options["positionChannels"].as<std::string>();
    if (mode == "add") return PositionChannels::AddToOffset;
    if (mode == "replace") return PositionChannels::ReplaceOffset;
    if (mode == "auto") return PositionChannels::Auto;
    throw std::invalid_argument("positionChannels must be \"auto\", \"add\" or \"replace\", got \"" + mode + "\"");
}

// {dofs, samples, selection, labelPattern, neutralStyle, positionChannels, ...gait options}
inline DatasetOptions datasetOptionsFrom(const val& options) {
    DatasetOptions d;
    if (has(options, "dofs")) d.dofs = parseDegreesOfFreedom(options["dofs"].as<std::string>());
    if (has(options, "samples")) d.samples = options["samples"].as<int>();
    if (has(options, "selection") && !cycleSelectionFromName(options["selection"].as<std::string>(), d.selection))
        throw std::invalid_argument("selection must be \"middle\", \"mean\", \"every\" or \"whole clip\", got \"" +
                                    options["selection"].as<std::string>() + "\"");
    if (has(options, "labelPattern")) d.labelPattern = options["labelPattern"].as<std::string>();
    if (has(options, "neutralStyle")) d.neutralStyle = options["neutralStyle"].as<std::string>();
    d.gait = gaitOptionsFrom(options);
    d.positionChannels = positionChannelsFrom(options);
    return d;
}

// {sources, positive, bandLimit, maxDelay, restarts, seed, tolerance, maxIterations, periodic,
//  delayCandidates, nmfIterations, searchInterval}; always one thread (the wasm build has none).
inline SeparationOptions separationOptionsFrom(const val& o) {
    SeparationOptions s;
    if (has(o, "sources")) s.sources = o["sources"].as<int>();
    if (has(o, "positive")) s.positive = o["positive"].as<bool>();
    if (has(o, "bandLimit")) s.bandLimit = o["bandLimit"].as<int>();
    if (has(o, "maxDelay")) s.maxDelay = o["maxDelay"].as<double>();
    if (has(o, "restarts")) s.restarts = o["restarts"].as<int>();
    if (has(o, "seed")) s.seed = static_cast<std::uint64_t>(o["seed"].as<double>());
    if (has(o, "tolerance")) s.tolerance = o["tolerance"].as<double>();
    if (has(o, "maxIterations")) s.maxIterations = o["maxIterations"].as<int>();
    if (has(o, "periodic")) s.periodic = o["periodic"].as<bool>();
    if (has(o, "delayCandidates")) s.delayCandidates = o["delayCandidates"].as<int>();
    if (has(o, "nmfIterations")) s.nmfIterations = o["nmfIterations"].as<int>();
    if (has(o, "searchInterval")) s.searchInterval = o["searchInterval"].as<int>();
    s.threads = 1;
    return s;
}

}  // namespace anechoic::bindings
