// Embind: the whole analysis (wasm/core/pipeline/analysis.hpp) in one call, for the app's worker.
// Conversion only. Motions stay owned by the caller; the result is plain JS values (copies).
//   analyse(motions, names, options, progress | null) -> AnalysisResult (anechoic.d.ts)
//   keepDataset(motions, names, options) -> KeptDataset (the caller deletes it): the dataset analyse
//     builds, kept in the wasm heap; kept.dataset() is analyse's result.dataset, and analyse with
//     options.keptDataset (of these motions, names and options) uses it instead of building it again;
//     kept.emotionTrials(options) is the emotion model's input of analyse's fit of it (restartFits), for
//     its cross-validation folds computed apart (emotionCvFolds) and joined by options.emotionCvFolds.
//   limits() -> {sources: {min, max}, sweepSources, samples: {min, max},
//                synthesis: {cycles: {min, max, default}, fps: {min, max, default}},
//                demo: {defaults: {seed, actors, takes, fps}, actors: {min, max}, takes: {min, max}, fps: [60, 120]}}
//   progress({stage}) at the start of each stage (and 'synthesis model' when options.synthesis),
//   and {stage: 'separation', restart, iteration, cost, vaf} after every iteration of the fit;
//   returning false from the latter cancels (the result then has cancelled = true and the best
//   model so far).
#include "analysis.hpp"
#include "convert.hpp"
#include "dataset_to_js.hpp"
#include "demo_corpus.hpp"
#include "emotion_js.hpp"
#include "model_file.hpp"
#include "options_from_js.hpp"
#include "restart_fit_js.hpp"
#include "results_to_js.hpp"
#include "synthesis.hpp"
#include "trial_input.hpp"

#include <stdexcept>

namespace anechoic::bindings {

struct KeptDataset {
    std::shared_ptr<const Dataset> dataset;
};

namespace {

AnalysisOptions optionsFrom(const val& o) {
    AnalysisOptions a;
    a.dataset = datasetOptionsFrom(o);
    a.separation = separationOptionsFrom(o);
    a.restartFits = restartFitsFrom(o);
    if (has(o, "keptDataset"))
        a.builtDataset = o["keptDataset"].as<KeptDataset*>(emscripten::allow_raw_pointers())->dataset;
    EmotionModelOptions& e = a.emotion;
    if (has(o, "gamma")) e.gamma = o["gamma"].as<double>();
    if (has(o, "actorOffsets")) e.actorOffsets = o["actorOffsets"].as<bool>();
    if (has(o, "gammaSelection"))
        e.selection = gammaSelectionNamed(o["gammaSelection"].as<std::string>(), "analyse: gammaSelection");
    e.cvFolds = emotionCvFoldsFrom(o, "emotionCvFolds");
    if (has(o, "fitEmotions")) a.fitEmotions = o["fitEmotions"].as<bool>();
    if (has(o, "maxMatrixValues")) a.maxMatrixValues = static_cast<std::size_t>(o["maxMatrixValues"].as<double>());
    return a;
}

val datasetToJs(const Dataset& d) {
    val out = datasetMatrixToJs(d);
    val trials = val::array();
    for (const TrialSummary& t : d.trials) {
        val js = val::object(), label = val::object(), gait = val::object(), cycles = val::array();
        label.set("actor", t.label.actor);
        label.set("style", t.label.style);
        label.set("take", t.label.take);
        for (const GaitCycle& c : t.gait.cycles) {
            val cycle = val::object();
            cycle.set("startFrame", c.startFrame);
            cycle.set("endFrame", c.endFrame);
            cycle.set("duration", c.duration);
            cycle.set("kept", c.kept);
            cycles.call<void>("push", cycle);
        }
        gait.set("method", std::string(cycleMethodName(t.gait.method)));
        gait.set("cycles", cycles);
        gait.set("keptCycles", t.gait.keptCycles);
        gait.set("cycleDuration", t.gait.cycleDuration);
        gait.set("cadence", t.gait.cadence);
        gait.set("speed", t.gait.speed);
        js.set("name", t.name);
        js.set("label", label);
        js.set("usable", t.usable);
        js.set("reason", t.reason);
        js.set("notes", stringsToJs(t.notes));
        js.set("gait", gait);
        js.set("firstSample", t.firstSample);
        js.set("sampleCount", t.sampleCount);
        trials.call<void>("push", js);
    }
    out.set("trials", trials);
    return out;
}

val emotionToJs(const AnalysisResult& r) {
    val delays = val::object();
    delays.set("styles", styleDelaysToJs(r.delays.styles));
    delays.set("medianRatio", r.delays.medianRatio);
    delays.set("styleIndependent", r.delays.styleIndependent);
    delays.set("summary", r.delays.summary);
    std::vector<double> gram;  // per style, neutral first: the augmented matrices (emotion_bindings.cpp)
    for (const std::vector<Eigen::MatrixXd>& set : r.styleGram)
        for (const Eigen::MatrixXd& G : set)
            gram.insert(gram.end(), G.data(), G.data() + G.size());  // symmetric: order-free
    val out = val::object();
    out.set("model", emotionModelToJs(r.emotion.model));
    out.set("path", emotionPathToJs(r.emotion.path));
    out.set("crossValidated", r.emotion.crossValidated);
    out.set("features", emotionFeaturesToJs(r.features, r.dofNames()));
    out.set("description", stringsToJs(r.featureDescription));
    out.set("warnings", stringsToJs(r.emotionWarnings));
    out.set("delays", delays);
    out.set("gram", copyToTypedArray(gram));
    return out;
}

val analyseJs(const val& motions, const val& names, const val& options, const val& progress) {
    return guarded([&] {
        AnalysisOptions o = optionsFrom(options);
        const bool report = !progress.isUndefined() && !progress.isNull();
        if (report) {
            o.stage = [&progress](AnalysisStage stage) {
                val p = val::object();
                p.set("stage", std::string(analysisStageName(stage)));
                progress(p);
            };
            o.separation.progress = [&progress](const FitProgress& f) {
                val p = val::object();
                p.set("stage", std::string("separation"));
                p.set("restart", f.restart);
                p.set("iteration", f.iteration);
                p.set("cost", f.cost);
                p.set("vaf", f.vaf);
                return !progress(p).isFalse();
            };
        }
        const std::vector<TrialInput> inputs = trialInputsFrom(motions, names, options);
        const AnalysisResult r = analyse(inputs, o);
        val out = val::object();
        out.set("dataset", datasetToJs(r.dataset));
        out.set("separation", separationResultToJs(r.separation));
        out.set("cancelled", r.cancelled);
        out.set("vafDefinition", std::string("1 - ||X - X^||^2 / ||X - row means||^2"));
        if (r.cancelled) return out;
        val pca = val::object();
        pca.set("vaf", r.pcaVaf);
        pca.set("components", static_cast<int>(r.pca.weights.cols()));
        pca.set("singularValues", vectorToJs(r.pca.singularValues));
        pca.set("vafPerDof", copyToTypedArray(r.pcaVafPerDof));
        pca.set("vafPerTrial", copyToTypedArray(r.pcaVafPerTrial));
        out.set("pca", pca);
        out.set("vafPerDof", copyToTypedArray(r.vafPerDof));
        out.set("vafPerTrial", copyToTypedArray(r.vafPerTrial));
        val trials = val::object();
        trials.set("weights", matrixToJs(r.emotionTrials.weights));
        trials.set("delays", matrixToJs(r.sampleDelays));
        trials.set("styles", stringsToJs(r.emotionTrials.styles));
        trials.set("folds", stringsToJs(r.emotionTrials.folds));
        trials.set("neutral", r.emotionTrials.neutral);
        out.set("emotionTrials", trials);
        out.set("emotionFitted", r.emotionFitted);
        out.set("emotionReason", r.emotionReason);
        if (r.emotionFitted) out.set("emotion", emotionToJs(r));
        // The synthesis model (anechoic-lab-model JSON) for the sliders, or why there is none.
        if (has(options, "synthesis") && options["synthesis"].as<bool>()) {
            if (report) {
                val p = val::object();
                p.set("stage", std::string("synthesis model"));
                progress(p);
            }
            try {
                out.set("synthesisModel", synthesisModelToJson(buildSynthesisModel(r, inputs)));
            } catch (const std::exception& error) {
                out.set("synthesisReason", std::string(error.what()));
            }
        }
        return out;
    });
}

KeptDataset keepDataset(const val& motions, const val& names, const val& options) {
    return guarded([&] {
        const std::vector<TrialInput> inputs = trialInputsFrom(motions, names, options);
        return KeptDataset{std::make_shared<const Dataset>(buildDataset(inputs, datasetOptionsFrom(options)))};
    });
}

val keptDatasetToJs(const KeptDataset& kept) {
    return guarded([&] { return datasetToJs(*kept.dataset); });
}

// The emotion model's input of analyse's fit of the kept dataset with these options (restartFits:
// the pool's starts), as fitEmotionModel and emotionCvFolds take it, with why it cannot be fitted.
val keptEmotionTrialsToJs(const KeptDataset& kept, const val& options) {
    return guarded([&] {
        const AnalysisOptions o = optionsFrom(options);
        const FitEmotionTrials e =
            emotionTrialsOf(*kept.dataset, separationOf(*kept.dataset, o), o.emotion.actorOffsets);
        val trials = emotionTrialsToJs(e.trials);
        trials.set("actorOffsets", o.emotion.actorOffsets);
        trials.set("gamma", o.emotion.gamma);
        val out = val::object();
        out.set("trials", trials);
        out.set("reason", e.blocker);
        return out;
    });
}

val range(int min, int max) {
    val r = val::object();
    r.set("min", min);
    r.set("max", max);
    return r;
}

val rangeWithDefault(double min, double max, double fallback) {
    val r = range(min, max);
    r.set("default", fallback);
    return r;
}

// The core's option ranges (separationLimits, datasetLimits, synthesisLimits, demoCorpusLimits) and
// the demo corpus's default options: the page's inputs and its demo take theirs from here.
val limitsJs() {
    const SeparationLimits fit = separationLimits();
    val out = val::object();
    out.set("sources", range(fit.minSources, fit.maxSources));
    out.set("sweepSources", fit.sweepSources);
    out.set("samples", range(datasetLimits().minSamples, datasetLimits().maxSamples));
    const SynthesisLimits walk = synthesisLimits();
    val synthesis = val::object();
    synthesis.set("cycles", rangeWithDefault(walk.minCycles, walk.maxCycles, walk.defaultCycles));
    synthesis.set("fps", rangeWithDefault(walk.minFps, walk.maxFps, walk.defaultFps));
    out.set("synthesis", synthesis);
    const DemoCorpusLimits corpus = demoCorpusLimits();
    const DemoCorpusOptions defaults;
    val demo = val::object(), options = val::object(), rates = val::array();
    options.set("seed", static_cast<double>(defaults.seed));
    options.set("actors", defaults.actors);
    options.set("takes", defaults.takes);
    options.set("fps", defaults.fps);
    for (int fps : corpus.fps) rates.call<void>("push", fps);
    demo.set("defaults", options);
    demo.set("actors", range(corpus.minActors, corpus.maxActors));
    demo.set("takes", range(corpus.minTakes, corpus.maxTakes));
    demo.set("fps", rates);
    out.set("demo", demo);
    return out;
}

}  // namespace

EMSCRIPTEN_BINDINGS(analysis) {
    emscripten::function("analyse", &analyseJs);
    emscripten::class_<KeptDataset>("KeptDataset")
        .function("dataset", &keptDatasetToJs)
        .function("emotionTrials", &keptEmotionTrialsToJs);
    emscripten::function("keepDataset", &keepDataset);
    emscripten::function("limits", &limitsJs);
    emscripten::constant("browserMatrixValueLimit", static_cast<double>(kBrowserMatrixValueLimit));
}

}  // namespace anechoic::bindings
