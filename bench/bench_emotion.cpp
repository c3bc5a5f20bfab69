// Emotion model fit with leave-one-trial-out cross-validation at the paper's scale: 195 trials
// (13 actors x 5 styles x 3 repetitions), 10 DoFs x 3 sources = 30 features, the default path of
// 40 gammas (195 x 40 fold fits per feature plus the full path). Trials are made from a known
// model (sparse C, actor offsets, noise). Pooled (closed form) and with actor offsets
// (coordinate descent) side by side; the median of repeated fits. Prints JSON lines.
//   ./build/native/bench_emotion [repeats]
#include "emotion_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

using namespace anechoic;

namespace {

struct Draws {  // reproducible draws from raw 64-bit values
    std::mt19937_64 engine{2007};
    double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
    double normal() { return std::sqrt(-2 * std::log(1 - uniform())) * std::cos(6.283185307179586 * uniform()); }
};

EmotionTrials paperScaleTrials() {
    const std::vector<std::string> styles = {"neutral", "happy", "angry", "sad", "fear"};
    const int actors = 13, repetitions = 3, D = 10, n = 3, P = D * n;
    Draws draws;
    Eigen::VectorXd a0(P);
    for (int p = 0; p < P; ++p) a0[p] = 0.5 + 1.5 * draws.uniform();
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(P, 4);
    for (int p = 0; p < P; ++p)
        for (int k = 0; k < 4; ++k)
            if (draws.uniform() < 0.25) C(p, k) = (draws.uniform() < 0.5 ? -0.6 : 0.6);
    Eigen::MatrixXd offsets(P, actors);
    for (int g = 0; g < actors; ++g)
        for (int p = 0; p < P; ++p) offsets(p, g) = 0.3 * draws.normal();
    EmotionTrials t;
    t.dofs = D;
    t.sources = n;
    t.neutral = "neutral";
    t.weights.resize(actors * static_cast<int>(styles.size()) * repetitions, P);
    int r = 0;
    for (int g = 0; g < actors; ++g)
        for (int s = 0; s < static_cast<int>(styles.size()); ++s)
            for (int i = 0; i < repetitions; ++i, ++r) {
                for (int p = 0; p < P; ++p)
                    t.weights(r, p) = a0[p] + (s > 0 ? C(p, s - 1) : 0.0) + offsets(p, g) + 0.1 * draws.normal();
                t.styles.push_back(styles[s]);
                t.actors.push_back("actor" + std::to_string(g));
            }
    return t;
}

}  // namespace

int main(int argc, char** argv) {
    const int repeats = argc > 1 ? std::max(1, std::atoi(argv[1])) : 5;
    const EmotionTrials trials = paperScaleTrials();
    for (const bool actorOffsets : {false, true}) {
        EmotionModelOptions options;
        options.actorOffsets = actorOffsets;
        std::vector<double> ms;
        EmotionFit fit;
        for (int i = 0; i < repeats; ++i) {
            const auto start = std::chrono::steady_clock::now();
            fit = fitEmotionModel(trials, options);
            ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        }
        std::sort(ms.begin(), ms.end());
        const int L = static_cast<int>(fit.path.gammas.size());
        std::printf(
            "{\"bench\":\"emotion_cv\",\"model\":\"%s\",\"solver\":\"%s\",\"trials\":%d,\"features\":%d,\"styles\":%d,"
            "\"actors\":%d,\"path_length\":%d,\"fold_fits\":%d,\"repeats\":%d,\"ms_median\":%.2f,\"ms_min\":%.2f,"
            "\"ms_max\":%.2f,\"selected_gamma_over_max\":%.4f,\"non_zero\":%d,\"cv_unconverged\":%d}\n",
            actorOffsets ? "actor offsets" : "pooled", emotionSolverName(fit.solver.solver),
            static_cast<int>(trials.weights.rows()), static_cast<int>(trials.weights.cols()),
            static_cast<int>(fit.model.styles.size()) + 1, actorOffsets ? static_cast<int>(fit.model.actors.size()) : 0,
            L, L * static_cast<int>(trials.weights.rows()), repeats, ms[ms.size() / 2], ms.front(), ms.back(),
            fit.model.gamma / fit.path.gammaMax, fit.model.nonZeroCount(), fit.path.cvUnconvergedSolves);
    }
    return 0;
}
