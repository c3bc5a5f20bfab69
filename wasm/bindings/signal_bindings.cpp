// Embind: signal and linear-algebra utilities of the core (KissFFT and Eigen). Plain values only.
#include "convert.hpp"
#include "fourier.hpp"
#include "pca.hpp"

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
        out.set("singularValues", copyToTypedArray(result.singularValues.data(), static_cast<std::size_t>(result.singularValues.size())));
        out.set("weights", matrixToJs(result.weights));
        out.set("sources", matrixToJs(result.sources));
        return out;
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(signal) {
    emscripten::function("circularDelay", &delay);
    emscripten::function("pca", &principalComponents);
}

}  // namespace anechoic::bindings
