// Problem set-up: the mean-removed rows as band-limited spectra, the twiddle tables and the
// integer delay grid the searches visit.
#include "detail/problem.hpp"

#include <algorithm>
#include <cmath>

namespace anechoic::detail {

Problem makeProblem(const Eigen::MatrixXd& centred, int bandLimit, const SeparationOptions& options) {
    Problem p;
    p.rows = static_cast<int>(centred.rows());
    p.period = static_cast<int>(centred.cols());
    p.bins = bandLimit;
    p.sources = options.sources;
    p.positive = options.positive;
    p.bounded = options.maxDelay >= 0 && options.maxDelay < p.period / 2.0;
    p.bound = p.bounded ? options.maxDelay : p.period / 2.0;
    p.threads = std::max(1, options.threads);
    p.candidates = std::max(1, options.delayCandidates);
    const int P = p.period, K = p.bins;
    p.unitCos.resize(P);
    p.unitSin.resize(P);
    for (int m = 0; m < P; ++m) {
        p.unitCos[m] = portable::portableCos(2.0 * kPi * m / P);
        p.unitSin[m] = portable::portableSin(2.0 * kPi * m / P);
    }
    p.omega.resize(K);
    for (int k = 1; k <= K; ++k) p.omega[k - 1] = 2.0 * kPi * k / P;
    p.spectra.assign(static_cast<std::size_t>(p.rows) * K, cd(0, 0));
    p.energy.resize(p.rows);
    const double scale = std::sqrt(2.0 / P);
    for (int i = 0; i < p.rows; ++i) {
        double e = 0;
        for (int t = 0; t < P; ++t) e += centred(i, t) * centred(i, t);
        p.energy[i] = e;
        for (int k = 1; k <= K; ++k) {
            double re = 0, im = 0;
            for (int t = 0; t < P; ++t) {
                const int m = static_cast<int>((static_cast<long long>(k) * t) % P);
                re += centred(i, t) * p.unitCos[m];
                im -= centred(i, t) * p.unitSin[m];
            }
            p.spectra[static_cast<std::size_t>(i) * K + k - 1] = cd(scale * re, scale * im);
        }
        p.totalVariance += e;
    }
    const int reach = static_cast<int>(std::floor(p.bound));
    if (p.bounded) {
        for (int d = -reach; d <= reach; ++d) p.grid.push_back(d);
    } else {
        for (int d = -((P - 1) / 2); d <= P / 2; ++d) p.grid.push_back(d);
    }
    p.cycleCos.resize(static_cast<std::size_t>(K) * P);
    p.cycleSin.resize(p.cycleCos.size());
    for (int k = 1; k <= K; ++k)
        for (int d = 0; d < P; ++d) {
            const int m = static_cast<int>((static_cast<long long>(k) * d) % P);
            p.cycleCos[(k - 1) * P + d] = p.unitCos[m];
            p.cycleSin[(k - 1) * P + d] = p.unitSin[m];
        }
    const int G = static_cast<int>(p.grid.size());
    p.gridCos.resize(static_cast<std::size_t>(K) * G);
    p.gridSin.resize(p.gridCos.size());
    for (int k = 1; k <= K; ++k)
        for (int g = 0; g < G; ++g) {
            const int m = wrapIndex(static_cast<long long>(k) * p.grid[g], P);
            p.gridCos[(k - 1) * G + g] = p.unitCos[m];
            p.gridSin[(k - 1) * G + g] = p.unitSin[m];
        }
    return p;
}

void delaySources(const Problem& p, const cd* S, const double* tau, int count, cd* out) {
    for (int j = 0; j < count; ++j) {
        const cd step = delayPhasor(p, tau[j]);
        cd phasor = step;
        for (int k = 0; k < p.bins; ++k) {
            out[j * p.bins + k] = mul(phasor, S[j * p.bins + k]);
            phasor = mul(phasor, step);
        }
    }
}

}  // namespace anechoic::detail
