// Embind: the emotion model (Eq. 8-9), its readable features and the delay statistics.
// Plain JS values in and out (copies); nothing to delete.
//   emotionCvFoldCount(options), emotionCvFolds(options, first, count): the cross-validation in pieces
//   for the page's worker pool, joined by fitEmotionModel({..., cvFolds}) or analyse({emotionCvFolds}).
#include "convert.hpp"
#include "emotion_cv_js.hpp"
#include "emotion_model.hpp"
#include "results_to_js.hpp"

#include <stdexcept>

namespace anechoic::bindings {
namespace {

val field(const val& object, const char* name, const char* function) {
    const val value = object[name];
    if (value.isUndefined() || value.isNull())
        throw std::invalid_argument(std::string(function) + ": options." + name + " is required");
    return value;
}
std::vector<std::string> strings(const val& array) { return emscripten::vecFromJSArray<std::string>(array); }
Eigen::VectorXd vectorFromJs(const val& array) {
    const std::vector<double> values = toDoubles(array);
    return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

EmotionModel modelFromJs(const val& js) {
    const char* function = "emotionFeatures";
    EmotionModel m;
    m.neutral = field(js, "neutral", function).as<std::string>();
    m.styles = strings(field(js, "styles", function));
    m.dofs = field(js, "dofs", function).as<int>();
    m.sources = field(js, "sources", function).as<int>();
    m.gamma = field(js, "gamma", function).as<double>();
    m.neutralWeights = vectorFromJs(field(js, "neutralWeights", function));
    const val effects = field(js, "styleEffects", function);
    m.styleEffects = matrixFromJs(field(effects, "data", function), field(effects, "rows", function).as<int>(),
                                  field(effects, "cols", function).as<int>());
    if (m.styleEffects.rows() != m.neutralWeights.size() ||
        m.styleEffects.cols() != static_cast<Eigen::Index>(m.styles.size()) ||
        m.neutralWeights.size() != static_cast<Eigen::Index>(m.dofs) * m.sources)
        throw std::invalid_argument(
            "emotionFeatures: the model's neutralWeights, styleEffects, styles, dofs and sources disagree in size");
    return m;
}

// options: {weights, trials, dofs, sources, styles, neutral, actors?, folds?} (`function` names the caller in errors)
EmotionTrials trialsFrom(const val& options, const char* function) {
    EmotionTrials trials;
    trials.dofs = field(options, "dofs", function).as<int>();
    trials.sources = field(options, "sources", function).as<int>();
    trials.weights = matrixFromJs(field(options, "weights", function), field(options, "trials", function).as<int>(),
                                  trials.dofs * trials.sources);
    trials.styles = strings(field(options, "styles", function));
    trials.neutral = field(options, "neutral", function).as<std::string>();
    if (!options["actors"].isUndefined()) trials.actors = strings(options["actors"]);
    if (!options["folds"].isUndefined()) trials.folds = strings(options["folds"]);
    return trials;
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
    if (!options["selection"].isUndefined()) {
        const std::string selection = options["selection"].as<std::string>();
        if (selection == "minimum")
            o.selection = GammaSelection::MinimumError;
        else if (selection == "oneStandardError")
            o.selection = GammaSelection::OneStandardError;
        else
            throw std::invalid_argument(std::string(function) +
                                        ": selection must be 'minimum' or 'oneStandardError', got '" + selection + "'");
    }
    o.cvFolds = emotionCvFoldsFrom(options, "cvFolds");
    return o;
}

// options: trialsFrom's and modelOptionsFrom's fields in one object.
val fitEmotion(const val& options) {
    return guarded([&] {
        const char* function = "fitEmotionModel";
        const EmotionTrials trials = trialsFrom(options, function);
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
        const std::vector<std::string> dofNames = strings(field(options, "dofNames", "emotionFeatures"));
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
        const int trials = field(options, "trials", function).as<int>();
        const int featureCount = field(options, "features", function).as<int>();
        const Eigen::MatrixXd d = matrixFromJs(field(options, "delays", function), trials, featureCount);
        Eigen::MatrixXd weights;
        if (!options["weights"].isUndefined()) weights = matrixFromJs(options["weights"], trials, featureCount);
        const double fraction = options["weightFraction"].isUndefined() ? 0.1 : options["weightFraction"].as<double>();
        const DelayStatistics s = delayStatistics(d, field(options, "period", function).as<double>(),
                                                  strings(field(options, "styles", function)),
                                                  field(options, "neutral", function).as<std::string>(),
                                                  field(options, "sources", function).as<int>(), weights, fraction);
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
        return emotionCvFoldCount(trialsFrom(options, "emotionCvFoldCount"),
                                  modelOptionsFrom(options, "emotionCvFoldCount"));
    });
}

// (options as fitEmotionModel's, first, count) -> folds first..first + count - 1 (emotion_cv_js.hpp).
val cvFolds(const val& options, int first, int count) {
    return guarded([&] {
        return emotionCvFoldsToJs(emotionCvFolds(trialsFrom(options, "emotionCvFolds"),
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
