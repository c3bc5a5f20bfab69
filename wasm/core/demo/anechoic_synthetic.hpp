// Data made exactly from the anechoic model, with known sources, weights and delays: the ground
// truth for the separation tests, the benchmarks and the JS tests of the bindings.
#pragma once

#include "separation.hpp"

#include <Eigen/Core>

#include <cstdint>

namespace anechoic {

struct SyntheticMixtureOptions {
    int rows = 100;
    int samples = 100;
    int sources = 3;
    int harmonics = 4;         // each source has harmonics 1..harmonics (smooth, periodic)
    double harmonicDecay = 1;  // |S(k)| ~ k^-decay, times a random factor in [0.5, 1.5)
    bool positive = false;     // weights in [minWeight, 1]; otherwise a random sign as well
    double minWeight = 0.2;
    double maxDelay = -1;      // delays uniform in [-maxDelay, maxDelay]; < 0: the whole cycle
    double noise = 0;          // white noise, standard deviation = noise x RMS of the clean data
    double rowMeanScale = 10;  // rows get random offsets in [-scale, scale] (the fit must remove them)
    // Every gait cycle as its own sample: rows come in groups of `cycles` consecutive rows (one
    // trial's cycles) sharing weights and delays up to a per-cycle jitter (weights times
    // 1 + u * weightJitter, delays + u * delayJitter samples, u uniform in [-1, 1]).
    int cycles = 1;
    double weightJitter = 0.05;
    double delayJitter = 0.5;
    std::uint64_t seed = 1;
};

struct SyntheticMixture {
    Eigen::MatrixXd X;      // rows x samples, with noise and row offsets
    Eigen::MatrixXd clean;  // the same without noise
    SourceSignals sources;  // unit RMS
    Eigen::MatrixXd weights, delays;
    Eigen::VectorXd rowMeans;
};

SyntheticMixture makeSyntheticMixture(const SyntheticMixtureOptions& options);

}  // namespace anechoic
