// Embind: the emotion model (Eq. 8-9), its readable features and the delay statistics.
// Plain JS values in and out (copies); nothing to delete.
//   emotionCvFoldCount(options), emotionCvFolds(options, first, count): the cross-validation in pieces
//   for the page's worker pool, joined by fitEmotionModel({..., cvFolds}) or analyse({emotionCvFolds}).
#include "convert.hpp"
#include "emotion_js.hpp"
#include "emotion_model.hpp"
#include "results_to_js.hpp"

#include <stdexcept>

namespace anechoic::bindings {
namespace {

std::vector<std::string> strings(const val& array) { return emscripten::vecFromJSArray<std::string>(array); }
Eigen::VectorXd vectorFromJs(const val& array) {
    const std::vector<double> values = toDoubles(array);
    return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

EmotionModel modelFromJs(const val& js) {
    const char* function = "emotionFeatures";
    EmotionModel m;
    m.neutral = requiredField(js, "neutral", function).as<std::string>();
    m.styles = strings(requiredField(js, "styles", function));
    m.dofs = requiredField(js, "dofs", function).as<int>();
    m.sources = requiredField(js, "sources", function).as<int>();
    m.gamma = requiredField(js, "gamma", function).as<double>();
    m.neutralWeights = vectorFromJs(requiredField(js, "neutralWeights", function));
    const val effects = requiredField(js, "styleEffects", function);
    m.styleEffects =
        matrixFromJs(requiredField(effects, "data", function), requiredField(effects, "rows", function).as<int>(),
                     requiredField(effects, "cols", function).as<int>());
    if (m.styleEffects.rows() != m.neutralWeights.size() ||
        m.styleEffects.cols() != static_cast<Eigen::Index>(m.styles.size()) ||
        m.neutralWeights.size() != static_cast<Eigen::Index>(m.dofs) * m.sources)
        throw std::invalid_argument(
            "emotionFeatures: the model's neutralWeights, styleEffects, styles, dofs and sources disagree in size");
    return m;
}

// options: {actorOffsets?, gamma?, selection?: 'minimum' | 'oneStandardError', pathLength?, pathMinRatio?,
// tolerance?, maxSweeps?, cvFolds?: folds computed apart (emotionCvFolds)}
EmotionModelOptions modelOptionsFrom(const val& options, const char* function) {
    EmotionModelOptions o;
    if (!options["gamma"].isUndefined()) o.gamma = options["gamma"].as<double>();
    if (!options["actorOffsets"].isUndefined()) o.actorOffsets = options["actorOffsets"].as<bool>();
    if (!options["pathLength"].isUndefined()) o.pathLength = options["pathLength"].as<int>();
    if (!options["pathMinRatio"].isUndefined()) o.pathMinRatio = options["pathMinRatio"].as<double>();
    if (!options["tolerance"].isUndefined()) o.tolerance = options["tolerance"].as<double>();
    if (!options["maxSweeps"].isUndefined()) o.maxSweeps = options["maxSweeps"].as<int>();
    if (!options["selection"].isUndefined())
        o.selection =
            gammaSelectionNamed(options["selection"].as<std::string>(), std::string(function) + ": selection");
    o.cvFolds = emotionCvFoldsFrom(options, "cvFolds");
    return o;
}

// options: emotionTrialsFromJs's and modelOptionsFrom's fields in one object.
val fitEmotion(const val& options) {
    return guarded([&] {
        const char* function = "fitEmotionModel";
        const EmotionTrials trials = emotionTrialsFromJs(options, function);
        const EmotionModelOptions o = modelOptionsFrom(options, function);
        const EmotionFit fit = fitEmotionModel(trials, o);

        val solver = val::object();
        solver.set("solver", std::string(emotionSolverName(fit.solver.solver)));
        solver.set("converged", fit.solver.converged);
        solver.set("maxSweeps", fit.solver.maxSweeps);
        solver.set("maxKktViolation", fit.solver.maxKktViolation);
        solver.set("stopReason", fit.solver.stopReason);

        val out = val::object();
        out.set("model", emotionModelToJs(fit.model));
        out.set("path", emotionPathToJs(fit.path));
        out.set("crossValidated", fit.crossValidated);
        out.set("solver", solver);
        return out;
    });
}

// Gram matrices from JS, row-major blocks: one set for every style (dofs x n x n values), or one
// set per style, neutral first (styles+1 sets of dofs x n x n, or of dofs x (n+1) x (n+1): the
// augmented form analyse() returns). The three sizes never coincide.
std::vector<std::vector<Eigen::MatrixXd>> gramFromJs(const val& gramJs, const EmotionModel& model) {
    const std::size_t styles = model.styles.size() + 1, dofs = static_cast<std::size_t>(model.dofs),
                      n = static_cast<std::size_t>(model.sources);
    if (gramJs.isUndefined() || gramJs.isNull()) return std::vector<std::vector<Eigen::MatrixXd>>(styles);
    const std::vector<double> values = toDoubles(gramJs);
    std::size_t sets = 0, size = 0;
    if (values.size() == dofs * n * n) sets = 1, size = n;
    if (values.size() == styles * dofs * n * n) sets = styles, size = n;
    if (values.size() == styles * dofs * (n + 1) * (n + 1)) sets = styles, size = n + 1;
    if (sets == 0)
        throw std::invalid_argument(
            "emotionFeatures: gram needs dofs x sources x sources = " + std::to_string(dofs * n * n) +
            " values (or that per style, neutral first), got " + std::to_string(values.size()));
    std::vector<std::vector<Eigen::MatrixXd>> out(sets);
    const double* at = values.data();
    for (std::vector<Eigen::MatrixXd>& set : out)
        for (std::size_t d = 0; d < dofs; ++d, at += size * size)
            set.push_back(Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
                at, static_cast<Eigen::Index>(size), static_cast<Eigen::Index>(size)));
    if (sets == 1) out.resize(styles, out[0]);
    return out;
}

// (model as returned by fitEmotionModel, {dofNames, gram?: see gramFromJs})
// -> {styles: [{style, dofs: [...]}], description: string[]}
val features(const val& modelJs, const val& options) {
    return guarded([&] {
        const EmotionModel model = modelFromJs(modelJs);
        const std::vector<std::string> dofNames = strings(requiredField(options, "dofNames", "emotionFeatures"));
        const std::vector<std::vector<Eigen::MatrixXd>> gram = gramFromJs(options["gram"], model);
        const std::vector<StyleFeatures> result = emotionFeatures(model, dofNames, gram);
        val out = val::object();
        out.set("styles", emotionFeaturesToJs(result, dofNames));
        out.set("description", stringsToJs(describeEmotionFeatures(result, dofNames)));
        return out;
    });
}

// options: {delays, trials, features, period, styles, neutral, sources, weights?, weightFraction?}
val delays(const val& options) {
    return guarded([&] {
        const char* function = "emotionDelayStatistics";
        const int trials = requiredField(options, "trials", function).as<int>();
        const int featureCount = requiredField(options, "features", function).as<int>();
        const Eigen::MatrixXd d = matrixFromJs(requiredField(options, "delays", function), trials, featureCount);
        Eigen::MatrixXd weights;
        if (!options["weights"].isUndefined()) weights = matrixFromJs(options["weights"], trials, featureCount);
        const double fraction = options["weightFraction"].isUndefined() ? 0.1 : options["weightFraction"].as<double>();
        const DelayStatistics s =
            delayStatistics(d, requiredField(options, "period", function).as<double>(),
                            strings(requiredField(options, "styles", function)),
                            requiredField(options, "neutral", function).as<std::string>(),
                            requiredField(options, "sources", function).as<int>(), weights, fraction);
        val out = val::object();
        out.set("period", s.period);
        out.set("styles", styleDelaysToJs(s.styles));
        out.set("betweenStyleSpread", vectorToJs(s.betweenStyleSpread));
        out.set("withinStyleSpread", vectorToJs(s.withinStyleSpread));
        out.set("ratio", vectorToJs(s.ratio));
        out.set("summarised", boolsToJs(s.summarised));
        out.set("medianRatio", s.medianRatio);
        out.set("fractionAtMostOne", s.fractionAtMostOne);
        out.set("largestBetweenSpread", s.largestBetweenSpread);
        out.set("styleIndependent", s.styleIndependent);
        out.set("summary", s.summary);
        return out;
    });
}

// (options as fitEmotionModel's) -> the number of cross-validation folds.
int cvFoldCount(const val& options) {
    return guarded([&] {
        return emotionCvFoldCount(emotionTrialsFromJs(options, "emotionCvFoldCount"),
                                  modelOptionsFrom(options, "emotionCvFoldCount"));
    });
}

// (options as fitEmotionModel's, first, count) -> folds first..first + count - 1 (emotion_js.hpp).
val cvFolds(const val& options, int first, int count) {
    return guarded([&] {
        return emotionCvFoldsToJs(emotionCvFolds(emotionTrialsFromJs(options, "emotionCvFolds"),
                                                 modelOptionsFrom(options, "emotionCvFolds"), first, count));
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(emotion) {
    emscripten::function("emotionCvFoldCount", &cvFoldCount);
    emscripten::function("emotionCvFolds", &cvFolds);
    emscripten::function("fitEmotionModel", &fitEmotion);
    emscripten::function("emotionFeatures", &features);
    emscripten::function("emotionDelayStatistics", &delays);
}

}  // namespace anechoic::bindings
