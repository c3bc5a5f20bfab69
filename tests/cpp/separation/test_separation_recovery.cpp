// Blind recovery of the anechoic model from data made exactly from it, the criterion:
// VAF, sources matched up to permutation, sign and shift (worst correlation), and the share of
// delays within 0.5 samples, for positive and signed (least-squares) weights at 0%, 1% and 5%
// noise, and for the whole-cycle layout (every gait cycle its own row). Run the binary to print
// the recovery table quoted in docs/separation.md:  ./build/native/test_separation_recovery
#include "anechoic_synthetic.hpp"
#include "separation.hpp"
#include "separation_recovery.hpp"

#include <gtest/gtest.h>

#include <cstdio>

using namespace anechoic;
using anechoic::testing::blindFit;
using anechoic::testing::compare;
using anechoic::testing::groundTruth;

namespace {

struct Row {
    double vaf, ceiling, correlation, delays;
    bool meets;  // the criterion (VAF >= .99 or the noise ceiling - .001 at 5%, corr >= .99, delays >= 95%)
};

// VAF of the noise-free truth on the noisy data: what a perfect recovery explains.
double noiseCeiling(const SyntheticMixture& m) {
    return 1 - (m.X - m.clean).squaredNorm() / (m.X.colwise() - m.X.rowwise().mean()).squaredNorm();
}

Row recover(const SyntheticMixtureOptions& data, bool positive, const char* layout, int restarts = 3) {
    const SyntheticMixture m = makeSyntheticMixture(data);
    SeparationOptions options = blindFit(positive);
    options.restarts = restarts;
    const SeparationResult fit = separate(m.X, options);
    const auto r = compare(m, fit);
    Row row{fit.vaf, noiseCeiling(m), r.worstSourceCorrelation, r.delayFraction, false};
    const double vafNeeded = data.noise > 0.02 ? row.ceiling - 1e-3 : 0.99;
    row.meets = row.vaf >= vafNeeded && row.correlation >= 0.99 && row.delays >= 0.95;
    std::printf(
        "[table] %-11s %-8s %2d restarts  noise %3.0f%%  seed %d  VAF %.5f (truth %.5f)  source corr %.5f  delays "
        "within 0.5: %5.1f%%  %s (restart %d kept)\n",
        layout, positive ? "positive" : "signed", restarts, 100 * data.noise, static_cast<int>(data.seed), row.vaf,
        row.ceiling, row.correlation, 100 * row.delays, row.meets ? "meets" : "MISSES", fit.restartUsed);
    std::fflush(stdout);
    return row;
}
}  // namespace

// Positive weights (the paper's preferred variant): every seed meets the criterion at every noise
// level; without noise the fit is exact.
TEST(SeparationRecovery, PositiveWeightsAtZeroOneAndFivePercentNoise) {
    for (double noise : {0.0, 0.01, 0.05})
        for (std::uint64_t seed : {1, 2, 3}) {
            const Row row = recover(groundTruth(true, noise, seed), true, "one cycle");
            EXPECT_TRUE(row.meets) << "noise " << noise << " seed " << seed;
            if (noise == 0) {
                EXPECT_GT(row.vaf, 1 - 1e-9) << "seed " << seed;
            }
        }
}

// Signed weights: the landscape holds local minima where the fitted sources are mixtures of the
// true ones (with a sign and a delay free, one near-sinusoidal source fits any row's
// fundamental), and only about 1 blind start in 10 lands in the right basin; the lowest cost
// tells it apart (VAF .98 against the truth's). With 32 restarts every seed meets the criterion
// at every noise level, and without noise the fit is exact (docs/separation.md also has seeds
// 4-7, which were not used to design the engine: 10 of 12 meet it).
TEST(SeparationRecovery, SignedWeightsAtZeroOneAndFivePercentNoise) {
    for (double noise : {0.0, 0.01, 0.05})
        for (std::uint64_t seed : {1, 2, 3}) {
            const Row row = recover(groundTruth(false, noise, seed), false, "one cycle", 32);
            EXPECT_TRUE(row.meets) << "noise " << noise << " seed " << seed;
            if (noise == 0) {
                EXPECT_GT(row.vaf, 1 - 1e-9) << "seed " << seed;
            }
        }
}

// Every cycle its own sample: 60 trials x 4 cycles = 240 rows, each trial's cycles sharing its
// weights and delays up to a 5% weight and 0.5-sample delay jitter.
TEST(SeparationRecovery, EveryCycleAsItsOwnRow) {
    for (bool positive : {true, false}) {
        SyntheticMixtureOptions data = groundTruth(positive, 0.01, 1);
        data.rows = 240;
        data.cycles = 4;
        const Row row = recover(data, positive, "every cycle");
        if (positive) {
            EXPECT_TRUE(row.meets);
        }
        EXPECT_GE(row.vaf, 0.97);
    }
}
