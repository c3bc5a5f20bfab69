#include "baselines.hpp"

#include "fastica.hpp"
#include "pca.hpp"

#include <limits>
#include <stdexcept>

namespace anechoic {

const char* baselineMethodName(BaselineMethod method) {
    switch (method) {
        case BaselineMethod::Pca:
            return "pca";
        case BaselineMethod::FastIca:
            return "fastica";
        case BaselineMethod::Anechoic:
            return "anechoic";
        case BaselineMethod::AnechoicPositive:
            return "anechoic-positive";
    }
    return "unknown";
}

SweepResult baselineSweep(const Eigen::MatrixXd& X, const SweepOptions& options) {
    if (options.minSources < 1 || options.maxSources < options.minSources)
        throw std::invalid_argument("baselineSweep: need 1 <= minSources <= maxSources, got " +
                                    std::to_string(options.minSources) + ".." + std::to_string(options.maxSources));
    if (options.methods.empty()) throw std::invalid_argument("baselineSweep: no methods");
    SweepResult result;
    result.methods = options.methods;
    for (int n = options.minSources; n <= options.maxSources; ++n) result.sources.push_back(n);
    const std::size_t count = result.sources.size();
    result.vaf.assign(options.methods.size(), std::vector<double>(count, std::numeric_limits<double>::quiet_NaN()));
    const int cells = static_cast<int>(options.methods.size() * count);
    int cell = 0;
    for (std::size_t m = 0; m < options.methods.size() && !result.cancelled; ++m)
        for (std::size_t c = 0; c < count && !result.cancelled; ++c) {
            const BaselineMethod method = options.methods[m];
            const int n = result.sources[c];
            double vaf = 0;
            if (method == BaselineMethod::Pca) {
                vaf = pca(X, n).vaf;
            } else if (method == BaselineMethod::FastIca) {
                FastIcaOptions ica;
                ica.components = n;
                ica.seed = options.fastIcaSeed;
                vaf = fastIca(X, ica).vaf;
            } else {
                SeparationOptions fit = options.separation;
                fit.sources = n;
                fit.positive = method == BaselineMethod::AnechoicPositive;
                bool stop = false;
                if (options.progress)
                    fit.progress = [&](const FitProgress& p) {
                        stop = !options.progress({method, n, cell, cells, p.iteration, p.vaf});
                        return !stop;
                    };
                const SeparationResult r = separate(X, fit);
                if (stop) {
                    result.cancelled = true;
                    break;
                }
                vaf = r.vaf;
            }
            result.vaf[m][c] = vaf;
            ++cell;
            if (options.progress && !options.progress({method, n, cell, cells, -1, vaf})) result.cancelled = true;
        }
    return result;
}

}  // namespace anechoic
