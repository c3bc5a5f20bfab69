#include "emotion_model.hpp"

#include "lasso.hpp"
#include "parallel_for.hpp"
#include "portable_math.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <numeric>
#include <stdexcept>

namespace anechoic {

namespace {

constexpr double kTwoPi = 2 * portable::kPi;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

// Labels numbered by first appearance, `first` (when given) taking number 0.
std::vector<int> numberLabels(const std::vector<std::string>& labels, const std::string* first,
                              std::vector<std::string>& names) {
    std::map<std::string, int> index;
    if (first) {
        index[*first] = 0;
        names.push_back(*first);
    }
    std::vector<int> numbers;
    numbers.reserve(labels.size());
    for (const std::string& label : labels) {
        auto found = index.find(label);
        if (found == index.end()) {
            found = index.emplace(label, static_cast<int>(names.size())).first;
            names.push_back(label);
        }
        numbers.push_back(found->second);
    }
    return numbers;
}

// The trials as a one-hot design: group (actor or the single group) and style per trial, and
// the cell statistics of every feature.
struct Design {
    int trials = 0, features = 0, groups = 1, styles = 0;  // styles includes neutral (index 0)
    std::vector<int> group, style;
    std::vector<std::string> styleNames, actorNames;
    std::vector<OneHotCells> cells;  // per feature
    bool actorOffsets = false;
};

Design makeDesign(const EmotionTrials& trials, const EmotionModelOptions& options) {
    const auto R = static_cast<std::size_t>(trials.weights.rows());
    if (R == 0) throw std::invalid_argument("emotion model: no trials");
    if (trials.dofs <= 0 || trials.sources <= 0 ||
        trials.weights.cols() != static_cast<Eigen::Index>(trials.dofs) * trials.sources)
        throw std::invalid_argument("emotion model: weights have " + std::to_string(trials.weights.cols()) +
                                    " columns, expected dofs x sources = " + std::to_string(trials.dofs) + " x " +
                                    std::to_string(trials.sources));
    if (trials.styles.size() != R)
        throw std::invalid_argument("emotion model: " + std::to_string(trials.styles.size()) + " style labels for " +
                                    std::to_string(R) + " trials");
    for (Eigen::Index r = 0; r < trials.weights.rows(); ++r)
        for (Eigen::Index p = 0; p < trials.weights.cols(); ++p)
            if (!std::isfinite(trials.weights(r, p)))
                throw std::invalid_argument("emotion model: weight " + std::to_string(p) + " of trial " +
                                            std::to_string(r) + " is not a finite number");
    if (std::find(trials.styles.begin(), trials.styles.end(), trials.neutral) == trials.styles.end())
        throw std::invalid_argument("emotion model: no trial has the neutral style '" + trials.neutral + "'");
    if (!(options.gamma < 0 || std::isfinite(options.gamma)))
        throw std::invalid_argument("emotion model: gamma must be finite (or negative for cross-validation)");
    if (options.pathLength < 1 || !(options.pathMinRatio > 0 && options.pathMinRatio < 1))
        throw std::invalid_argument("emotion model: the path needs pathLength >= 1 and 0 < pathMinRatio < 1");
    if (options.maxSweeps < 1 || !(options.tolerance > 0))
        throw std::invalid_argument("emotion model: coordinate descent needs maxSweeps >= 1 and tolerance > 0");

    Design design;
    design.trials = static_cast<int>(R);
    design.features = static_cast<int>(trials.weights.cols());
    design.style = numberLabels(trials.styles, &trials.neutral, design.styleNames);
    design.styles = static_cast<int>(design.styleNames.size());
    design.actorOffsets = options.actorOffsets;
    if (!trials.folds.empty() && trials.folds.size() != R)
        throw std::invalid_argument("emotion model: " + std::to_string(trials.folds.size()) + " fold labels for " +
                                    std::to_string(R) + " trials");
    if (options.actorOffsets) {
        if (trials.actors.size() != R)
            throw std::invalid_argument("emotion model: actor offsets need one actor label per trial, got " +
                                        std::to_string(trials.actors.size()) + " for " + std::to_string(R) + " trials");
        design.group = numberLabels(trials.actors, nullptr, design.actorNames);
        design.groups = static_cast<int>(design.actorNames.size());
    } else {
        design.group.assign(R, 0);
    }
    OneHotCells empty{Eigen::MatrixXd::Zero(design.groups, design.styles),
                      Eigen::MatrixXd::Zero(design.groups, design.styles)};
    for (std::size_t r = 0; r < R; ++r) empty.count(design.group[r], design.style[r]) += 1;
    design.cells.assign(static_cast<std::size_t>(design.features), empty);
    for (int p = 0; p < design.features; ++p)
        for (std::size_t r = 0; r < R; ++r)
            design.cells[p].sum(design.group[r], design.style[r]) += trials.weights(r, p);
    return design;
}

struct FeatureFits {
    std::vector<OneHotLassoSolution> solutions;  // per feature
};

// Relaxed lasso, referenced to the neutral walks: the entries the penalty kept are refitted
// without it on the neutral trials and the trials of the kept styles. The trials of a style
// whose entry is 0 are left out of the refit rather than pooled into a_0 (as a plain refit on
// the support would): a_0 stays the neutral walk (one group: the neutral mean exactly, and
// C_k = m_k - a_0), so a dropped style cannot pull a_0 and with it every other style's effect.
// Unpenalised problem: closed form, or descent from the penalised solution.
OneHotLassoSolution relaxedRefit(const OneHotCells& cells, const OneHotLassoSolution& penalised,
                                 const std::vector<bool>& keep, bool actorOffsets,
                                 const CoordinateDescentOptions& descent) {
    const int S = cells.styles();
    std::vector<int> column(static_cast<std::size_t>(S), -1);
    column[0] = 0;
    int kept = 1;
    for (int k = 1; k < S; ++k)
        if (keep[k]) column[k] = kept++;
    OneHotCells reduced{Eigen::MatrixXd::Zero(cells.groups(), kept), Eigen::MatrixXd::Zero(cells.groups(), kept)};
    OneHotLassoSolution start;
    start.effects = Eigen::VectorXd::Zero(kept);
    for (int k = 0; k < S; ++k) {
        if (column[k] < 0) continue;
        reduced.count.col(column[k]) = cells.count.col(k);
        reduced.sum.col(column[k]) = cells.sum.col(k);
        if (column[k] > 0) start.effects[column[k]] = penalised.effects[k];
    }
    const OneHotLassoSolution refit =
        actorOffsets ? solveByCoordinateDescent(reduced, 0.0, descent, start) : solveSingleGroup(reduced, 0.0);
    Eigen::VectorXd effects = Eigen::VectorXd::Zero(S);
    for (int k = 1; k < S; ++k)
        if (column[k] > 0) effects[k] = refit.effects[column[k]];
    return OneHotLassoSolution{refit.intercepts, effects, refit.sweeps, refit.converged};
}

// The unit of selection is the (style, DoF) effect, the amplitude a reader quotes: when the
// lasso keeps any source entry of a DoF in a style, all of that DoF's entries are refitted for
// it (a DoF's sources are correlated and trade against each other, so refitting only some of
// them would misstate its amplitude).
FeatureFits relaxAll(const Design& design, const std::vector<OneHotCells>& cells, const FeatureFits& penalised,
                     const EmotionModelOptions& options, int sources) {
    FeatureFits out;
    const CoordinateDescentOptions descent{options.tolerance, options.maxSweeps};
    for (std::size_t p = 0; p < cells.size(); ++p) {
        const std::size_t first = p - p % static_cast<std::size_t>(sources);
        std::vector<bool> keep(static_cast<std::size_t>(design.styles), false);
        for (int k = 1; k < design.styles; ++k)
            for (std::size_t q = first; q < first + static_cast<std::size_t>(sources); ++q)
                if (penalised.solutions[q].effects[k] != 0) keep[static_cast<std::size_t>(k)] = true;
        out.solutions.push_back(relaxedRefit(cells[p], penalised.solutions[p], keep, design.actorOffsets, descent));
    }
    return out;
}

FeatureFits solveAll(const Design& design, const std::vector<OneHotCells>& cells, double gamma,
                     const EmotionModelOptions& options, const FeatureFits* warm) {
    FeatureFits fits;
    fits.solutions.reserve(cells.size());
    const CoordinateDescentOptions descent{options.tolerance, options.maxSweeps};
    for (std::size_t p = 0; p < cells.size(); ++p) {
        if (design.actorOffsets)
            fits.solutions.push_back(
                solveByCoordinateDescent(cells[p], gamma, descent, warm ? warm->solutions[p] : OneHotLassoSolution{}));
        else
            fits.solutions.push_back(solveSingleGroup(cells[p], gamma));
    }
    return fits;
}

EmotionModel assemble(const Design& design, const EmotionTrials& trials, const FeatureFits& fits, double gamma) {
    EmotionModel model;
    model.neutral = trials.neutral;
    model.styles.assign(design.styleNames.begin() + 1, design.styleNames.end());
    model.actors = design.actorNames;
    model.dofs = trials.dofs;
    model.sources = trials.sources;
    model.gamma = gamma;
    const Eigen::VectorXd styleCounts = design.cells[0].count.colwise().sum().transpose();
    const Eigen::VectorXd groupCounts = design.cells[0].count.rowwise().sum();
    for (int k = 0; k < design.styles; ++k) model.trialsPerStyle.push_back(static_cast<int>(styleCounts[k]));
    const int K = design.styles - 1;
    model.neutralWeights.resize(design.features);
    model.styleEffects.resize(design.features, K);
    model.actorOffsets.resize(design.features, design.actorOffsets ? design.groups : 0);
    for (int p = 0; p < design.features; ++p) {
        const OneHotLassoSolution& s = fits.solutions[p];
        // a_0: the trial-weighted mean of the intercepts, so sum_g n_g b_g = 0.
        const double a0 = groupCounts.dot(s.intercepts) / groupCounts.sum();
        model.neutralWeights[p] = a0;
        for (int k = 0; k < K; ++k) model.styleEffects(p, k) = s.effects[k + 1];
        if (design.actorOffsets)
            for (int g = 0; g < design.groups; ++g) model.actorOffsets(p, g) = s.intercepts[g] - a0;
    }
    return model;
}

EmotionSolverReport report(const Design& design, const std::vector<OneHotCells>& cells, const FeatureFits& fits,
                           double gamma, double gammaMaxValue) {
    EmotionSolverReport out;
    out.solver = design.actorOffsets ? EmotionSolver::CoordinateDescent : EmotionSolver::ClosedForm;
    int unconverged = 0;
    for (std::size_t p = 0; p < cells.size(); ++p) {
        out.maxSweeps = std::max(out.maxSweeps, fits.solutions[p].sweeps);
        if (!fits.solutions[p].converged) ++unconverged;
        out.maxKktViolation = std::max(out.maxKktViolation, kktViolation(cells[p], gamma, fits.solutions[p]));
    }
    if (gammaMaxValue > 0) out.maxKktViolation /= gammaMaxValue;
    out.converged = unconverged == 0;
    if (!design.actorOffsets)
        out.stopReason = "closed form";
    else if (out.converged)
        out.stopReason = "converged (at most " + std::to_string(out.maxSweeps) + " sweeps per feature)";
    else
        out.stopReason = "iteration limit (" + std::to_string(unconverged) + " of " + std::to_string(cells.size()) +
                         " features stopped at " + std::to_string(out.maxSweeps) + " sweeps)";
    return out;
}

}  // namespace

const char* emotionSolverName(EmotionSolver solver) {
    return solver == EmotionSolver::ClosedForm ? "closed form" : "coordinate descent";
}

Eigen::VectorXd EmotionModel::weightsFor(const Eigen::VectorXd& styleCode) const {
    if (styleCode.size() != styleEffects.cols())
        throw std::invalid_argument("emotion model: the style code has " + std::to_string(styleCode.size()) +
                                    " values, the model has " + std::to_string(styleEffects.cols()) +
                                    " non-neutral styles");
    return neutralWeights + styleEffects * styleCode;
}

int EmotionModel::nonZeroCount() const { return static_cast<int>((styleEffects.array() != 0).count()); }

int EmotionModel::styleIndex(const std::string& style) const {
    const auto found = std::find(styles.begin(), styles.end(), style);
    return found == styles.end() ? -1 : static_cast<int>(found - styles.begin());
}

namespace {

// The gammas of the path, descending: gammaMax (C = 0) down to pathMinRatio * gammaMax, log-spaced.
std::vector<double> gammaPath(const Design& design, const EmotionModelOptions& options, double& gammaMax) {
    gammaMax = 0;
    for (const OneHotCells& c : design.cells) gammaMax = std::max(gammaMax, anechoic::gammaMax(c));
    std::vector<double> gammas;
    if (gammaMax > 0)
        for (int i = 0; i < options.pathLength; ++i)
            gammas.push_back(gammaMax *
                             (options.pathLength == 1
                                  ? 1.0
                                  : std::pow(options.pathMinRatio, static_cast<double>(i) / (options.pathLength - 1))));
    else
        gammas.push_back(0.0);  // every style mean equals the pooled mean: C = 0 at any gamma
    return gammas;
}

// The cross-validation's folds: one trial each, or the trials sharing a fold label.
std::vector<std::vector<int>> cvFoldsOf(const Design& design, const EmotionTrials& trials) {
    if (design.trials < 3)
        throw std::invalid_argument("emotion model: cross-validation needs at least 3 trials, got " +
                                    std::to_string(design.trials));
    std::vector<std::vector<int>> folds;
    if (trials.folds.empty()) {
        for (int r = 0; r < design.trials; ++r) folds.push_back({r});
    } else {
        std::vector<std::string> names;
        const std::vector<int> fold = numberLabels(trials.folds, nullptr, names);
        folds.resize(names.size());
        for (int r = 0; r < design.trials; ++r) folds[fold[r]].push_back(r);
    }
    if (folds.size() < 2) throw std::invalid_argument("emotion model: cross-validation needs at least 2 folds");
    return folds;
}

// Folds first..first + count - 1 left out in turn: each fold's trials removed from the design's
// cells (a fresh copy per fold, so a fold's result does not depend on which folds ran before it),
// the path fitted, the left-out trials predicted at every gamma.
EmotionCvFolds foldErrors(const Design& design, const EmotionTrials& trials, const EmotionModelOptions& options,
                          const std::vector<double>& gammas, const std::vector<std::vector<int>>& folds, int first,
                          int count) {
    EmotionCvFolds out;
    out.first = first;
    out.count = count;
    const int L = static_cast<int>(gammas.size());
    out.squaredError = Eigen::MatrixXd::Zero(L, design.trials);
    for (int f = first; f < first + count; ++f) {
        const std::vector<int>& fold = folds[static_cast<std::size_t>(f)];
        std::vector<OneHotCells> cells = design.cells;
        for (int r : fold)
            for (int p = 0; p < design.features; ++p) {
                cells[p].count(design.group[r], design.style[r]) -= 1;
                cells[p].sum(design.group[r], design.style[r]) -= trials.weights(r, p);
            }
        FeatureFits previousFit;
        for (int i = 0; i < L; ++i) {
            FeatureFits fits = solveAll(design, cells, gammas[i], options, i > 0 ? &previousFit : nullptr);
            for (int p = 0; p < design.features; ++p)
                if (!fits.solutions[p].converged) ++out.unconvergedSolves;
            for (int r : fold) {
                double error = 0;
                for (int p = 0; p < design.features; ++p) {
                    const OneHotLassoSolution& x = fits.solutions[p];
                    const double e = trials.weights(r, p) - x.intercepts[design.group[r]] - x.effects[design.style[r]];
                    error += e * e;
                }
                out.squaredError(i, r) = error;
            }
            previousFit = std::move(fits);
        }
    }
    return out;
}

// The folds' results joined: options.cvFolds (computed apart, checked to tile the folds once) or,
// without them, every fold computed here on options.threads threads. Each trial's errors come from
// its one fold (the others hold 0 there), so the sum is the same whatever the grouping.
EmotionCvFolds allFoldErrors(const Design& design, const EmotionTrials& trials, const EmotionModelOptions& options,
                             const std::vector<double>& gammas, const std::vector<std::vector<int>>& folds) {
    const int F = static_cast<int>(folds.size()), L = static_cast<int>(gammas.size());
    std::vector<EmotionCvFolds> parts;
    const std::vector<EmotionCvFolds>* given = &options.cvFolds;
    if (options.cvFolds.empty()) {
        const int chunks = std::max(1, std::min(F, options.threads));
        parts.resize(static_cast<std::size_t>(chunks));
        parallelFor(chunks, options.threads, [&](int begin, int end, int) {
            for (int c = begin; c < end; ++c) {
                const int from = static_cast<int>(static_cast<long long>(F) * c / chunks);
                const int to = static_cast<int>(static_cast<long long>(F) * (c + 1) / chunks);
                parts[static_cast<std::size_t>(c)] =
                    foldErrors(design, trials, options, gammas, folds, from, to - from);
            }
        });
        given = &parts;
    }
    std::vector<int> covered(static_cast<std::size_t>(F), 0);
    EmotionCvFolds all;
    all.count = F;
    all.squaredError = Eigen::MatrixXd::Zero(L, design.trials);
    for (const EmotionCvFolds& part : *given) {
        if (part.first < 0 || part.count < 1 || part.first + part.count > F)
            throw std::invalid_argument("emotion model: cross-validation folds " + std::to_string(part.first) + ".." +
                                        std::to_string(part.first + part.count - 1) + " are not among the " +
                                        std::to_string(F) + " folds 0.." + std::to_string(F - 1));
        if (part.squaredError.rows() != L || part.squaredError.cols() != design.trials)
            throw std::invalid_argument(
                "emotion model: the errors of folds " + std::to_string(part.first) + ".." +
                std::to_string(part.first + part.count - 1) + " are " + std::to_string(part.squaredError.rows()) +
                " x " + std::to_string(part.squaredError.cols()) + ", not gammas x trials = " + std::to_string(L) +
                " x " + std::to_string(design.trials));
        for (int f = part.first; f < part.first + part.count; ++f) ++covered[static_cast<std::size_t>(f)];
        all.squaredError += part.squaredError;
        all.unconvergedSolves += part.unconvergedSolves;
    }
    for (int f = 0; f < F; ++f)
        if (covered[static_cast<std::size_t>(f)] != 1)
            throw std::invalid_argument("emotion model: cross-validation fold " + std::to_string(f) + " is given " +
                                        std::to_string(covered[static_cast<std::size_t>(f)]) + " times, not once");
    return all;
}

}  // namespace

int emotionCvFoldCount(const EmotionTrials& trials, const EmotionModelOptions& options) {
    return static_cast<int>(cvFoldsOf(makeDesign(trials, options), trials).size());
}

EmotionCvFolds emotionCvFolds(const EmotionTrials& trials, const EmotionModelOptions& options, int first, int count) {
    const Design design = makeDesign(trials, options);
    const std::vector<std::vector<int>> folds = cvFoldsOf(design, trials);
    const int F = static_cast<int>(folds.size());
    if (first < 0 || count < 1 || first + count > F)
        throw std::invalid_argument("emotionCvFolds: folds " + std::to_string(first) + ".." +
                                    std::to_string(first + count - 1) + " are not among the " + std::to_string(F) +
                                    " folds 0.." + std::to_string(F - 1));
    double gammaMax = 0;
    return foldErrors(design, trials, options, gammaPath(design, options, gammaMax), folds, first, count);
}

EmotionFit fitEmotionModel(const EmotionTrials& trials, const EmotionModelOptions& options) {
    const Design design = makeDesign(trials, options);
    const bool crossValidate = options.gamma < 0;
    const std::vector<std::vector<int>> folds =
        crossValidate ? cvFoldsOf(design, trials) : std::vector<std::vector<int>>();

    EmotionFit fit;
    fit.crossValidated = crossValidate;
    EmotionPath& path = fit.path;
    path.gammas = gammaPath(design, options, path.gammaMax);
    const int L = static_cast<int>(path.gammas.size());

    // The path on all trials, each gamma warm-started from the previous (larger) one.
    FeatureFits previous;
    for (int i = 0; i < L; ++i) {
        FeatureFits fits = solveAll(design, design.cells, path.gammas[i], options, i > 0 ? &previous : nullptr);
        const EmotionModel m = assemble(design, trials, fits, path.gammas[i]);
        const EmotionModel relaxed =
            options.relaxed ? assemble(design, trials, relaxAll(design, design.cells, fits, options, trials.sources), 0)
                            : m;
        path.styleEffects.push_back(relaxed.styleEffects);
        path.neutralWeights.push_back(relaxed.neutralWeights);
        path.penalisedEffects.push_back(m.styleEffects);
        path.penalisedNeutralWeights.push_back(m.neutralWeights);
        path.nonZeroCounts.push_back(m.nonZeroCount());
        previous = std::move(fits);
    }

    if (crossValidate) {
        const EmotionCvFolds cv = allFoldErrors(design, trials, options, path.gammas, folds);
        const Eigen::MatrixXd& squaredError = cv.squaredError;
        path.cvUnconvergedSolves = cv.unconvergedSolves;
        for (int i = 0; i < L; ++i) {
            const double mean = squaredError.row(i).mean();
            const double variance = (squaredError.row(i).array() - mean).square().sum() / (design.trials - 1);
            path.cvError.push_back(mean);
            path.cvStandardError.push_back(std::sqrt(variance / design.trials));
        }
        path.minimumIndex =
            static_cast<int>(std::min_element(path.cvError.begin(), path.cvError.end()) - path.cvError.begin());
        const double bound = path.cvError[path.minimumIndex] + path.cvStandardError[path.minimumIndex];
        path.oneStandardErrorIndex = path.minimumIndex;
        for (int i = 0; i < path.minimumIndex; ++i)
            if (path.cvError[i] <= bound) {
                path.oneStandardErrorIndex = i;
                break;
            }
        path.selectedIndex =
            options.selection == GammaSelection::MinimumError ? path.minimumIndex : path.oneStandardErrorIndex;
    }

    const double gamma = crossValidate ? path.gammas[path.selectedIndex] : options.gamma;
    const FeatureFits fits = solveAll(design, design.cells, gamma, options, nullptr);
    const EmotionModel penalised = assemble(design, trials, fits, gamma);
    fit.model = options.relaxed
                    ? assemble(design, trials, relaxAll(design, design.cells, fits, options, trials.sources), gamma)
                    : penalised;
    fit.model.penalisedEffects = penalised.styleEffects;
    fit.model.penalisedNeutralWeights = penalised.neutralWeights;
    fit.model.relaxed = options.relaxed;
    fit.solver = report(design, design.cells, fits, gamma, path.gammaMax);
    return fit;
}

// ---- readable features ------------------------------------------------------------------------

std::vector<StyleFeatures> emotionFeatures(const EmotionModel& model, const std::vector<std::string>& dofNames,
                                           const std::vector<Eigen::MatrixXd>& gram) {
    return emotionFeatures(model, dofNames, std::vector<std::vector<Eigen::MatrixXd>>(model.styles.size() + 1, gram));
}

std::vector<StyleFeatures> emotionFeatures(const EmotionModel& model, const std::vector<std::string>& dofNames,
                                           const std::vector<std::vector<Eigen::MatrixXd>>& styleGram) {
    const int D = model.dofs, n = model.sources;
    if (static_cast<int>(dofNames.size()) != D)
        throw std::invalid_argument("emotion features: " + std::to_string(dofNames.size()) + " DoF names for " +
                                    std::to_string(D) + " DoFs");
    if (styleGram.size() != model.styles.size() + 1)
        throw std::invalid_argument("emotion features: " + std::to_string(styleGram.size()) +
                                    " sets of Gram matrices for " + std::to_string(model.styles.size() + 1) +
                                    " styles (neutral first)");
    const bool identity = styleGram[0].empty();
    for (const std::vector<Eigen::MatrixXd>& gram : styleGram) {
        if (gram.empty() != identity || (!identity && static_cast<int>(gram.size()) != D))
            throw std::invalid_argument("emotion features: " + std::to_string(gram.size()) + " Gram matrices for " +
                                        std::to_string(D) + " DoFs");
        for (std::size_t d = 0; d < gram.size(); ++d)
            if (gram[d].rows() != gram[d].cols() || (gram[d].rows() != n && gram[d].rows() != n + 1))
                throw std::invalid_argument("emotion features: the Gram matrix of DoF '" + dofNames[d] + "' is not " +
                                            std::to_string(n) + " x " + std::to_string(n) + " or " +
                                            std::to_string(n + 1) + " x " + std::to_string(n + 1));
    }
    auto amplitude = [&](int style, int d, const Eigen::VectorXd& a) {
        double energy = a.squaredNorm();
        if (!identity) {
            const Eigen::MatrixXd& G = styleGram[style][d];
            Eigen::VectorXd v = Eigen::VectorXd::Ones(G.rows());  // [a; 1] for the augmented form
            v.head(n) = a;
            energy = v.dot(G * v);
        }
        return std::sqrt(std::max(0.0, energy));
    };
    std::vector<StyleFeatures> out;
    for (int k = 0; k < static_cast<int>(model.styles.size()); ++k) {
        StyleFeatures style{model.styles[k], {}, {}};
        for (int d = 0; d < D; ++d) {
            DofEffect e;
            e.dof = d;
            const Eigen::VectorXd a0 = model.neutralWeights.segment(d * n, n);
            e.sourceEffects = model.styleEffects.col(k).segment(d * n, n);
            e.neutralAmplitude = amplitude(0, d, a0);
            e.styleAmplitude = amplitude(k + 1, d, a0 + e.sourceEffects);
            e.changeDegrees = e.styleAmplitude - e.neutralAmplitude;
            e.changePercent = e.neutralAmplitude > 0 ? 100 * e.changeDegrees / e.neutralAmplitude : kNaN;
            e.sourceChangePercent.resize(n);
            for (int j = 0; j < n; ++j) {
                const bool zero = e.sourceEffects[j] == 0;
                e.sourceZero.push_back(zero);
                if (!zero) e.zero = false;
                e.sourceChangePercent[j] = a0[j] != 0 ? 100 * e.sourceEffects[j] / a0[j] : (zero ? 0.0 : kNaN);
            }
            e.sign = e.zero ? 0 : (e.changeDegrees > 0) - (e.changeDegrees < 0);
            style.dofs.push_back(std::move(e));
        }
        out.push_back(std::move(style));
    }
    return out;
}

std::vector<std::string> describeEmotionFeatures(const std::vector<StyleFeatures>& features,
                                                 const std::vector<std::string>& dofNames) {
    std::vector<std::string> lines;
    for (const StyleFeatures& style : features) {
        std::vector<const DofEffect*> changed;
        for (const DofEffect& e : style.dofs) {
            if (e.dof < 0 || e.dof >= static_cast<int>(dofNames.size()))
                throw std::invalid_argument("emotion features: DoF " + std::to_string(e.dof) + " has no name");
            if (!e.zero) changed.push_back(&e);
        }
        std::stable_sort(changed.begin(), changed.end(), [](const DofEffect* a, const DofEffect* b) {
            return std::abs(a->changeDegrees) > std::abs(b->changeDegrees);
        });
        std::string line = style.style + ":";
        if (changed.empty()) line += " no change";
        for (std::size_t i = 0; i < changed.size(); ++i) {
            const DofEffect& e = *changed[i];
            char text[160];
            if (std::isfinite(e.changePercent))  // one decimal below 10%, so small changes do not read as "+0%"
                std::snprintf(text, sizeof text,
                              std::abs(e.changePercent) < 9.95 ? " amplitude %+.1f%% (%+.2f\u00b0)"
                                                               : " amplitude %+.0f%% (%+.1f\u00b0)",
                              e.changePercent, e.changeDegrees);
            else
                std::snprintf(text, sizeof text, " amplitude %+.1f\u00b0 (from zero)", e.changeDegrees);
            line += (i ? ", " : " ") + dofNames[e.dof] + text;
        }
        lines.push_back(line);
    }
    return lines;
}

// ---- delays per style ---------------------------------------------------------------------------

namespace {

double circularSpread(double meanResultantLength) {
    const double r = std::clamp(meanResultantLength, 1e-300, 1.0);
    return std::sqrt(-2 * std::log(r));
}

double median(std::vector<double> values) {
    if (values.empty()) return kNaN;
    std::sort(values.begin(), values.end());
    const std::size_t h = values.size() / 2;
    return values.size() % 2 ? values[h] : 0.5 * (values[h - 1] + values[h]);
}

}  // namespace

DelayStatistics delayStatistics(const Eigen::MatrixXd& delays, double period, const std::vector<std::string>& styles,
                                const std::string& neutral, int sources, const Eigen::MatrixXd& weights,
                                double weightFraction) {
    const Eigen::Index R = delays.rows(), P = delays.cols();
    if (!(period > 0) || !std::isfinite(period))
        throw std::invalid_argument("delay statistics: the period must be > 0");
    if (R == 0 || static_cast<Eigen::Index>(styles.size()) != R)
        throw std::invalid_argument("delay statistics: " + std::to_string(styles.size()) + " style labels for " +
                                    std::to_string(R) + " trials");
    if (sources <= 0 || P % sources != 0)
        throw std::invalid_argument("delay statistics: " + std::to_string(P) + " features is not a multiple of " +
                                    std::to_string(sources) + " sources");
    if (weights.size() != 0 && (weights.rows() != R || weights.cols() != P))
        throw std::invalid_argument("delay statistics: weights and delays differ in shape");
    if (!delays.allFinite()) throw std::invalid_argument("delay statistics: a delay is not a finite number");
    if (std::find(styles.begin(), styles.end(), neutral) == styles.end())
        throw std::invalid_argument("delay statistics: no trial has the neutral style '" + neutral + "'");

    std::vector<std::string> names;
    const std::vector<int> style = numberLabels(styles, &neutral, names);
    const int S = static_cast<int>(names.size());
    const double toAngle = kTwoPi / period;
    DelayStatistics out;
    out.period = period;
    Eigen::MatrixXd cosSum = Eigen::MatrixXd::Zero(S, P), sinSum = Eigen::MatrixXd::Zero(S, P);
    std::vector<int> counts(S, 0);
    for (Eigen::Index r = 0; r < R; ++r) {
        ++counts[style[r]];
        for (Eigen::Index p = 0; p < P; ++p) {
            cosSum(style[r], p) += std::cos(toAngle * delays(r, p));
            sinSum(style[r], p) += std::sin(toAngle * delays(r, p));
        }
    }
    Eigen::MatrixXd meanAngle(S, P);
    for (int k = 0; k < S; ++k) {
        StyleDelays d{names[k], counts[k], Eigen::VectorXd(P), Eigen::VectorXd(P)};
        for (Eigen::Index p = 0; p < P; ++p) {
            meanAngle(k, p) = std::atan2(sinSum(k, p), cosSum(k, p));
            d.mean[p] = meanAngle(k, p) / toAngle;
            d.spread[p] =
                counts[k] > 1 ? circularSpread(std::hypot(cosSum(k, p), sinSum(k, p)) / counts[k]) / toAngle : 0.0;
        }
        out.styles.push_back(std::move(d));
    }
    out.betweenStyleSpread.resize(P);
    out.withinStyleSpread.resize(P);
    out.ratio.resize(P);
    for (Eigen::Index p = 0; p < P; ++p) {
        double c = 0, s = 0, pooled = 0;
        int pooledTrials = 0;
        for (int k = 0; k < S; ++k) {
            c += std::cos(meanAngle(k, p));
            s += std::sin(meanAngle(k, p));
            if (counts[k] >= 2) {
                pooled += counts[k] * out.styles[k].spread[p] * out.styles[k].spread[p];
                pooledTrials += counts[k];
            }
        }
        out.betweenStyleSpread[p] = S > 1 ? circularSpread(std::hypot(c, s) / S) / toAngle : 0.0;
        out.withinStyleSpread[p] = pooledTrials > 0 ? std::sqrt(pooled / pooledTrials) : kNaN;
        const double within = out.withinStyleSpread[p], between = out.betweenStyleSpread[p];
        out.ratio[p] = std::isnan(within) ? kNaN
                       : within > 0       ? between / within
                                          : (between > 0 ? std::numeric_limits<double>::infinity() : 0.0);
    }

    out.summarised.assign(static_cast<std::size_t>(P), true);
    if (weights.size() != 0) {
        Eigen::VectorXd typical(P);
        for (Eigen::Index p = 0; p < P; ++p) {
            std::vector<double> magnitudes(static_cast<std::size_t>(R));
            for (Eigen::Index r = 0; r < R; ++r) magnitudes[r] = std::abs(weights(r, p));
            typical[p] = median(magnitudes);
        }
        for (Eigen::Index d = 0; d < P / sources; ++d) {
            const double largest = typical.segment(d * sources, sources).maxCoeff();
            for (int j = 0; j < sources; ++j)
                out.summarised[d * sources + j] = typical[d * sources + j] >= weightFraction * largest;
        }
    }
    std::vector<double> ratios;
    int atMostOne = 0;
    for (Eigen::Index p = 0; p < P; ++p) {
        if (!out.summarised[p]) continue;
        out.largestBetweenSpread = std::max(out.largestBetweenSpread, out.betweenStyleSpread[p]);
        if (std::isnan(out.ratio[p])) continue;
        ratios.push_back(out.ratio[p]);
        if (out.ratio[p] <= 1) ++atMostOne;
    }
    out.medianRatio = median(ratios);
    out.fractionAtMostOne = ratios.empty() ? kNaN : static_cast<double>(atMostOne) / static_cast<double>(ratios.size());
    char text[400];
    if (ratios.empty()) {
        std::snprintf(
            text, sizeof text,
            "Style independence of the delays cannot be judged: no style has two trials, so there is no within-style spread.");
    } else {
        out.styleIndependent = out.medianRatio <= 1;
        std::snprintf(
            text, sizeof text,
            "Delays %s: the between-style spread is at most the within-style spread for %d of %d summarised "
            "features (median ratio %.2f); the largest between-style spread is %.2f samples (%.1f%% of the cycle).",
            out.styleIndependent ? "look style-independent" : "depend on the style", atMostOne,
            static_cast<int>(ratios.size()), out.medianRatio, out.largestBetweenSpread,
            100 * out.largestBetweenSpread / period);
    }
    out.summary = text;
    return out;
}

}  // namespace anechoic
