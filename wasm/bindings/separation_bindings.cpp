// Embind: the anechoic fit and its ground-truth generator. Conversion only.
//   separate({data, rows, cols}, options, progress or null) -> {sources: {period, bandLimit, coefficients: {re, im}
//       (row-major count x (bandLimit+1)), samples: {rows, cols, data}}, weights, delays, rowMeans,
//       reconstruction, vaf, vafPerRow, cost, history: [{iteration, cost, vaf, maxDelayChange}],
//       stopReason, restartUsed, restartCosts, vafDefinition}
//   progress({restart, iteration, cost, vaf}) is called every iteration; returning false cancels.
//   vafByLabel({data, rows, cols}, {data, rows, cols}, labels) -> Float64Array
//   syntheticMixture(options) -> {X, clean, weights, delays}
// options may omit any field (defaults of SeparationOptions / SyntheticMixtureOptions).
#include "anechoic_synthetic.hpp"
#include "convert.hpp"
#include "separation.hpp"

namespace anechoic::bindings {
namespace {

bool has(const val& options, const char* key) {
    return !options.isUndefined() && !options.isNull() && !options[key].isUndefined() && !options[key].isNull();
}

Eigen::MatrixXd matrixArgument(const val& m) {
    return matrixFromJs(m["data"], m["rows"].as<int>(), m["cols"].as<int>());
}

SeparationOptions separationOptions(const val& o) {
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
    s.threads = 1;  // the wasm build has no threads
    return s;
}

val vectorToJs(const Eigen::VectorXd& v) { return copyToTypedArray(v.data(), static_cast<std::size_t>(v.size())); }

val sourcesToJs(const SourceSignals& s) {
    const Eigen::Matrix<std::complex<double>, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c = s.coefficients;
    std::vector<double> re(static_cast<std::size_t>(c.size())), im(re.size());
    for (Eigen::Index e = 0; e < c.size(); ++e) {
        re[e] = c.data()[e].real();
        im[e] = c.data()[e].imag();
    }
    val out = val::object();
    out.set("period", s.period);
    out.set("bandLimit", s.bandLimit());
    val coefficients = val::object();
    coefficients.set("re", copyToTypedArray(re));
    coefficients.set("im", copyToTypedArray(im));
    out.set("coefficients", coefficients);
    out.set("samples", matrixToJs(s.sample(s.period)));
    return out;
}

val separateJs(const val& X, const val& options, const val& progress) {
    return guarded([&] {
        SeparationOptions o = separationOptions(options);
        if (!progress.isUndefined() && !progress.isNull())
            o.progress = [&progress](const FitProgress& p) {
                val report = val::object();
                report.set("restart", p.restart);
                report.set("iteration", p.iteration);
                report.set("cost", p.cost);
                report.set("vaf", p.vaf);
                const val answer = progress(report);
                return !(answer.isFalse());
            };
        const SeparationResult r = separate(matrixArgument(X), o);
        val out = val::object();
        out.set("sources", sourcesToJs(r.sources));
        out.set("weights", matrixToJs(r.weights));
        out.set("delays", matrixToJs(r.delays));
        out.set("rowMeans", vectorToJs(r.rowMeans));
        out.set("reconstruction", matrixToJs(r.reconstruction));
        out.set("vaf", r.vaf);
        out.set("vafPerRow", vectorToJs(r.vafPerRow));
        out.set("cost", r.cost);
        val history = val::array();
        for (const IterationRecord& h : r.history) {
            val item = val::object();
            item.set("iteration", h.iteration);
            item.set("cost", h.cost);
            item.set("vaf", h.vaf);
            item.set("maxDelayChange", h.maxDelayChange);
            history.call<void>("push", item);
        }
        out.set("history", history);
        out.set("stopReason", std::string(stopReasonName(r.stopReason)));
        out.set("restartUsed", r.restartUsed);
        out.set("restartCosts", copyToTypedArray(r.restartCosts));
        out.set("vafDefinition", std::string("1 - ||X - X^||^2 / ||X - row means||^2"));
        return out;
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

}  // namespace

EMSCRIPTEN_BINDINGS(separation) {
    emscripten::function("separate", &separateJs);
    emscripten::function("vafByLabel", &vafByLabelJs);
    emscripten::function("syntheticMixture", &syntheticMixtureJs);
}

}  // namespace anechoic::bindings
