// Embind: signal and linear-algebra utilities of the core (KissFFT and Eigen). Plain values only.
#include "convert.hpp"
#include "fastica.hpp"
#include "fourier.hpp"
#include "options_from_js.hpp"
#include "pca.hpp"

#include <cstdint>

namespace anechoic::bindings {
namespace {

val delay(const val& signal, double delaySamples) {
    return guarded([&] { return copyToTypedArray(circularDelay(toDoubles(signal), delaySamples)); });
}

// X given row-major as {data, rows, cols}; returns {vaf, singularValues, weights, sources}.
val principalComponents(const val& data, int rows, int cols, int components) {
    return guarded([&] {
        const PcaResult result = pca(matrixFromJs(data, rows, cols), components);
        val out = val::object();
        out.set("vaf", result.vaf);
        out.set("singularValues",
                copyToTypedArray(result.singularValues.data(), static_cast<std::size_t>(result.singularValues.size())));
        out.set("weights", matrixToJs(result.weights));
        out.set("sources", matrixToJs(result.sources));
        return out;
    });
}

// X as {data, rows, cols}; PCA with unit-RMS sources (the scale in the weights), as the other methods' sources.
val unitRmsPrincipalComponents(const val& X, int components) {
    return guarded([&] {
        PcaResult result = pca(matrixArgument(X), components);
        scaleSourcesToUnitRms(result);
        val out = val::object();
        out.set("vaf", result.vaf);
        out.set("weights", matrixToJs(result.weights));
        out.set("sources", matrixToJs(result.sources));
        return out;
    });
}

// 1 - ||X - X^||^2 / ||X - row means of X||^2 of two {data, rows, cols} matrices of one shape.
double varianceAccountedForJs(const val& X, const val& Xhat) {
    return guarded([&] { return varianceAccountedFor(matrixArgument(X), matrixArgument(Xhat)); });
}

// X as {data, rows, cols}; options {components, seed, maxIterations, tolerance} (any may be omitted);
// returns {vaf, sources (n x N, unit variance), weights (M x n), unmixing, rowMeans, iterations, converged}.
val independentComponents(const val& X, const val& options) {
    return guarded([&] {
        FastIcaOptions o;
        if (has(options, "components")) o.components = options["components"].as<int>();
        if (has(options, "seed")) o.seed = static_cast<std::uint64_t>(options["seed"].as<double>());
        if (has(options, "maxIterations")) o.maxIterations = options["maxIterations"].as<int>();
        if (has(options, "tolerance")) o.tolerance = options["tolerance"].as<double>();
        const FastIcaResult result = fastIca(matrixArgument(X), o);
        val out = val::object();
        out.set("vaf", result.vaf);
        out.set("sources", matrixToJs(result.sources));
        out.set("weights", matrixToJs(result.weights));
        out.set("unmixing", matrixToJs(result.unmixing));
        out.set("rowMeans", copyToTypedArray(result.rowMeans.data(), static_cast<std::size_t>(result.rowMeans.size())));
        out.set("iterations", result.iterations);
        out.set("converged", result.converged);
        return out;
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(signal) {
    emscripten::function("circularDelay", &delay);
    emscripten::function("pca", &principalComponents);
    emscripten::function("pcaUnitRms", &unitRmsPrincipalComponents);
    emscripten::function("varianceAccountedFor", &varianceAccountedForJs);
    emscripten::function("fastIca", &independentComponents);
}

}  // namespace anechoic::bindings
