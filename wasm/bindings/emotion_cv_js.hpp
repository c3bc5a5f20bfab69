// Cross-validation folds of the emotion model (EmotionCvFolds) as plain JS values and back, to the
// bit: computed in the page's pool workers (emotionCvFolds) and joined by the session worker's
// analyse (options.emotionCvFolds) or by fitEmotionModel (options.cvFolds).
//   {first, count, squaredError: {rows, cols, data}, unconvergedSolves}
#pragma once

#include "convert.hpp"
#include "emotion_model.hpp"
#include "options_from_js.hpp"

#include <vector>

namespace anechoic::bindings {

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
