// Ground-truth comparison for the separation tests: matches estimated sources to true ones up to
// permutation, sign and circular shift, then checks the delays in the matched frame.
#pragma once

#include "anechoic_synthetic.hpp"
#include "portable_math.hpp"
#include "separation.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace anechoic::testing {

struct Recovery {
    double worstSourceCorrelation = 1;  // min over sources of the matched |correlation|
    double delayFraction = 0;           // share of (row, source) delays within 0.5 samples
    double maxDelayError = 0;           // samples, over all (row, source)
    double maxWeightError = 0;          // |a_est - sign a_true|, relative to max |a_true|
};

// Best sign * correlation of s_est(t) with s_true(t - shift) over shifts; returns (corr, shift).
inline std::pair<double, double> matchShift(const SourceSignals& truth, int jt, const SourceSignals& est, int je) {
    const int K = std::min(truth.bandLimit(), est.bandLimit());
    const double P = truth.period;
    auto correlation = [&](double c) {
        double dot = 0, et = 0, ee = 0;
        for (int k = 1; k <= truth.bandLimit(); ++k) et += std::norm(truth.coefficients(jt, k));
        for (int k = 1; k <= est.bandLimit(); ++k) ee += std::norm(est.coefficients(je, k));
        for (int k = 1; k <= K; ++k)
            dot += (std::conj(est.coefficients(je, k)) * truth.coefficients(jt, k) *
                    std::polar(1.0, -2 * portable::kPi * k * c / P))
                       .real();
        return dot / std::sqrt(et * ee);
    };
    double best = 0, bestShift = 0;
    for (int g = 0; g < 20 * truth.period; ++g) {
        const double c = g / 20.0;
        const double r = correlation(c);
        if (std::abs(r) > std::abs(best)) {
            best = r;
            bestShift = c;
        }
    }
    // Golden-section polish of the shift.
    double lo = bestShift - 0.05, hi = bestShift + 0.05;
    const double sign = best < 0 ? -1 : 1;
    for (int it = 0; it < 60; ++it) {
        const double m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
        if (sign * correlation(m1) > sign * correlation(m2))
            hi = m2;
        else
            lo = m1;
    }
    bestShift = 0.5 * (lo + hi);
    return {correlation(bestShift), bestShift};
}

inline double circularDifference(double a, double b, double period) {
    double d = std::fmod(a - b, period);
    if (d > period / 2) d -= period;
    if (d < -period / 2) d += period;
    return d;
}

inline Recovery compare(const SyntheticMixture& truth, const SeparationResult& fit) {
    const int n = truth.sources.count();
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    Recovery best;
    best.worstSourceCorrelation = -1;
    do {
        double worst = 1;
        for (int j = 0; j < n; ++j)
            worst = std::min(worst, std::abs(matchShift(truth.sources, j, fit.sources, perm[j]).first));
        if (worst <= best.worstSourceCorrelation) continue;
        Recovery r;
        r.worstSourceCorrelation = worst;
        int within = 0;
        const double scale = truth.weights.cwiseAbs().maxCoeff();
        for (int j = 0; j < n; ++j) {
            const auto [corr, shift] = matchShift(truth.sources, j, fit.sources, perm[j]);
            const double sign = corr < 0 ? -1 : 1;
            for (Eigen::Index i = 0; i < truth.weights.rows(); ++i) {
                // s_est(t) = sign s_true(t - shift): tau_est = tau_true - shift, a_est = sign a_true.
                const double error = std::abs(
                    circularDifference(fit.delays(i, perm[j]) + shift, truth.delays(i, j), truth.sources.period));
                r.maxDelayError = std::max(r.maxDelayError, error);
                within += error <= 0.5;
                r.maxWeightError =
                    std::max(r.maxWeightError, std::abs(fit.weights(i, perm[j]) - sign * truth.weights(i, j)) / scale);
            }
        }
        r.delayFraction = static_cast<double>(within) / static_cast<double>(truth.weights.size());
        best = r;
    } while (std::next_permutation(perm.begin(), perm.end()));
    return best;
}

// The ground truth of the recovery tests: 60 rows x 100 samples, 3 sources of 6 harmonics,
// delays within +-15 samples, noise relative to the data RMS.
inline SyntheticMixtureOptions groundTruth(bool positive, double noise, std::uint64_t seed) {
    SyntheticMixtureOptions o;
    o.rows = 60;
    o.samples = 100;
    o.sources = 3;
    o.harmonics = 6;
    o.positive = positive;
    o.noise = noise;
    o.maxDelay = 15;
    o.seed = seed;
    return o;
}

// The blind fit of that data: n = 3, band limit 12, a delay bound of 25 (a bound, not the truth).
inline SeparationOptions blindFit(bool positive) {
    SeparationOptions o;
    o.sources = 3;
    o.positive = positive;
    o.bandLimit = 12;
    o.maxDelay = 25;
    o.restarts = 3;
    o.maxIterations = 200;
    o.seed = 42;
    return o;
}

}  // namespace anechoic::testing
