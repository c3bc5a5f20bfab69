// One restart of the anechoic fit (RestartFit) as a plain JS value and back, to the bit: it is
// computed in one worker of the page's pool and joined in another (separateRestarts).
//   {restart, period, spectra: {rows, cols, re, im}, weights, delays: {rows, cols, data},
//    rowCost: Float64Array, history: [{iteration, cost, vaf, maxDelayChange, replacedSource}],
//    stop: 'converged' | 'iteration limit' | 'exact fit' | 'cancelled', plateau, budget}
#pragma once

#include "convert.hpp"
#include "options_from_js.hpp"
#include "results_to_js.hpp"
#include "separation.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace anechoic::bindings {

inline val restartFitToJs(const RestartFit& f) {
    val out = val::object();
    out.set("restart", f.restart);
    out.set("period", f.period);
    const Eigen::MatrixXd re = f.spectra.real(), im = f.spectra.imag();
    val spectra = val::object();
    spectra.set("rows", static_cast<int>(re.rows()));
    spectra.set("cols", static_cast<int>(re.cols()));
    spectra.set("re", matrixToJs(re)["data"]);
    spectra.set("im", matrixToJs(im)["data"]);
    out.set("spectra", spectra);
    out.set("weights", matrixToJs(f.weights));
    out.set("delays", matrixToJs(f.delays));
    out.set("rowCost", copyToTypedArray(f.rowCost.data(), static_cast<std::size_t>(f.rowCost.size())));
    out.set("history", historyToJs(f.history));
    out.set("stop", std::string(stopReasonName(f.stop)));
    out.set("plateau", f.plateau);
    out.set("budget", f.budget);
    return out;
}

inline StopReason stopReasonFrom(const std::string& name) {
    for (const StopReason r :
         {StopReason::Converged, StopReason::IterationLimit, StopReason::ExactFit, StopReason::Cancelled})
        if (name == stopReasonName(r)) return r;
    throw std::invalid_argument("restart fit: unknown stop reason '" + name + "'");
}

inline RestartFit restartFitFromJs(const val& js) {
    RestartFit f;
    f.restart = js["restart"].as<int>();
    f.period = js["period"].as<int>();
    const val& s = js["spectra"];
    const int rows = s["rows"].as<int>(), cols = s["cols"].as<int>();
    f.spectra.resize(rows, cols);
    f.spectra.real() = matrixFromJs(s["re"], rows, cols);
    f.spectra.imag() = matrixFromJs(s["im"], rows, cols);
    f.weights = matrixArgument(js["weights"]);
    f.delays = matrixArgument(js["delays"]);
    const std::vector<double> rowCost = toDoubles(js["rowCost"]);
    f.rowCost = Eigen::Map<const Eigen::VectorXd>(rowCost.data(), static_cast<Eigen::Index>(rowCost.size()));
    const int records = js["history"]["length"].as<int>();
    for (int t = 0; t < records; ++t) {
        const val h = js["history"][t];
        f.history.push_back({h["iteration"].as<int>(), h["cost"].as<double>(), h["vaf"].as<double>(),
                             h["maxDelayChange"].as<double>(), h["replacedSource"].as<int>()});
    }
    f.stop = stopReasonFrom(js["stop"].as<std::string>());
    f.plateau = js["plateau"].as<bool>();
    f.budget = js["budget"].as<int>();
    return f;
}

// options.restartFits (analyse): an array of restart fits, or absent.
inline std::vector<RestartFit> restartFitsFrom(const val& options) {
    std::vector<RestartFit> out;
    if (!has(options, "restartFits")) return out;
    const int count = options["restartFits"]["length"].as<int>();
    for (int r = 0; r < count; ++r) out.push_back(restartFitFromJs(options["restartFits"][r]));
    return out;
}

}  // namespace anechoic::bindings
