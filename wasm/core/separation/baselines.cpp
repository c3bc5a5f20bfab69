#include "baselines.hpp"

#include "fastica.hpp"
#include "parallel_for.hpp"
#include "pca.hpp"

#include <atomic>
#include <limits>
#include <mutex>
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

namespace {
// The first n a warm start fits (from the cold n - 1 fit). From one source it lost up to 0.2 % VAF
// at n = 2 against cold restarts on demo walks (0.9895 vs 0.9916, 10 walks, positive weights): the
// 1-source fit is every row's average shape, a poor base for two.
constexpr int kWarmFrom = 3;

// PCA's VAF for n = 1..upTo from one SVD: the share of the centred energy in the first n
// singular values (equal to 1 - ||X - X^_n||^2 / ||X - row means||^2 up to rounding).
std::vector<double> pcaVafs(const Eigen::MatrixXd& X, int upTo) {
    const PcaResult p = pca(X, upTo);
    const double total = p.singularValues.squaredNorm();
    std::vector<double> out;
    double sum = 0;
    for (int k = 0; k < upTo; ++k) {
        sum += p.singularValues[k] * p.singularValues[k];
        out.push_back(total > 0 ? sum / total : 1.0);
    }
    return out;
}
}  // namespace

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

    // Progress and cancel are serialised: the callback may be called from the cells' threads.
    std::mutex lock;
    std::atomic<bool> stop{false};
    int finished = 0;
    const auto report = [&](const SweepProgress& p) {
        if (!options.progress) return;
        if (!options.progress(p)) stop = true;
    };
    const auto done = [&](std::size_t m, std::size_t c, double vaf) {
        const std::lock_guard<std::mutex> guard(lock);
        if (stop) return;  // cancelled meanwhile: the cell is not kept
        result.vaf[m][c] = vaf;
        report({options.methods[m], result.sources[c], ++finished, cells, -1, vaf});
    };

    // PCA first, every n from one SVD (it is instant and draws the linear baseline at once).
    std::vector<std::pair<std::size_t, std::size_t>> queue;  // (method, n index), n by n
    for (std::size_t m = 0; m < options.methods.size(); ++m)
        if (options.methods[m] == BaselineMethod::Pca) {
            const std::vector<double> v = pcaVafs(X, options.maxSources);
            for (std::size_t c = 0; c < count && !stop; ++c) done(m, c, v[options.minSources - 1 + c]);
        }
    // With warm starts an anechoic method's cells from n = kWarmFrom - 1 on are one chain, queued
    // at its first n; the cells below it are cold.
    const auto single = [&](std::size_t m, std::size_t c) {
        return options.methods[m] == BaselineMethod::FastIca || !options.warmStart || c == 0 ||
               result.sources[c] <= kWarmFrom - 1;
    };
    // With warm starts FastICA's cells (a fraction of a second each) come first: queued n by n
    // beside the chains, its n >= 3 waited for a chain to end (on 2 threads, the whole sweep).
    const auto fastIcaFirst = [&](std::size_t m) {
        return options.warmStart && options.methods[m] == BaselineMethod::FastIca;
    };
    for (std::size_t c = 0; c < count; ++c)
        for (std::size_t m = 0; m < options.methods.size(); ++m)
            if (fastIcaFirst(m)) queue.emplace_back(m, c);
    for (std::size_t c = 0; c < count; ++c)
        for (std::size_t m = 0; m < options.methods.size(); ++m)
            if (options.methods[m] != BaselineMethod::Pca && !fastIcaFirst(m) && single(m, c)) queue.emplace_back(m, c);

    // One anechoic cell: a cold fit, or (previous != nullptr) warm-started from n - 1's.
    const auto fitCell = [&](BaselineMethod method, int n, const SeparationResult* previous) {
        SeparationOptions fit = options.separation;
        fit.sources = n;
        fit.positive = method == BaselineMethod::AnechoicPositive;
        fit.threads = 1;
        fit.stopOnPlateau = fit.stopOnPlateau || options.stopOnPlateau;
        fit.progress = [&, method, n](const FitProgress& p) {
            const std::lock_guard<std::mutex> guard(lock);
            if (!stop) report({method, n, finished, cells, p.iteration, p.vaf});
            return !stop;
        };
        return previous ? separateFrom(X, *previous, fit) : separate(X, fit);
    };

    // The remaining cells, one per thread at a time in that order (the cells are the parallel
    // grain, each fit runs on one thread): every cell (or chain) is computed independently, so
    // the table does not depend on the thread count.
    std::atomic<std::size_t> next{0};
    parallelFor(options.separation.threads, options.separation.threads, [&](int, int, int) {
        for (std::size_t q = next++; q < queue.size() && !stop; q = next++) {
            const auto [m, c] = queue[q];
            const BaselineMethod method = options.methods[m];
            if (method == BaselineMethod::FastIca) {
                FastIcaOptions ica;
                ica.components = result.sources[c];
                ica.seed = options.fastIcaSeed;
                const double vaf = fastIca(X, ica).vaf;
                if (!stop) done(m, c, vaf);
                continue;
            }
            SeparationResult fit = fitCell(method, result.sources[c], nullptr);
            if (!stop) done(m, c, fit.vaf);
            if (!options.warmStart || result.sources[c] < kWarmFrom - 1) continue;
            for (std::size_t w = c + 1; w < count && !stop; ++w) {
                fit = fitCell(method, result.sources[w], &fit);
                if (!stop) done(m, w, fit.vaf);
            }
        }
    });
    result.cancelled = stop;
    return result;
}

}  // namespace anechoic
