#include "analysis.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <set>

namespace anechoic {
namespace {

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

std::string withThousands(std::size_t value) {
    std::string digits = std::to_string(value), out;
    for (std::size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return out;
}

std::vector<double> withNaNForEmpty(const std::vector<double>& byLabel, const std::vector<int>& labels, int groups) {
    std::vector<bool> present(static_cast<std::size_t>(groups), false);
    for (int label : labels) present[static_cast<std::size_t>(label)] = true;
    std::vector<double> out(static_cast<std::size_t>(groups), std::numeric_limits<double>::quiet_NaN());
    for (int g = 0; g < groups && g < static_cast<int>(byLabel.size()); ++g)
        if (present[static_cast<std::size_t>(g)])
            out[static_cast<std::size_t>(g)] = byLabel[static_cast<std::size_t>(g)];
    return out;
}

// One file per style, or every file of a style from one actor: its effects cannot be told from
// take-to-take or actor-to-actor variation. Files, not samples: cycles of one clip are not
// independent. Actors come from the file names' labels (unknown when empty).
void styleWarnings(AnalysisResult& result) {
    const Dataset& d = result.dataset;
    const EmotionTrials& e = result.emotionTrials;
    std::vector<std::string> order{e.neutral};
    for (const StyleFeatures& f : result.features) order.push_back(f.style);
    for (std::size_t k = 0; k < order.size(); ++k) {
        std::set<std::string> files, actors;
        bool actorsKnown = true;
        for (int sample = 0; sample < d.sampleCount(); ++sample) {
            if (e.styles[static_cast<std::size_t>(sample)] != order[k]) continue;
            const TrialSummary& t = d.trials[static_cast<std::size_t>(d.sampleTrial[static_cast<std::size_t>(sample)])];
            files.insert(t.name);
            actors.insert(t.label.actor);
            actorsKnown = actorsKnown && !t.label.actor.empty();
        }
        const std::string who = k == 0 ? "the neutral style \"" + order[k] + "\"" : "\"" + order[k] + "\"";
        std::vector<std::string> warnings;
        if (files.size() == 1)
            warnings.push_back(who + " has one file (" + *files.begin() + "): " +
                               (k == 0 ? "every effect is measured against a single take"
                                       : "its effects cannot be told from take-to-take variation"));
        else if (actorsKnown && actors.size() == 1)
            warnings.push_back(who + ": all " + std::to_string(files.size()) + " files are from actor " +
                               *actors.begin() + ": " +
                               (k == 0 ? "every effect is measured against one actor's walk"
                                       : "its effects cannot be told from that actor's way of walking"));
        for (const std::string& w : warnings) result.emotionWarnings.push_back(w);
        if (k > 0) result.features[k - 1].warnings = warnings;
    }
}

void announce(const AnalysisOptions& options, AnalysisStage stage) {
    if (options.stage) options.stage(stage);
}

// Why the emotion model cannot be fitted to these samples, or "" when it can.
std::string emotionBlocker(const EmotionTrials& trials, bool actorOffsets) {
    if (trials.neutral.empty())
        return "no neutral walk: no trial has the style \"normal\" or \"neutral\" (set the neutral style)";
    std::set<std::string> styles(trials.styles.begin(), trials.styles.end());
    if (!styles.count(trials.neutral)) return "no usable trial has the neutral style \"" + trials.neutral + "\"";
    if (styles.size() < 2) return "only the neutral style \"" + trials.neutral + "\" is present: no emotion to model";
    if (actorOffsets &&
        std::any_of(trials.actors.begin(), trials.actors.end(), [](const std::string& a) { return a.empty(); }))
        return "actor offsets need an actor in every file name (<actor>_<style>_<take>)";
    return "";
}

// The emotion model's features with each style's own delays (styleGram), and the same changes
// measured on the rows of X.
void styleAmplitudes(AnalysisResult& result) {
    const Dataset& d = result.dataset;
    const SeparationResult& s = result.separation;
    const EmotionTrials& e = result.emotionTrials;
    const int n = s.sources.count(), dofs = static_cast<int>(d.dofs.size()), sampleCount = d.sampleCount(),
              features = dofs * n;
    // Per style (neutral first, then the model's styles) and DoF, the augmented Gram matrix of the
    // style's samples with their own delays and their deviations from the style's mean weights.
    const EmotionModel& model = result.emotion.model;
    std::vector<std::string> styleOrder{e.neutral};
    styleOrder.insert(styleOrder.end(), model.styles.begin(), model.styles.end());
    const std::size_t K = styleOrder.size();
    std::vector<int> styleOf;
    std::vector<int> styleSamples(K, 0);
    Eigen::MatrixXd styleMean = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(K), features);
    for (int sample = 0; sample < sampleCount; ++sample) {
        const auto k = static_cast<int>(
            std::find(styleOrder.begin(), styleOrder.end(), e.styles[static_cast<std::size_t>(sample)]) -
            styleOrder.begin());
        styleOf.push_back(k);
        ++styleSamples[static_cast<std::size_t>(k)];
        styleMean.row(k) += e.weights.row(sample);
    }
    for (std::size_t k = 0; k < K; ++k) styleMean.row(static_cast<Eigen::Index>(k)) /= styleSamples[k];
    result.styleGram.assign(
        K, std::vector<Eigen::MatrixXd>(static_cast<std::size_t>(dofs), Eigen::MatrixXd::Zero(n + 1, n + 1)));
    for (int sample = 0; sample < sampleCount; ++sample) {
        const int k = styleOf[static_cast<std::size_t>(sample)];
        for (int dof = 0; dof < dofs; ++dof) {
            const Eigen::MatrixXd G =
                delayedSourceGram(s.sources, result.sampleDelays.row(sample).segment(dof * n, n).transpose());
            const Eigen::VectorXd delta =
                (e.weights.row(sample).segment(dof * n, n) - styleMean.row(k).segment(dof * n, n)).transpose();
            Eigen::MatrixXd& M = result.styleGram[static_cast<std::size_t>(k)][static_cast<std::size_t>(dof)];
            M.topLeftCorner(n, n) += G;
            M.topRightCorner(n, 1) += G * delta;
            M(n, n) += delta.dot(G * delta);
        }
    }
    for (std::size_t k = 0; k < K; ++k)
        for (Eigen::MatrixXd& M : result.styleGram[k]) {
            M /= styleSamples[k];
            M.bottomLeftCorner(1, n) = M.topRightCorner(n, 1).transpose();
        }
    result.gram.clear();
    for (const Eigen::MatrixXd& M : result.styleGram[0]) result.gram.push_back(M.topLeftCorner(n, n));
    const std::vector<std::string> names = result.dofNames();
    result.features = emotionFeatures(model, names, result.styleGram);
    // The same change measured on the data: mean square of the style's mean-removed rows.
    Eigen::MatrixXd rowEnergy = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(K), dofs);
    for (int sample = 0; sample < sampleCount; ++sample)
        for (int dof = 0; dof < dofs; ++dof) {
            const Eigen::RowVectorXd row = d.X.row(d.row(sample, dof));
            rowEnergy(styleOf[static_cast<std::size_t>(sample)], dof) += (row.array() - row.mean()).square().mean();
        }
    for (std::size_t k = 0; k < K; ++k) rowEnergy.row(static_cast<Eigen::Index>(k)) /= styleSamples[k];
    for (std::size_t k = 1; k < K; ++k)
        for (DofEffect& effect : result.features[k - 1].dofs)
            if (rowEnergy(0, effect.dof) > 0)
                effect.measuredChangePercent =
                    100 *
                    (std::sqrt(rowEnergy(static_cast<Eigen::Index>(k), effect.dof) / rowEnergy(0, effect.dof)) - 1);
    result.featureDescription = describeEmotionFeatures(result.features, names);
    styleWarnings(result);
}

}  // namespace

const char* analysisStageName(AnalysisStage stage) {
    switch (stage) {
        case AnalysisStage::Dataset:
            return "dataset";
        case AnalysisStage::Separation:
            return "separation";
        case AnalysisStage::Comparison:
            return "comparison";
        case AnalysisStage::EmotionModel:
            return "emotion model";
    }
    return "unknown";
}

std::vector<std::string> AnalysisResult::dofNames() const {
    std::vector<std::string> names;
    for (const DegreeOfFreedom& d : dataset.dofs) names.push_back(d.name());
    return names;
}

void checkMatrixSize(std::size_t rows, std::size_t samples, std::size_t limit) {
    if (limit == 0 || samples == 0 || rows <= limit / samples) return;
    throw AnalysisTooLarge("the data matrix would have " + withThousands(rows) + " rows x " + withThousands(samples) +
                           " samples = " + withThousands(rows * samples) + " values; the limit is " +
                           withThousands(limit) + " values (" + withThousands(limit / samples) + " rows of " +
                           withThousands(samples) +
                           " samples), set so the browser's memory suffices: use fewer files, fewer DoFs, fewer "
                           "samples, or one cycle per file, or the command-line tool");
}

Eigen::MatrixXd delayedSourceGram(const SourceSignals& sources, const Eigen::VectorXd& delays) {
    const int n = sources.count(), P = sources.period;
    if (delays.size() != n) throw std::invalid_argument("delayedSourceGram: one delay per source is needed");
    // The product of two sources has harmonics below 2 * bandLimit < period, so the mean over the
    // period's samples is the exact mean over the continuous cycle.
    Eigen::MatrixXd values(n, P);
    for (int j = 0; j < n; ++j)
        for (int t = 0; t < P; ++t) values(j, t) = sources.value(j, t - delays[j]);
    return values * values.transpose() / P;
}

SeparationResult separationOf(const Dataset& data, const AnalysisOptions& options) {
    SeparationOptions separation = options.separation;
    if (data.selection == CycleSelection::WholeClip) separation.periodic = false;  // a clip does not wrap around
    return options.restartFits.empty() ? separate(data.X, separation)
                                       : separateRestarts(data.X, separation, options.restartFits);
}

FitEmotionTrials emotionTrialsOf(const Dataset& d, const SeparationResult& s, bool actorOffsets) {
    FitEmotionTrials out;
    // Per sample: the DoFs x sources block of weights and delays, flattened row-major.
    EmotionTrials& e = out.trials;
    const int n = s.sources.count(), dofs = static_cast<int>(d.dofs.size());
    const int sampleCount = d.sampleCount(), features = dofs * n;
    e.dofs = dofs;
    e.sources = n;
    e.weights.resize(sampleCount, features);
    out.delays.resize(sampleCount, features);
    for (int sample = 0; sample < sampleCount; ++sample) {
        for (int dof = 0; dof < dofs; ++dof)
            for (int j = 0; j < n; ++j) {
                e.weights(sample, dof * n + j) = s.weights(d.row(sample, dof), j);
                out.delays(sample, dof * n + j) = s.delays(d.row(sample, dof), j);
            }
        const TrialSummary& t = d.trials[static_cast<std::size_t>(d.sampleTrial[static_cast<std::size_t>(sample)])];
        e.styles.push_back(t.label.style);
        e.actors.push_back(t.label.actor);
        e.folds.push_back(t.name);
    }
    // The neutral label as the files spell it (the dataset finds "normal"/"neutral" in any case).
    for (const std::string& style : e.styles)
        if (!d.neutralStyle.empty() && lower(style) == lower(d.neutralStyle)) {
            e.neutral = style;
            break;
        }
    if (e.neutral.empty()) e.neutral = d.neutralStyle;
    if (!actorOffsets) e.actors.clear();
    out.blocker = emotionBlocker(e, actorOffsets);
    return out;
}

AnalysisResult analyse(const std::vector<TrialInput>& trials, const AnalysisOptions& options) {
    AnalysisResult result;
    const std::size_t dofCount = options.dataset.dofs.size(),
                      samples = static_cast<std::size_t>(std::max(0, options.dataset.samples));
    // One sample per file, known before any work; every-cycle data is checked once it is cut.
    if (options.dataset.selection != CycleSelection::Every)
        checkMatrixSize(trials.size() * dofCount, samples, options.maxMatrixValues);

    announce(options, AnalysisStage::Dataset);
    result.dataset = options.builtDataset ? *options.builtDataset : buildDataset(trials, options.dataset);
    const Dataset& d = result.dataset;
    if (d.X.rows() == 0) {
        std::string reasons;
        for (const TrialSummary& t : d.trials) reasons += "\n  " + t.name + ": " + t.reason;
        throw std::invalid_argument("no usable trial: nothing to analyse" + reasons);
    }
    checkMatrixSize(static_cast<std::size_t>(d.X.rows()), static_cast<std::size_t>(d.X.cols()),
                    options.maxMatrixValues);

    announce(options, AnalysisStage::Separation);
    result.separation = separationOf(d, options);
    const SeparationResult& s = result.separation;
    if (s.stopReason == StopReason::Cancelled) {
        result.cancelled = true;
        return result;
    }

    announce(options, AnalysisStage::Comparison);
    const int n = s.sources.count(), dofs = static_cast<int>(d.dofs.size()),
              trialCount = static_cast<int>(d.trials.size());
    result.pca = pca(d.X, std::min<int>(n, static_cast<int>(std::min(d.X.rows(), d.X.cols()))));
    result.pcaVaf = result.pca.vaf;
    std::vector<int> dofLabel, trialLabel;
    for (const RowLabel& r : d.rows) {
        dofLabel.push_back(r.dof);
        trialLabel.push_back(r.trial);
    }
    const Eigen::MatrixXd pcaReconstruction = result.pca.reconstruction();
    result.vafPerDof = withNaNForEmpty(vafByLabel(d.X, s.reconstruction, dofLabel), dofLabel, dofs);
    result.vafPerTrial = withNaNForEmpty(vafByLabel(d.X, s.reconstruction, trialLabel), trialLabel, trialCount);
    result.pcaVafPerDof = withNaNForEmpty(vafByLabel(d.X, pcaReconstruction, dofLabel), dofLabel, dofs);
    result.pcaVafPerTrial = withNaNForEmpty(vafByLabel(d.X, pcaReconstruction, trialLabel), trialLabel, trialCount);

    FitEmotionTrials e = emotionTrialsOf(d, s, options.emotion.actorOffsets);
    result.emotionTrials = std::move(e.trials);
    result.sampleDelays = std::move(e.delays);
    if (!options.fitEmotions) {
        result.emotionReason = "the emotion model was not requested";
        return result;
    }
    result.emotionReason = e.blocker;
    if (!result.emotionReason.empty()) return result;

    announce(options, AnalysisStage::EmotionModel);
    const EmotionTrials& fitted = result.emotionTrials;
    result.emotion = fitEmotionModel(fitted, options.emotion);
    result.emotionFitted = true;
    result.delays = delayStatistics(result.sampleDelays, s.period, fitted.styles, fitted.neutral, n, fitted.weights,
                                    options.delayWeightFraction);
    styleAmplitudes(result);
    return result;
}

}  // namespace anechoic
