// The whole analysis, as the CLI (`anechoic analyze`) and the browser app's worker run it:
//
//     trials ──buildDataset──> X (samples x DoFs rows, N columns)
//            ──size check────> refused with the limit stated when X is too large (before the fit)
//            ──separate──────> sources, weights a_ij, delays tau_ij, VAF   (progress/cancel passed through)
//            ──PCA (same n)──> the linear baseline, for comparison
//            ──per sample────> weight vectors a_r and delay vectors (EmotionTrials)
//            ──fitEmotionModel + emotionFeatures + describeEmotionFeatures + delayStatistics
//
// One "trial" of the emotion model is one SAMPLE of the dataset (one gait cycle, the mean cycle or
// the whole clip, per DatasetOptions::selection): its style and actor come from the label of the
// file it was cut from, and the cross-validation folds are the files, so cycles of one clip are
// left out together. Feature p = dof * sources + source: a_r(p) = weights(row(sample, dof), source)
// (the dataset's rows are sample-major, DoF-minor, see dataset.hpp), and the same for delays.
//
// VAF everywhere: 1 - ||X - X^||^2 / ||X - row means||^2 (row means = each row's temporal mean),
// overall, per DoF (rows of that DoF pooled) and per trial (rows of that file pooled).
#pragma once

#include "dataset.hpp"
#include "emotion_model.hpp"
#include "pca.hpp"
#include "separation.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace anechoic {

// The largest X (rows x samples values) the browser build accepts. Measured (bench/RESULTS.md,
// "memory"): the wasm heap stays below 512 MB for 20,000 rows of 100 samples with n = 3; memory of
// the fit grows linearly in rows x samples, so the limit is stated in values.
constexpr std::size_t kBrowserMatrixValueLimit = 2'000'000;

// Thrown, before the separation starts, when X exceeds AnalysisOptions::maxMatrixValues. The
// message states the size and the limit.
struct AnalysisTooLarge : std::length_error {
    using std::length_error::length_error;
};

enum class AnalysisStage { Dataset, Separation, Comparison, EmotionModel };
const char* analysisStageName(AnalysisStage stage);  // "dataset", "separation", "comparison", "emotion model"

struct AnalysisOptions {
    DatasetOptions dataset;
    // Its progress callback is called every iteration (false cancels). With the whole-clip
    // selection the rows are not periodic and the fit runs with periodic = false.
    SeparationOptions separation;
    // The separation's restarts when they were computed elsewhere (separateRestart on this X with
    // these separation options, e.g. in the page's worker pool): the fit is then
    // separateRestarts() of them, the same bits as fitting them here. Empty: fitted here.
    std::vector<RestartFit> restartFits;
    // The dataset built already: buildDataset(trials, dataset) of these very trials and options (e.g.
    // the page's, built to send X to the pool's starts). analyse then uses it instead of building it
    // again; null: built here.
    std::shared_ptr<const Dataset> builtDataset;
    EmotionModelOptions emotion;
    bool fitEmotions = true;
    // rows x samples of X; 0 = no limit (native callers with memory to spare).
    std::size_t maxMatrixValues = kBrowserMatrixValueLimit;
    // delayStatistics: features whose median |a| is below this fraction of the DoF's largest are
    // not summarised (their delays are meaningless).
    double delayWeightFraction = 0.1;
    // Called when a stage begins (for a progress line); may be empty.
    std::function<void(AnalysisStage)> stage;
};

struct AnalysisResult {
    Dataset dataset;
    SeparationResult separation;
    // True when the separation's progress callback cancelled it: `separation` holds the best
    // model so far, and nothing after it (PCA, emotion model) was computed.
    bool cancelled = false;

    PcaResult pca;  // same number of components as the separation (capped at min(M, N))
    double pcaVaf = 0;
    // Per DoF (dataset.dofs order) and per trial (dataset.trials order; NaN for an unusable trial,
    // which has no rows): VAF of the rows pooled, anechoic and PCA.
    std::vector<double> vafPerDof, vafPerTrial, pcaVafPerDof, pcaVafPerTrial;

    // One row per sample: weights a_r and delays (in samples of the fit's period), features =
    // dofs * sources; styles, actors and folds (= trial names) per sample.
    EmotionTrials emotionTrials;
    Eigen::MatrixXd sampleDelays;

    bool emotionFitted = false;
    std::string emotionReason;  // why the emotion model was not fitted (empty when it was)
    EmotionFit emotion;
    // Per style (neutral first, then emotion.model.styles) and DoF: the augmented Gram matrix
    // [[G, g], [g^T, q]] (sources + 1 square) of that style's samples r, G = mean_r G_r with
    // G_r(j, l) = mean_t s_j(t - tau_rj) s_l(t - tau_rl) at the sample's own delays,
    // g = mean_r G_r delta_r, q = mean_r delta_r^T G_r delta_r, delta_r = a_r - the style's mean
    // weights. emotionFeatures then gives a style's amplitude as the RMS of the style's rows
    // modelled with the emotion model's weights a_0 + C e in place of the style's mean weights,
    // each row keeping its own delays and deviation: with the mean weights it is exactly the
    // RMS of the separation's reconstruction of those rows. Delays and weights trade against
    // each other from trial to trial (near-sinusoidal sources), so neither the neutral delays
    // nor mean weights with mean delays give the data's amplitude (docs/emotion-model.md).
    // `gram` is the neutral G (sources square).
    std::vector<std::vector<Eigen::MatrixXd>> styleGram;
    std::vector<Eigen::MatrixXd> gram;
    std::vector<StyleFeatures> features;
    std::vector<std::string> featureDescription;  // one line per style
    // Where the data cannot answer, one sentence each, naming the style: a style (neutral
    // included) with one file, or whose files all come from one actor. Also in features[k].warnings.
    std::vector<std::string> emotionWarnings;
    DelayStatistics delays;

    std::vector<std::string> dofNames() const;
};

// Throws std::invalid_argument for bad options, AnalysisTooLarge for too large an X, and
// std::invalid_argument when no trial is usable (the message lists each trial's reason).
// Deterministic for a given separation seed, for any number of threads.
AnalysisResult analyse(const std::vector<TrialInput>& trials, const AnalysisOptions& options);

// analyse's fit of the dataset: separate(), or separateRestarts() of options.restartFits; not
// periodic for whole clips.
SeparationResult separationOf(const Dataset& data, const AnalysisOptions& options);

// The emotion model's input as analyse builds it from a fit of the dataset (one row of weights and
// delays per sample, its style, actor (with actor offsets) and fold = trial name), and why the
// model cannot be fitted to it ("" when it can). For the cross-validation's folds computed apart
// (emotionCvFolds, the page's worker pool) before analyse joins them (options.emotion.cvFolds).
struct FitEmotionTrials {
    EmotionTrials trials;
    Eigen::MatrixXd delays;  // samples x features
    std::string blocker;
};
FitEmotionTrials emotionTrialsOf(const Dataset& data, const SeparationResult& fit, bool actorOffsets);

// The size check alone: throws AnalysisTooLarge when rows x samples > limit (limit 0 = none).
void checkMatrixSize(std::size_t rows, std::size_t samples, std::size_t limit);

// G(j, l) = mean over one period of s_j(t - delays(j)) s_l(t - delays(l)), exact for
// band-limited sources (bandLimit < period / 2).
Eigen::MatrixXd delayedSourceGram(const SourceSignals& sources, const Eigen::VectorXd& delays);

}  // namespace anechoic
