// The emotion model of Omlor & Giese (2007), Eq. 8-9: per trial r the vector a_r of all its
// mixing weights is modelled as
//
//     a_r ≈ a_0 + C e_style(r)  (+ b_actor(r) when actor offsets are on)
//
// a_0 the neutral walk, e the one-hot code of the trial's non-neutral style (zero for neutral),
// C (features x non-neutral styles) sparse by minimising, EXACTLY,
//
//     sum_r ||a_r - a_0 - C e_r (- b_actor(r))||^2 + gamma sum |C_ij|
//
// jointly over a_0, C (and b). The problem separates per feature; each is solved by lasso.hpp
// (closed form without actors, exact coordinate descent with them). With actor offsets a_0 is
// the trial-weighted mean of the actors' neutral baselines and sum_actor n_actor b_actor = 0.
//
// Feature order: feature p = dof * sources + source, i.e. the row-major flattening of the
// trial's DoFs x sources block of weights (the order of the separation's weight rows when the
// rows of X are trial-major, DoF-minor).
//
// gamma is set by the user, or (default) chosen by leave-one-trial-out (or leave-one-fold-out)
// cross-validation over a
// log-spaced path from gammaMax (where C = 0) down to pathMinRatio * gammaMax. The whole path is
// returned so the app can animate the heat map of C as gamma moves.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <string>
#include <vector>

namespace anechoic {

struct EmotionTrials {
    Eigen::MatrixXd weights;  // trials x features, row r = a_r (order above)
    int dofs = 0;             // dofs * sources = features
    int sources = 0;
    std::vector<std::string> styles;  // one label per trial
    std::string neutral;              // the label of neutral walking; must occur
    std::vector<std::string> actors;  // one label per trial, or empty (needed for actor offsets)
    // Cross-validation folds: one label per trial, trials sharing a label are left out together
    // (e.g. the clip of several gait cycles, which are not independent); empty = leave one
    // trial out.
    std::vector<std::string> folds;
};

// Which gamma cross-validation picks: the smallest CV error (best prediction; the lasso then
// keeps some tiny spurious entries), or the largest gamma within one standard error of it
// (sparser, for reading the features).
enum class GammaSelection { MinimumError, OneStandardError };

// Folds first..first + count - 1 of the cross-validation, computed apart (emotionCvFolds below).
struct EmotionCvFolds {
    int first = 0, count = 0;
    Eigen::MatrixXd
        squaredError;           // gammas x trials: ||a_r - prediction without r's fold||^2; 0 for other folds' trials
    int unconvergedSolves = 0;  // fold fits (feature x gamma) that hit maxSweeps
};

struct EmotionModelOptions {
    double gamma = -1;  // >= 0: use it; < 0: leave-one-trial-out cross-validation
    GammaSelection selection = GammaSelection::MinimumError;
    bool actorOffsets = false;  // per-actor offsets b (needs EmotionTrials::actors)
    int pathLength = 40;        // gammas on the path: gammaMax * pathMinRatio^(i / (pathLength - 1))
    double pathMinRatio = 1e-3;
    double tolerance = 1e-12;  // coordinate descent, relative to the spread of cell means
    int maxSweeps = 20000;     // coordinate descent, per feature and fit
    // Relaxed lasso (default): the penalty selects which entries of C exist, their sizes (and
    // a_0, b) are then refitted without it, so effects are not shrunk towards 0. false: the
    // penalised (shrunk) lasso values.
    bool relaxed = true;
    int threads = 1;  // native: cross-validation folds in parallel; the result is the same for any value
    // Every cross-validation fold computed apart (emotionCvFolds with these trials and options, e.g.
    // by the page's workers), each fold once: joined instead of computed, to the same model bit for bit.
    std::vector<EmotionCvFolds> cvFolds;
};

struct EmotionModel {
    std::string neutral;
    std::vector<std::string> styles;  // non-neutral, in order of first appearance: columns of C
    std::vector<std::string> actors;  // columns of actorOffsets (empty without actor offsets)
    std::vector<int> trialsPerStyle;  // neutral first, then as `styles`
    int dofs = 0, sources = 0;
    double gamma = 0;
    Eigen::VectorXd neutralWeights;  // a_0, features
    Eigen::MatrixXd styleEffects;    // C, features x styles
    Eigen::MatrixXd actorOffsets;    // b, features x actors (0 columns without actor offsets)
    // The lasso's own (shrunk) a_0 and C at gamma; equal to the above when relaxed is false.
    bool relaxed = false;
    Eigen::VectorXd penalisedNeutralWeights;
    Eigen::MatrixXd penalisedEffects;

    int features() const { return static_cast<int>(neutralWeights.size()); }
    // a_0 + C e for any slider vector e (one value per non-neutral style; blends allowed).
    Eigen::VectorXd weightsFor(const Eigen::VectorXd& styleCode) const;
    int nonZeroCount() const;
    int styleIndex(const std::string& style) const;  // -1 for neutral or unknown
};

enum class EmotionSolver { ClosedForm, CoordinateDescent };
const char* emotionSolverName(EmotionSolver solver);

struct EmotionSolverReport {
    EmotionSolver solver = EmotionSolver::ClosedForm;
    bool converged = true;       // every feature's descent met the tolerance (always for the closed form)
    int maxSweeps = 0;           // the largest sweep count over features
    double maxKktViolation = 0;  // over features, relative to gammaMax (0 = exact optimum)
    std::string stopReason;      // "closed form", "converged" or "iteration limit (...)"
};

struct EmotionPath {
    double gammaMax = 0;
    std::vector<double> gammas;  // descending
    // C and a_0 at each gamma, relaxed (the lasso's support at that gamma refitted without the
    // penalty), and the lasso's own shrunk values.
    std::vector<Eigen::MatrixXd> styleEffects;  // features x styles
    std::vector<Eigen::VectorXd> neutralWeights;
    std::vector<Eigen::MatrixXd> penalisedEffects;
    std::vector<Eigen::VectorXd> penalisedNeutralWeights;
    std::vector<int> nonZeroCounts;
    // Cross-validation: mean over trials of ||a_r - prediction without r's fold||^2, and its
    // standard error over trials. Empty when gamma was set by the user.
    std::vector<double> cvError, cvStandardError;
    int minimumIndex = -1;           // smallest CV error
    int oneStandardErrorIndex = -1;  // largest gamma within one standard error of the minimum
    int selectedIndex = -1;          // the one used (per EmotionModelOptions::selection)
    int cvUnconvergedSolves = 0;     // fold fits (feature x gamma) that hit maxSweeps
};

struct EmotionFit {
    EmotionModel model;
    EmotionPath path;
    bool crossValidated = false;
    EmotionSolverReport solver;  // of the final model's fit
};

// Throws std::invalid_argument naming the problem (shape, missing neutral, trial index).
EmotionFit fitEmotionModel(const EmotionTrials& trials, const EmotionModelOptions& options);

// The cross-validation as pieces to compute apart (a worker pool): folds first..first + count - 1
// of the emotionCvFoldCount() folds (one per trial, or per fold label; EmotionCvFolds above), each
// left out in turn and predicted along the path. fitEmotionModel joins them (options.cvFolds).
// Both throw as it does.
int emotionCvFoldCount(const EmotionTrials& trials, const EmotionModelOptions& options);
EmotionCvFolds emotionCvFolds(const EmotionTrials& trials, const EmotionModelOptions& options, int first, int count);

// ---- readable features (the paper's Fig. 3) ---------------------------------------------------
//
// Amplitude of a DoF in a style: the RMS over the cycle of its modelled, mean-removed trajectory
// x_d(t) = sum_j a_dj s_j(t - tau_dj), i.e. sqrt(a_d^T G_d a_d) with G_d the Gram matrix
// G_d(j,l) = mean_t s_j(t - tau_dj) s_l(t - tau_dl) of the delayed sources, taken with THAT
// STYLE's delays (a_d = a_0 + C e for the style). The delays matter: with near-sinusoidal
// sources a DoF's weights partly cancel, and a shift of the delays changes the amplitude as much
// as the weights do (the knees of the demo corpus; docs/emotion-model.md). Without Gram matrices
// the sources are taken as unit-RMS and uncorrelated (G_d = I): amplitude = ||a_d||_2. The unit
// is that of the trajectories (degrees for this project's joint angles).

struct DofEffect {
    int dof = 0;
    double neutralAmplitude = 0, styleAmplitude = 0;
    double changeDegrees = 0;  // styleAmplitude - neutralAmplitude
    double changePercent = 0;  // 100 * change / neutralAmplitude (NaN when the neutral amplitude is 0)
    int sign = 0;              // of the change; 0 exactly when all of this DoF's C entries are 0
    // Every C entry of this DoF for this style is exactly 0: the lasso selected no effect. The
    // change above is then only what the style's own delays give with the neutral weights
    // (0 when every style has the same Gram matrices); it is not reported in words.
    bool zero = true;
    // The same change measured on the data (RMS of the style's mean-removed rows of X over
    // the neutral's, in percent), when the caller measured it (analyse() does); NaN otherwise.
    double measuredChangePercent = std::numeric_limits<double>::quiet_NaN();
    Eigen::VectorXd sourceEffects;        // C entries of this DoF, per source
    Eigen::VectorXd sourceChangePercent;  // 100 * C / a_0 per source (NaN where a_0 = 0)
    std::vector<bool> sourceZero;         // C entry exactly 0
};

struct StyleFeatures {
    std::string style;
    std::vector<DofEffect> dofs;
    // Where the data cannot answer (filled by analyse(): one trial, or every trial from one actor).
    std::vector<std::string> warnings;
};

// dofNames: one per DoF. gram: empty, or one sources x sources matrix per DoF, the same for
// every style.
std::vector<StyleFeatures> emotionFeatures(const EmotionModel& model, const std::vector<std::string>& dofNames,
                                           const std::vector<Eigen::MatrixXd>& gram = {});
// styleGram: one set per style, neutral first then model.styles; each set empty (all of them)
// or one matrix per DoF, sources x sources (G above) or (sources + 1) x (sources + 1), the
// augmented form [[G, g], [g^T, q]] giving energy = a^T G a + 2 a^T g + q: the mean over a
// style's trials r of (a + delta_r)^T G_r (a + delta_r), delta_r the trial's deviation from the
// style's mean weights, G_r its Gram matrix with its own delays, g = mean G_r delta_r and
// q = mean delta_r^T G_r delta_r (see styleGram in analysis.hpp).
std::vector<StyleFeatures> emotionFeatures(const EmotionModel& model, const std::vector<std::string>& dofNames,
                                           const std::vector<std::vector<Eigen::MatrixXd>>& styleGram);

// One line per style, the non-zero changes by decreasing size, e.g.
// "angry: elbow_l amplitude +35% (+4.2°), knee_r amplitude -12% (-3.1°)" or "sad: no change".
std::vector<std::string> describeEmotionFeatures(const std::vector<StyleFeatures>& features,
                                                 const std::vector<std::string>& dofNames);

// ---- delays per style ---------------------------------------------------------------------------
//
// Delays are periodic (period samples), so statistics are circular: a delay tau is the angle
// 2 pi tau / period; the mean is the direction of the mean resultant, the spread the circular
// standard deviation sqrt(-2 ln Rbar), both converted back to samples.
//
// Style independence (documented criterion): per feature, the between-style spread is the
// circular SD of the style means (styles weighted equally), the within-style spread the
// trial-weighted root mean square of the per-style circular SDs (styles with >= 2 trials). Their
// ratio says whether styles move a delay by more than trials of one style scatter. Delays are
// called style-independent when the median ratio over the summarised features is <= 1.
// Features whose weight is negligible have meaningless delays: when weights are given, only
// features whose median |a| over trials is >= weightFraction x the largest median |a| of the
// same DoF are summarised (all are still reported).

struct StyleDelays {
    std::string style;
    int trials = 0;
    Eigen::VectorXd mean;    // features, samples in (-period/2, period/2]
    Eigen::VectorXd spread;  // features, circular SD in samples (0 for one trial)
};

struct DelayStatistics {
    double period = 0;
    std::vector<StyleDelays> styles;     // neutral first, then in order of first appearance
    Eigen::VectorXd betweenStyleSpread;  // features, samples
    Eigen::VectorXd withinStyleSpread;   // features, samples (NaN when no style has 2 trials)
    Eigen::VectorXd ratio;               // between / within
    std::vector<bool> summarised;        // features entering the summary
    double medianRatio = 0;
    double fractionAtMostOne = 0;     // of summarised features with ratio <= 1
    double largestBetweenSpread = 0;  // samples, over summarised features
    bool styleIndependent = false;
    std::string summary;  // one sentence for the report / app
};

// delays: trials x features in samples (same order as the weights); weights: empty or the same
// shape (for the relevance filter above).
DelayStatistics delayStatistics(const Eigen::MatrixXd& delays, double period, const std::vector<std::string>& styles,
                                const std::string& neutral, int sources, const Eigen::MatrixXd& weights = {},
                                double weightFraction = 0.1);

}  // namespace anechoic
