// The emotion model's JS values, one way for every binding that takes or gives them:
//   trials (EmotionTrials): {weights: row-major trials x (dofs * sources), trials, dofs, sources,
//     styles, neutral, actors?, folds?}, read by fitEmotionModel and emotionCvFolds, given by
//     KeptDataset.emotionTrials;
//   the γ selection by name: 'minimum' | 'oneStandardError';
//   cross-validation folds (EmotionCvFolds), to the bit: computed in the page's pool workers
//     (emotionCvFolds) and joined by the session worker's analyse (options.emotionCvFolds) or by
//     fitEmotionModel (options.cvFolds): {first, count, squaredError: {rows, cols, data}, unconvergedSolves}.
#pragma once

#include "convert.hpp"
#include "emotion_model.hpp"
#include "options_from_js.hpp"
#include "results_to_js.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace anechoic::bindings {

inline EmotionTrials emotionTrialsFromJs(const val& options, const char* function) {
    const auto strings = [](const val& array) { return emscripten::vecFromJSArray<std::string>(array); };
    EmotionTrials trials;
    trials.dofs = requiredField(options, "dofs", function).as<int>();
    trials.sources = requiredField(options, "sources", function).as<int>();
    trials.weights = matrixFromJs(requiredField(options, "weights", function),
                                  requiredField(options, "trials", function).as<int>(), trials.dofs * trials.sources);
    trials.styles = strings(requiredField(options, "styles", function));
    trials.neutral = requiredField(options, "neutral", function).as<std::string>();
    if (!options["actors"].isUndefined()) trials.actors = strings(options["actors"]);
    if (!options["folds"].isUndefined()) trials.folds = strings(options["folds"]);
    return trials;
}

inline val emotionTrialsToJs(const EmotionTrials& trials) {
    val out = val::object();
    out.set("weights", matrixToJs(trials.weights)["data"]);
    out.set("trials", static_cast<int>(trials.weights.rows()));
    out.set("dofs", trials.dofs);
    out.set("sources", trials.sources);
    out.set("styles", stringsToJs(trials.styles));
    out.set("neutral", trials.neutral);
    if (!trials.actors.empty()) out.set("actors", stringsToJs(trials.actors));
    out.set("folds", stringsToJs(trials.folds));
    return out;
}

// `what` names the option in the error ("analyse: gammaSelection").
inline GammaSelection gammaSelectionNamed(const std::string& name, const std::string& what) {
    if (name == "minimum") return GammaSelection::MinimumError;
    if (name == "oneStandardError") return GammaSelection::OneStandardError;
    throw std::invalid_argument(what + " must be 'minimum' or 'oneStandardError', got '" + name + "'");
}

inline val emotionCvFoldsToJs(const EmotionCvFolds& f) {
    val out = val::object();
    out.set("first", f.first);
    out.set("count", f.count);
    out.set("squaredError", matrixToJs(f.squaredError));
    out.set("unconvergedSolves", f.unconvergedSolves);
    return out;
}

// The array `options[key]` of folds computed apart; empty when absent.
inline std::vector<EmotionCvFolds> emotionCvFoldsFrom(const val& options, const char* key) {
    std::vector<EmotionCvFolds> out;
    if (!has(options, key)) return out;
    const val parts = options[key];
    const int count = parts["length"].as<int>();
    for (int i = 0; i < count; ++i) {
        const val p = parts[i];
        EmotionCvFolds f;
        f.first = p["first"].as<int>();
        f.count = p["count"].as<int>();
        f.squaredError = matrixArgument(p["squaredError"]);
        f.unconvergedSolves = p["unconvergedSolves"].as<int>();
        out.push_back(std::move(f));
    }
    return out;
}

}  // namespace anechoic::bindings
