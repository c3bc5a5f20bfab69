// The emotion model (Eq. 8-9) on trials made exactly from the model: known a_0, sparse C with
// both signs, noise, unbalanced style counts, optionally actor offsets.
#include "emotion_model.hpp"
#include "lasso.hpp"

#include "refusal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace anechoic;

namespace {

struct Draws {  // reproducible draws from raw 64-bit values
    std::mt19937_64 engine;
    explicit Draws(std::uint64_t seed) : engine(seed) {}
    double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
    double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
    double normal() { return std::sqrt(-2 * std::log(1 - uniform())) * std::cos(6.283185307179586 * uniform()); }
};

const std::vector<std::string> kStyles = {"angry", "happy", "sad", "fear"};

struct GroundTruth {
    EmotionTrials trials;
    Eigen::VectorXd a0;
    Eigen::MatrixXd C;        // features x styles (kStyles order)
    Eigen::MatrixXd offsets;  // features x actors
};

const std::vector<int> kUnbalanced = {12, 7, 15, 4, 9};  // neutral, angry, happy, sad, fear

// 10 DoFs x 3 sources, trials per style as `counts` (neutral first); about a quarter of C
// non-zero with |C| in [0.4, 0.9]; actors (when > 0) take the trials of each style in turn.
GroundTruth makeGroundTruth(double noise, std::uint64_t seed, int actors = 0,
                            const std::vector<int>& counts = kUnbalanced) {
    Draws draws(seed);
    GroundTruth truth;
    const int D = 10, n = 3, P = D * n, K = 4;
    truth.a0.resize(P);
    for (int p = 0; p < P; ++p) truth.a0[p] = draws.uniform(0.5, 2.0);
    truth.C = Eigen::MatrixXd::Zero(P, K);
    for (int p = 0; p < P; ++p)
        for (int k = 0; k < K; ++k)
            if (draws.uniform() < 0.25) truth.C(p, k) = (draws.uniform() < 0.5 ? -1 : 1) * draws.uniform(0.4, 0.9);
    truth.C(0, 0) = 0.7;  // every style has at least one effect
    truth.C(4, 1) = -0.5;
    truth.C(7, 2) = -0.6;
    truth.C(11, 3) = 0.8;
    const int G = std::max(actors, 1);
    truth.offsets = Eigen::MatrixXd::Zero(P, actors);
    for (int g = 0; g < actors; ++g)
        for (int p = 0; p < P; ++p) truth.offsets(p, g) = 0.5 * draws.normal();
    std::vector<Eigen::VectorXd> rows;
    for (int s = 0; s < 5; ++s)
        for (int i = 0; i < counts[s]; ++i) {
            const int g = (i + s) % G;
            Eigen::VectorXd a = truth.a0;
            if (s > 0) a += truth.C.col(s - 1);
            if (actors) a += truth.offsets.col(g);
            for (int p = 0; p < P; ++p) a[p] += noise * draws.normal();
            rows.push_back(a);
            truth.trials.styles.push_back(s == 0 ? "neutral" : kStyles[s - 1]);
            if (actors) truth.trials.actors.push_back("actor" + std::to_string(g));
        }
    truth.trials.weights.resize(static_cast<Eigen::Index>(rows.size()), P);
    for (std::size_t r = 0; r < rows.size(); ++r)
        truth.trials.weights.row(static_cast<Eigen::Index>(r)) = rows[r].transpose();
    truth.trials.dofs = D;
    truth.trials.sources = n;
    truth.trials.neutral = "neutral";
    return truth;
}

double objective(const EmotionTrials& t, const EmotionModel& m) {
    double e = 0;
    for (Eigen::Index r = 0; r < t.weights.rows(); ++r) {
        Eigen::VectorXd prediction = m.neutralWeights;
        const int k = m.styleIndex(t.styles[r]);
        if (k >= 0) prediction += m.styleEffects.col(k);
        if (m.actorOffsets.cols() > 0) {
            const auto g = std::find(m.actors.begin(), m.actors.end(), t.actors[r]) - m.actors.begin();
            prediction += m.actorOffsets.col(g);
        }
        e += (t.weights.row(r).transpose() - prediction).squaredNorm();
    }
    return e + m.gamma * m.styleEffects.cwiseAbs().sum();
}

// Columns of the fitted C in kStyles order.
Eigen::MatrixXd effectsInTruthOrder(const EmotionModel& m) {
    Eigen::MatrixXd out(m.styleEffects.rows(), 4);
    for (int k = 0; k < 4; ++k) out.col(k) = m.styleEffects.col(m.styleIndex(kStyles[k]));
    return out;
}

struct Recovery {
    int missed = 0;    // true effects fitted as 0 or with the wrong sign
    int spurious = 0;  // true zeros fitted as non-zero
    double largestSpurious = 0;
};
Recovery compare(const GroundTruth& truth, const Eigen::MatrixXd& styleEffects, const EmotionModel& m) {
    EmotionModel withEffects = m;
    withEffects.styleEffects = styleEffects;
    const Eigen::MatrixXd C = effectsInTruthOrder(withEffects);
    Recovery out;
    for (Eigen::Index p = 0; p < C.rows(); ++p)
        for (int k = 0; k < 4; ++k) {
            if (truth.C(p, k) != 0 && !(C(p, k) * truth.C(p, k) > 0)) ++out.missed;
            if (truth.C(p, k) == 0 && C(p, k) != 0) {
                ++out.spurious;
                out.largestSpurious = std::max(out.largestSpurious, std::abs(C(p, k)));
            }
        }
    return out;
}

// What cross-validation promises on model-made data: every true effect with its sign; the
// lasso's spurious entries (it selects for prediction) far below the smallest true effect
// (0.4), and fewer at the one-standard-error gamma.
void expectRecovery(const GroundTruth& truth, const EmotionFit& fit, int pathErrorsAllowed = 1) {
    // The lasso's own selection (the relaxed refit then refits whole DoFs).
    const Recovery atMinimum = compare(truth, fit.path.penalisedEffects[fit.path.minimumIndex], fit.model);
    const Recovery atOneSe = compare(truth, fit.path.penalisedEffects[fit.path.oneStandardErrorIndex], fit.model);
    EXPECT_EQ(atMinimum.missed, 0);
    EXPECT_EQ(atOneSe.missed, 0);
    EXPECT_LT(atMinimum.largestSpurious, 0.1);
    EXPECT_LT(atOneSe.largestSpurious, 0.05);
    EXPECT_LT(atOneSe.spurious, atMinimum.spurious);
    // Some gamma on the path gives the true zero pattern exactly, or all but pathErrorsAllowed
    // entries (the grid is discrete, and an effect shrunk in a large style moves a_0 and leaks
    // into another style).
    int bestErrors = 1 << 20;
    for (std::size_t i = 0; i < fit.path.gammas.size(); ++i) {
        const Recovery r = compare(truth, fit.path.penalisedEffects[i], fit.model);
        bestErrors = std::min(bestErrors, r.missed + r.spurious);
    }
    EXPECT_LE(bestErrors, pathErrorsAllowed);
}

}  // namespace

TEST(EmotionModel, CrossValidationRecoversSignsAndSparsityOfC) {
    const GroundTruth truth = makeGroundTruth(0.05, 1);
    const EmotionFit fit = fitEmotionModel(truth.trials, {});
    ASSERT_TRUE(fit.crossValidated);
    EXPECT_EQ(fit.model.neutral, "neutral");
    EXPECT_EQ(fit.model.styles, kStyles);  // first appearance
    EXPECT_EQ(fit.model.trialsPerStyle, kUnbalanced);
    EXPECT_EQ(fit.solver.solver, EmotionSolver::ClosedForm);
    EXPECT_LT(fit.solver.maxKktViolation, 1e-12);
    EXPECT_EQ(fit.path.selectedIndex, fit.path.minimumIndex);
    expectRecovery(truth, fit);
    EXPECT_LT((fit.model.neutralWeights - truth.a0).cwiseAbs().maxCoeff(), 0.1);
    EXPECT_LT((effectsInTruthOrder(fit.model) - truth.C).cwiseAbs().maxCoeff(), 0.15);
}

TEST(EmotionModel, BalancedDesignPathHoldsTheExactZeroPattern) {
    const GroundTruth truth = makeGroundTruth(0.05, 1, 0, {10, 10, 10, 10, 10});
    const EmotionFit fit = fitEmotionModel(truth.trials, {});
    expectRecovery(truth, fit);
    bool exact = false;
    for (const Eigen::MatrixXd& C : fit.path.penalisedEffects) {
        const Recovery r = compare(truth, C, fit.model);
        exact = exact || (r.missed == 0 && r.spurious == 0);
    }
    EXPECT_TRUE(exact);
}

TEST(EmotionModel, OneStandardErrorSelectionIsSparser) {
    const GroundTruth truth = makeGroundTruth(0.05, 1);
    EmotionModelOptions options;
    options.selection = GammaSelection::OneStandardError;
    const EmotionFit fit = fitEmotionModel(truth.trials, options);
    EXPECT_EQ(fit.path.selectedIndex, fit.path.oneStandardErrorIndex);
    EXPECT_EQ(fit.model.gamma, fit.path.gammas[fit.path.oneStandardErrorIndex]);
    // nonZeroCounts count the lasso's own entries.
    EXPECT_LT((fit.model.penalisedEffects.array() != 0).count(), fit.path.nonZeroCounts[fit.path.minimumIndex]);
    EXPECT_EQ(fit.model.styleEffects, fit.path.styleEffects[fit.path.selectedIndex]);
    EXPECT_EQ(fit.model.penalisedEffects, fit.path.penalisedEffects[fit.path.selectedIndex]);
}

TEST(EmotionModel, CrossValidationPicksAnInteriorGammaWithLowError) {
    const GroundTruth truth = makeGroundTruth(0.05, 2);
    const EmotionFit fit = fitEmotionModel(truth.trials, {});
    const EmotionPath& path = fit.path;
    ASSERT_EQ(path.cvError.size(), path.gammas.size());
    EXPECT_GT(path.minimumIndex, 0);                                         // not C = 0
    EXPECT_LT(path.minimumIndex, static_cast<int>(path.gammas.size()) - 1);  // not the least-squares end
    EXPECT_LE(path.oneStandardErrorIndex, path.minimumIndex);
    EXPECT_EQ(fit.model.gamma, path.gammas[path.minimumIndex]);
    // The error at the chosen gamma is near the noise floor (30 features x 0.05^2, plus a
    // leave-one-out inflation), far below that of C = 0.
    EXPECT_LT(path.cvError[path.minimumIndex], 30 * 0.05 * 0.05 * 1.6);
    EXPECT_GT(path.cvError[0], 20 * path.cvError[path.minimumIndex]);
}

TEST(EmotionModel, GammaAtOrAboveGammaMaxGivesZeroC) {
    const GroundTruth truth = makeGroundTruth(0.05, 3);
    EmotionModelOptions options;
    options.gamma = 0;
    const EmotionFit probe = fitEmotionModel(truth.trials, options);
    for (double factor : {1.0, 1.5}) {
        options.gamma = factor * probe.path.gammaMax;
        const EmotionFit fit = fitEmotionModel(truth.trials, options);
        EXPECT_EQ(fit.model.nonZeroCount(), 0) << "gamma = " << factor << " gammaMax";
        // With C = 0 the lasso's a_0 is the pooled mean of all trials; the relaxed refit keeps
        // a_0 the neutral walk (the mean of the neutral trials).
        EXPECT_LT((fit.model.penalisedNeutralWeights - truth.trials.weights.colwise().mean().transpose())
                      .cwiseAbs()
                      .maxCoeff(),
                  1e-12);
        Eigen::VectorXd neutralMean = Eigen::VectorXd::Zero(truth.trials.weights.cols());
        int neutrals = 0;
        for (Eigen::Index r = 0; r < truth.trials.weights.rows(); ++r)
            if (truth.trials.styles[static_cast<std::size_t>(r)] == "neutral") {
                neutralMean += truth.trials.weights.row(r).transpose();
                ++neutrals;
            }
        EXPECT_LT((fit.model.neutralWeights - neutralMean / neutrals).cwiseAbs().maxCoeff(), 1e-12);
    }
    options.gamma = 0.99 * probe.path.gammaMax;
    EXPECT_GE(fitEmotionModel(truth.trials, options).model.nonZeroCount(), 1);
    EXPECT_EQ(probe.path.nonZeroCounts.front(), 0);
    EXPECT_EQ(probe.path.gammas.front(), probe.path.gammaMax);
}

TEST(EmotionModel, PathIsLogSpacedAndMonotoneInSparsity) {
    const GroundTruth truth = makeGroundTruth(0.1, 4);
    EmotionModelOptions options;
    options.gamma = 1.0;  // user-set: the path is still returned, without cross-validation
    const EmotionFit fit = fitEmotionModel(truth.trials, options);
    const EmotionPath& path = fit.path;
    EXPECT_FALSE(fit.crossValidated);
    EXPECT_TRUE(path.cvError.empty());
    ASSERT_EQ(path.gammas.size(), 40u);
    EXPECT_NEAR(path.gammas.back(), 1e-3 * path.gammaMax, 1e-12 * path.gammaMax);
    for (std::size_t i = 1; i < path.gammas.size(); ++i) {
        EXPECT_NEAR(path.gammas[i] / path.gammas[i - 1], std::pow(1e-3, 1.0 / 39), 1e-12);
        EXPECT_GE(path.nonZeroCounts[i], path.nonZeroCounts[i - 1]) << "sparsity not monotone at step " << i;
        // Nested: an entry active at a larger gamma stays active at the smaller one.
        EXPECT_TRUE(((path.styleEffects[i - 1].array() != 0) <= (path.styleEffects[i].array() != 0)).all());
    }
    // Nearly least squares at the small end: most entries active, true zeros included.
    EXPECT_GT(path.nonZeroCounts.back(), 3 * (truth.C.array() != 0).count());
    EXPECT_EQ(fit.model.gamma, 1.0);
}

TEST(EmotionModel, FitMinimisesTheObjectiveExactly) {
    const GroundTruth truth = makeGroundTruth(0.2, 5);
    EmotionModelOptions options;
    options.gamma = 3.0;
    options.relaxed = false;  // the lasso's exact minimiser (the relaxed refit is not one)
    const EmotionFit fit = fitEmotionModel(truth.trials, options);
    EXPECT_LT(fit.solver.maxKktViolation, 1e-12);
    EXPECT_EQ(fit.solver.stopReason, "closed form");
    const double best = objective(truth.trials, fit.model);
    Draws draws(9);
    for (int trial = 0; trial < 300; ++trial) {
        EmotionModel moved = fit.model;
        const int p = static_cast<int>(draws.uniform() * moved.features());
        moved.neutralWeights[p] += 1e-3 * draws.normal();
        for (int k = 0; k < 4; ++k) moved.styleEffects(p, k) += 1e-3 * draws.normal();
        EXPECT_GE(objective(truth.trials, moved), best - 1e-12);
    }
}

TEST(EmotionModel, GammaZeroIsTheDifferenceOfStyleMeans) {
    const GroundTruth truth = makeGroundTruth(0.1, 6);
    EmotionModelOptions options;
    options.gamma = 0;
    const EmotionModel m = fitEmotionModel(truth.trials, options).model;
    Eigen::VectorXd neutralMean = Eigen::VectorXd::Zero(30), angryMean = Eigen::VectorXd::Zero(30);
    int nn = 0, na = 0;
    for (Eigen::Index r = 0; r < truth.trials.weights.rows(); ++r) {
        if (truth.trials.styles[r] == "neutral") {
            neutralMean += truth.trials.weights.row(r).transpose();
            ++nn;
        }
        if (truth.trials.styles[r] == "angry") {
            angryMean += truth.trials.weights.row(r).transpose();
            ++na;
        }
    }
    neutralMean /= nn;
    angryMean /= na;
    EXPECT_LT((m.neutralWeights - neutralMean).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((m.styleEffects.col(m.styleIndex("angry")) - (angryMean - neutralMean)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(EmotionModel, ActorOffsetsRecoverEffectsWhereThePooledModelCannot) {
    const GroundTruth truth = makeGroundTruth(0.05, 7, 5);
    EmotionModelOptions options;
    options.actorOffsets = true;
    const EmotionFit fit = fitEmotionModel(truth.trials, options);
    EXPECT_EQ(fit.solver.solver, EmotionSolver::CoordinateDescent);
    EXPECT_TRUE(fit.solver.converged) << fit.solver.stopReason;
    EXPECT_LT(fit.solver.maxKktViolation, 1e-8);
    EXPECT_EQ(fit.path.cvUnconvergedSolves, 0);
    ASSERT_EQ(fit.model.actorOffsets.cols(), 5);
    // Offsets are centred (trial-weighted) and close to the truth's up to that centring.
    expectRecovery(truth, fit, 2);
    EXPECT_LT((effectsInTruthOrder(fit.model) - truth.C).cwiseAbs().maxCoeff(), 0.15);
    // Offsets: trial-weighted centred, and equal to the truth's centred offsets.
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(5);
    for (const std::string& a : truth.trials.actors) counts[std::stoi(a.substr(5))] += 1;
    EXPECT_LT((fit.model.actorOffsets * counts).cwiseAbs().maxCoeff(), 1e-9);
    const Eigen::VectorXd truthMean = truth.offsets * counts / counts.sum();
    for (int g = 0; g < 5; ++g) {
        const auto fitted = std::find(fit.model.actors.begin(), fit.model.actors.end(), "actor" + std::to_string(g)) -
                            fit.model.actors.begin();
        EXPECT_LT((fit.model.actorOffsets.col(fitted) - (truth.offsets.col(g) - truthMean)).cwiseAbs().maxCoeff(), 0.1);
    }
    // The pooled model fits these trials clearly worse under cross-validation.
    const EmotionFit pooled = fitEmotionModel(truth.trials, {});
    EXPECT_GT(pooled.path.cvError[pooled.path.minimumIndex], 3 * fit.path.cvError[fit.path.minimumIndex]);
}

TEST(EmotionModel, ActorOffsetsWithOneActorEqualTheClosedForm) {
    GroundTruth truth = makeGroundTruth(0.1, 8);
    truth.trials.actors.assign(truth.trials.styles.size(), "only");
    EmotionModelOptions options;
    options.gamma = 2.0;
    const EmotionModel closed = fitEmotionModel(truth.trials, options).model;
    options.actorOffsets = true;
    const EmotionModel descent = fitEmotionModel(truth.trials, options).model;
    EXPECT_LT((closed.styleEffects - descent.styleEffects).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((closed.neutralWeights - descent.neutralWeights).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_TRUE(((closed.styleEffects.array() == 0) == (descent.styleEffects.array() == 0)).all());
    EXPECT_LT(descent.actorOffsets.cwiseAbs().maxCoeff(), 1e-12);
}

TEST(EmotionModel, FoldsOfOneTrialEqualLeaveOneTrialOut) {
    GroundTruth truth = makeGroundTruth(0.05, 12);
    const EmotionFit loo = fitEmotionModel(truth.trials, {});
    for (std::size_t r = 0; r < truth.trials.styles.size(); ++r)
        truth.trials.folds.push_back("trial" + std::to_string(r));
    const EmotionFit folded = fitEmotionModel(truth.trials, {});
    ASSERT_EQ(folded.path.cvError.size(), loo.path.cvError.size());
    for (std::size_t i = 0; i < loo.path.cvError.size(); ++i)
        EXPECT_NEAR(folded.path.cvError[i], loo.path.cvError[i], 1e-12);
    truth.trials.folds.pop_back();
    EXPECT_THROW(fitEmotionModel(truth.trials, {}), std::invalid_argument);
}

// The page's pool computes the cross-validation's folds apart, in pieces of any size and order,
// and the CLI on threads: the model must be the one fit's to the bit, and pieces that do not tile
// the folds once must be refused, saying which.
TEST(EmotionModel, CrossValidationFoldsComputedApartOrOnThreadsGiveTheSameModel) {
    const GroundTruth truth = makeGroundTruth(0.05, 7, 5);
    EmotionModelOptions options;
    options.actorOffsets = true;
    const EmotionFit direct = fitEmotionModel(truth.trials, options);
    const int F = emotionCvFoldCount(truth.trials, options);
    ASSERT_EQ(F, 47);  // one fold per trial
    const auto same = [&](const EmotionFit& fit, const char* how) {
        EXPECT_EQ(fit.path.cvError, direct.path.cvError) << how;
        EXPECT_EQ(fit.path.cvStandardError, direct.path.cvStandardError) << how;
        EXPECT_EQ(fit.path.selectedIndex, direct.path.selectedIndex) << how;
        EXPECT_EQ(fit.path.cvUnconvergedSolves, direct.path.cvUnconvergedSolves) << how;
        EXPECT_EQ(fit.model.styleEffects, direct.model.styleEffects) << how;
        EXPECT_EQ(fit.model.neutralWeights, direct.model.neutralWeights) << how;
    };
    EmotionModelOptions threaded = options;
    threaded.threads = 3;
    same(fitEmotionModel(truth.trials, threaded), "3 threads");
    EmotionModelOptions joined = options;
    for (const auto& [first, count] : std::vector<std::pair<int, int>>{{40, 7}, {0, 1}, {1, 20}, {21, 19}})
        joined.cvFolds.push_back(emotionCvFolds(truth.trials, options, first, count));
    same(fitEmotionModel(truth.trials, joined), "4 pieces joined out of order");

    const auto refusal = [&](const EmotionModelOptions& bad) {
        return anechoic::testing::refusalOf([&] { fitEmotionModel(truth.trials, bad); });
    };
    EmotionModelOptions gap = joined;
    gap.cvFolds.erase(gap.cvFolds.begin() + 1);
    EXPECT_EQ(refusal(gap), "emotion model: cross-validation fold 0 is given 0 times, not once");
    EmotionModelOptions twice = joined;
    twice.cvFolds.push_back(twice.cvFolds[1]);
    EXPECT_EQ(refusal(twice), "emotion model: cross-validation fold 0 is given 2 times, not once");
    EmotionModelOptions beyond = joined;
    beyond.cvFolds[0].count = 8;
    EXPECT_EQ(refusal(beyond), "emotion model: cross-validation folds 40..47 are not among the 47 folds 0..46");
    EmotionModelOptions shorter = joined;
    shorter.pathLength = 20;  // the pieces hold 40 gammas
    EXPECT_EQ(refusal(shorter), "emotion model: the errors of folds 40..46 are 40 x 47, not gammas x trials = 20 x 47");
    EXPECT_THROW(emotionCvFolds(truth.trials, options, 46, 2), std::invalid_argument);
}

TEST(EmotionModel, LeavingOutWholeClipsIsHonestAboutCorrelatedCycles) {
    // Several gait cycles per clip share the clip's deviation: leaving out one cycle keeps its
    // siblings in the fit (optimistic error, small gamma); leaving out the clip does not.
    GroundTruth truth = makeGroundTruth(0.02, 13, 0, {12, 12, 12, 12, 12});
    Draws draws(14);
    const int cyclesPerClip = 4;
    Eigen::VectorXd clipDeviation(30);
    for (Eigen::Index r = 0; r < truth.trials.weights.rows(); ++r) {
        if (r % cyclesPerClip == 0)
            for (int p = 0; p < 30; ++p) clipDeviation[p] = 0.15 * draws.normal();
        truth.trials.weights.row(r) += clipDeviation.transpose();
        truth.trials.folds.push_back("clip" + std::to_string(r / cyclesPerClip));
    }
    const EmotionFit byClip = fitEmotionModel(truth.trials, {});
    truth.trials.folds.clear();
    const EmotionFit byCycle = fitEmotionModel(truth.trials, {});
    EXPECT_GT(byClip.path.cvError[byClip.path.minimumIndex], 1.2 * byCycle.path.cvError[byCycle.path.minimumIndex]);
    EXPECT_GT(byClip.model.gamma, byCycle.model.gamma);
    EXPECT_LT(byClip.model.nonZeroCount(), byCycle.model.nonZeroCount());
}

TEST(EmotionModel, WeightsForBlendsStyles) {
    const GroundTruth truth = makeGroundTruth(0.05, 10);
    const EmotionModel m = fitEmotionModel(truth.trials, {}).model;
    Eigen::VectorXd e = Eigen::VectorXd::Zero(4);
    EXPECT_EQ(m.weightsFor(e), m.neutralWeights);
    e[m.styleIndex("sad")] = 2.0;  // exaggeration
    e[m.styleIndex("happy")] = -0.5;
    const Eigen::VectorXd expected = m.neutralWeights + 2.0 * m.styleEffects.col(m.styleIndex("sad")) -
                                     0.5 * m.styleEffects.col(m.styleIndex("happy"));
    EXPECT_LT((m.weightsFor(e) - expected).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_THROW(m.weightsFor(Eigen::VectorXd::Zero(3)), std::invalid_argument);
    EXPECT_EQ(m.styleIndex("neutral"), -1);
}

TEST(EmotionModel, BadInputIsRefusedWithAClearMessage) {
    const GroundTruth truth = makeGroundTruth(0.05, 11);
    auto message = [](const EmotionTrials& t, const EmotionModelOptions& o) {
        try {
            fitEmotionModel(t, o);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EmotionTrials t = truth.trials;
    t.neutral = "calm";
    EXPECT_EQ(message(t, {}), "emotion model: no trial has the neutral style 'calm'");
    t = truth.trials;
    t.styles.pop_back();
    EXPECT_EQ(message(t, {}), "emotion model: 46 style labels for 47 trials");
    t = truth.trials;
    t.dofs = 9;
    EXPECT_EQ(message(t, {}), "emotion model: weights have 30 columns, expected dofs x sources = 9 x 3");
    t = truth.trials;
    t.weights(5, 2) = std::nan("");
    EXPECT_EQ(message(t, {}), "emotion model: weight 2 of trial 5 is not a finite number");
    EmotionModelOptions actors;
    actors.actorOffsets = true;
    EXPECT_EQ(message(truth.trials, actors),
              "emotion model: actor offsets need one actor label per trial, got 0 for 47 trials");
}
