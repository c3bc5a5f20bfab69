// Embind: the anechoic fit and its ground-truth generator. Conversion only.
//   separate({data, rows, cols}, options, progress or null) -> {sources: {period, bandLimit, coefficients: per
//       source [re0, im0, re1, im1, ...] (as in the model file), samples: {rows, cols, data}}, weights, delays,
//       rowMeans, reconstruction, vaf, vafPerRow, cost, history: [{iteration, cost, vaf, maxDelayChange}], stopReason,
//       restartUsed, restartCosts, vafDefinition}
//   progress({restart, iteration, cost, vaf}) is called every iteration; returning false cancels.
//   separateRestart(X, options, restart, progress or null) -> one restart of separate() (restart_fit_js.hpp),
//       for the page's pool; analyse(..., {restartFits: [restart 0, 1, ...]}) joins them (separateRestarts).
//   vafByLabel({data, rows, cols}, {data, rows, cols}, labels) -> Float64Array
//   syntheticMixture(options) -> {X, clean, weights, delays}
//   baselineSweep(X, {minSources, maxSources, methods: ["pca", "fastica", "anechoic", "anechoic-positive"],
//       fastIcaSeed, warmStart (default true: each anechoic method one chain n -> n + 1), stopOnPlateau,
//       ...separation options}, progress or null) -> {sources: Int32Array, methods: string[],
//       vaf: Float64Array[] (per method, per n; NaN = not run), cancelled}
//       progress({method, sources, cell, cells, iteration, vaf}); returning false cancels.
//   crossValidateSources(X, trialOfRow, {folds, minSources, maxSources, foldSeed, ...separation options},
//       progress or null) -> {sources: Int32Array, trainingVaf, heldOutVaf: Float64Array, foldOfTrial, cancelled}
// options may omit any field (defaults of SeparationOptions / SyntheticMixtureOptions).
#include "anechoic_synthetic.hpp"
#include "baselines.hpp"
#include "convert.hpp"
#include "cross_validation.hpp"
#include "options_from_js.hpp"
#include "restart_fit_js.hpp"
#include "results_to_js.hpp"
#include "separation.hpp"

namespace anechoic::bindings {
namespace {

// progress({restart, iteration, cost, vaf}) after every iteration; false cancels.
void reportTo(SeparationOptions& o, const val& progress) {
    if (progress.isUndefined() || progress.isNull()) return;
    o.progress = [&progress](const FitProgress& p) {
        val report = val::object();
        report.set("restart", p.restart);
        report.set("iteration", p.iteration);
        report.set("cost", p.cost);
        report.set("vaf", p.vaf);
        const val answer = progress(report);
        return !(answer.isFalse());
    };
}

val separateJs(const val& X, const val& options, const val& progress) {
    return guarded([&] {
        SeparationOptions o = separationOptionsFrom(options);
        reportTo(o, progress);
        return separationResultToJs(separate(matrixArgument(X), o));
    });
}

val separateRestartJs(const val& X, const val& options, int restart, const val& progress) {
    return guarded([&] {
        SeparationOptions o = separationOptionsFrom(options);
        reportTo(o, progress);
        return restartFitToJs(separateRestart(matrixArgument(X), o, restart));
    });
}

val vafByLabelJs(const val& X, const val& Xhat, const val& labels) {
    return guarded([&] {
        const std::vector<double> raw = toDoubles(labels);
        std::vector<int> ints(raw.begin(), raw.end());
        return copyToTypedArray(vafByLabel(matrixArgument(X), matrixArgument(Xhat), ints));
    });
}

val syntheticMixtureJs(const val& o) {
    return guarded([&] {
        SyntheticMixtureOptions s;
        if (has(o, "rows")) s.rows = o["rows"].as<int>();
        if (has(o, "samples")) s.samples = o["samples"].as<int>();
        if (has(o, "sources")) s.sources = o["sources"].as<int>();
        if (has(o, "harmonics")) s.harmonics = o["harmonics"].as<int>();
        if (has(o, "positive")) s.positive = o["positive"].as<bool>();
        if (has(o, "maxDelay")) s.maxDelay = o["maxDelay"].as<double>();
        if (has(o, "noise")) s.noise = o["noise"].as<double>();
        if (has(o, "seed")) s.seed = static_cast<std::uint64_t>(o["seed"].as<double>());
        const SyntheticMixture m = makeSyntheticMixture(s);
        val out = val::object();
        out.set("X", matrixToJs(m.X));
        out.set("clean", matrixToJs(m.clean));
        out.set("weights", matrixToJs(m.weights));
        out.set("delays", matrixToJs(m.delays));
        return out;
    });
}

val intsToJs(const std::vector<int>& v) {
    val out = val::global("Int32Array").new_(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out.set(i, v[i]);
    return out;
}

bool methodFromName(const std::string& name, BaselineMethod& method) {
    for (BaselineMethod m :
         {BaselineMethod::Pca, BaselineMethod::FastIca, BaselineMethod::Anechoic, BaselineMethod::AnechoicPositive})
        if (name == baselineMethodName(m)) {
            method = m;
            return true;
        }
    return false;
}

val baselineSweepJs(const val& X, const val& options, const val& progress) {
    return guarded([&] {
        SweepOptions o;
        o.separation = separationOptionsFrom(options);
        if (has(options, "minSources")) o.minSources = options["minSources"].as<int>();
        if (has(options, "maxSources")) o.maxSources = options["maxSources"].as<int>();
        if (has(options, "warmStart")) o.warmStart = options["warmStart"].as<bool>();
        if (has(options, "stopOnPlateau")) o.stopOnPlateau = options["stopOnPlateau"].as<bool>();
        if (has(options, "fastIcaSeed"))
            o.fastIcaSeed = static_cast<std::uint64_t>(options["fastIcaSeed"].as<double>());
        if (has(options, "methods")) {
            o.methods.clear();
            const int count = options["methods"]["length"].as<int>();
            for (int m = 0; m < count; ++m) {
                const std::string name = options["methods"][m].as<std::string>();
                BaselineMethod method;
                if (!methodFromName(name, method))
                    throw std::invalid_argument("baselineSweep: unknown method \"" + name +
                                                "\" (pca, fastica, anechoic, anechoic-positive)");
                o.methods.push_back(method);
            }
        }
        if (!progress.isUndefined() && !progress.isNull())
            o.progress = [&progress](const SweepProgress& p) {
                val report = val::object();
                report.set("method", std::string(baselineMethodName(p.method)));
                report.set("sources", p.sources);
                report.set("cell", p.cell);
                report.set("cells", p.cells);
                report.set("iteration", p.iteration);
                report.set("vaf", p.vaf);
                return !progress(report).isFalse();
            };
        const SweepResult r = baselineSweep(matrixArgument(X), o);
        val out = val::object();
        out.set("sources", intsToJs(r.sources));
        val methods = val::array(), vaf = val::array();
        for (std::size_t m = 0; m < r.methods.size(); ++m) {
            methods.call<void>("push", std::string(baselineMethodName(r.methods[m])));
            vaf.call<void>("push", copyToTypedArray(r.vaf[m]));
        }
        out.set("methods", methods);
        out.set("vaf", vaf);
        out.set("cancelled", r.cancelled);
        return out;
    });
}

val crossValidateSourcesJs(const val& X, const val& trialOfRow, const val& options, const val& progress) {
    return guarded([&] {
        CrossValidationOptions o;
        o.separation = separationOptionsFrom(options);
        if (has(options, "folds")) o.folds = options["folds"].as<int>();
        if (has(options, "minSources")) o.minSources = options["minSources"].as<int>();
        if (has(options, "maxSources")) o.maxSources = options["maxSources"].as<int>();
        if (has(options, "foldSeed")) o.seed = static_cast<std::uint64_t>(options["foldSeed"].as<double>());
        if (!progress.isUndefined() && !progress.isNull())
            o.progress = [&progress](const CrossValidationProgress& p) {
                val report = val::object();
                report.set("sources", p.sources);
                report.set("fold", p.fold);
                report.set("step", p.step);
                report.set("steps", p.steps);
                return !progress(report).isFalse();
            };
        const std::vector<double> raw = toDoubles(trialOfRow);
        const CrossValidationResult r =
            crossValidateSources(matrixArgument(X), std::vector<int>(raw.begin(), raw.end()), o);
        val out = val::object();
        out.set("sources", intsToJs(r.sources));
        out.set("trainingVaf", copyToTypedArray(r.trainingVaf));
        out.set("heldOutVaf", copyToTypedArray(r.heldOutVaf));
        out.set("foldOfTrial", intsToJs(r.foldOfTrial));
        out.set("cancelled", r.cancelled);
        return out;
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(separation) {
    emscripten::function("baselineSweep", &baselineSweepJs);
    emscripten::function("crossValidateSources", &crossValidateSourcesJs);
    emscripten::function("separate", &separateJs);
    emscripten::function("separateRestart", &separateRestartJs);
    emscripten::function("vafByLabel", &vafByLabelJs);
    emscripten::function("syntheticMixture", &syntheticMixtureJs);
}

}  // namespace anechoic::bindings
