#include "validation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace anechoic {
namespace {

std::string percent(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.2f%%", 100 * v);
    return text;
}

// The styles in the confusion matrix's order: neutral first, then as they first appear.
std::vector<std::string> styleOrder(const std::vector<std::string>& styles, const std::string& neutral) {
    std::vector<std::string> order;
    if (std::find(styles.begin(), styles.end(), neutral) != styles.end()) order.push_back(neutral);
    for (const std::string& s : styles)
        if (std::find(order.begin(), order.end(), s) == order.end()) order.push_back(s);
    return order;
}

// Each sample of the fold's held-out actor classified by the nearest style mean of the training
// samples, in units of each feature's pooled within-style SD; counts[true][predicted] += 1.
void classifyFold(const FoldWeights& fold, int dofs, int rows, const std::vector<int>& styleOfSample, int styles,
                  Eigen::MatrixXi& counts) {
    const int n = static_cast<int>(fold.trainWeights.cols());
    const int features = dofs * n;
    std::vector<int> trainPos(static_cast<std::size_t>(rows), -1), testPos(static_cast<std::size_t>(rows), -1);
    for (std::size_t i = 0; i < fold.trainRows.size(); ++i)
        trainPos[static_cast<std::size_t>(fold.trainRows[i])] = static_cast<int>(i);
    for (std::size_t i = 0; i < fold.testRows.size(); ++i)
        testPos[static_cast<std::size_t>(fold.testRows[i])] = static_cast<int>(i);
    const auto featuresOf = [&](int sample, const std::vector<int>& pos, const Eigen::MatrixXd& w) {
        Eigen::VectorXd f(features);
        for (int d = 0; d < dofs; ++d)
            for (int j = 0; j < n; ++j) f[d * n + j] = w(pos[static_cast<std::size_t>(sample * dofs + d)], j);
        return f;
    };
    const int samples = rows / dofs;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(features, styles);
    std::vector<int> count(static_cast<std::size_t>(styles), 0);
    std::vector<int> train, test;
    for (int s = 0; s < samples; ++s) {
        if (trainPos[static_cast<std::size_t>(s * dofs)] >= 0) {
            train.push_back(s);
            sum.col(styleOfSample[static_cast<std::size_t>(s)]) += featuresOf(s, trainPos, fold.trainWeights);
            ++count[static_cast<std::size_t>(styleOfSample[static_cast<std::size_t>(s)])];
        } else if (testPos[static_cast<std::size_t>(s * dofs)] >= 0) {
            test.push_back(s);
        }
    }
    Eigen::MatrixXd mean = sum;
    for (int c = 0; c < styles; ++c)
        if (count[static_cast<std::size_t>(c)] > 0) mean.col(c) /= count[static_cast<std::size_t>(c)];
    // Pooled within-style variance; with one sample per style (no within-style spread) the total variance.
    Eigen::VectorXd within = Eigen::VectorXd::Zero(features), overall = Eigen::VectorXd::Zero(features);
    Eigen::VectorXd grand = Eigen::VectorXd::Zero(features);
    for (int s : train) grand += featuresOf(s, trainPos, fold.trainWeights) / static_cast<double>(train.size());
    int present = 0;
    for (int c : count) present += c > 0;
    for (int s : train) {
        const Eigen::VectorXd f = featuresOf(s, trainPos, fold.trainWeights);
        within += (f - mean.col(styleOfSample[static_cast<std::size_t>(s)])).cwiseAbs2();
        overall += (f - grand).cwiseAbs2();
    }
    const int freedom = static_cast<int>(train.size()) - present;
    Eigen::VectorXd variance =
        freedom > 0 ? Eigen::VectorXd(within / freedom)
                    : Eigen::VectorXd(overall / std::max<double>(1, static_cast<double>(train.size()) - 1));
    const double floor = 1e-12 * std::max(variance.mean(), 1e-300);
    for (int p = 0; p < features; ++p) variance[p] = std::max(variance[p], floor);
    for (int s : test) {
        const Eigen::VectorXd f = featuresOf(s, testPos, fold.testWeights);
        int best = -1;
        double bestDistance = 0;
        for (int c = 0; c < styles; ++c) {
            if (count[static_cast<std::size_t>(c)] == 0) continue;
            const double distance = ((f - mean.col(c)).cwiseAbs2().array() / variance.array()).sum();
            if (best < 0 || distance < bestDistance) best = c, bestDistance = distance;
        }
        if (best >= 0) ++counts(styleOfSample[static_cast<std::size_t>(s)], best);
    }
}

// The checks, the groups of the rows and the group validation's options of validateAcrossActors;
// `out.reason` says why the data cannot be validated (then nothing else is set).
struct Prepared {
    ActorValidation out;
    std::vector<int> groupOfRow;
    GroupValidationOptions options;
};

Prepared prepare(const Eigen::MatrixXd& X, int dofs, const std::vector<std::string>& actorOfSample,
                 const std::vector<std::string>& styleOfSample, const ActorValidationOptions& options) {
    if (dofs < 1 || X.rows() % dofs != 0 || static_cast<std::size_t>(X.rows() / dofs) != actorOfSample.size() ||
        actorOfSample.size() != styleOfSample.size())
        throw std::invalid_argument("validateAcrossActors: X has " + std::to_string(X.rows()) + " rows, " +
                                    std::to_string(dofs) + " DoFs, " + std::to_string(actorOfSample.size()) +
                                    " actors and " + std::to_string(styleOfSample.size()) + " styles per sample");
    if (options.classifySources < 1) throw std::invalid_argument("validateAcrossActors: classifySources must be >= 1");
    Prepared p;
    ActorValidation& out = p.out;
    out.groupBy = options.groupBy;
    const std::string& by = options.groupBy;
    const std::size_t samples = actorOfSample.size();
    const std::size_t unnamed = static_cast<std::size_t>(std::count(actorOfSample.begin(), actorOfSample.end(), ""));
    if (unnamed > 0) {
        out.reason = std::to_string(unnamed) + " of " + std::to_string(samples) +
                     " samples come from files whose label names no " + by + ": leave-one-" + by +
                     "-out needs every file's " + by + " (--labels)";
        return p;
    }
    out.actors = actorOfSample;
    std::sort(out.actors.begin(), out.actors.end());
    out.actors.erase(std::unique(out.actors.begin(), out.actors.end()), out.actors.end());
    if (out.actors.size() < 2) {
        out.reason = "leave-one-" + by + "-out needs at least 2 " + by + "s; the files name " +
                     std::to_string(out.actors.size()) +
                     (out.actors.empty() ? "" : " (\"" + out.actors.front() + "\")");
        return p;
    }
    p.groupOfRow.resize(static_cast<std::size_t>(X.rows()));
    for (std::size_t s = 0; s < samples; ++s) {
        const int g = static_cast<int>(std::lower_bound(out.actors.begin(), out.actors.end(), actorOfSample[s]) -
                                       out.actors.begin());
        for (int d = 0; d < dofs; ++d)
            p.groupOfRow[s * static_cast<std::size_t>(dofs) + static_cast<std::size_t>(d)] = g;
    }
    GroupValidationOptions& o = p.options;
    o.minSources = std::min(options.minSources, options.classifySources);
    o.maxSources = std::max(options.maxSources, options.classifySources);
    o.methods = {BaselineMethod::Pca, BaselineMethod::FastIca,
                 options.positive ? BaselineMethod::AnechoicPositive : BaselineMethod::Anechoic};
    o.separation = options.separation;
    o.fastIcaSeed = options.fastIcaSeed;
    o.keepWeightsAt = options.classifySources;
    o.progress = options.progress;
    o.cells = options.cells;
    return p;
}

}  // namespace

ActorValidationCells actorValidationCells(const Eigen::MatrixXd& X, int dofs,
                                          const std::vector<std::string>& actorOfSample,
                                          const std::vector<std::string>& styleOfSample,
                                          const ActorValidationOptions& options) {
    const Prepared p = prepare(X, dofs, actorOfSample, styleOfSample, options);
    ActorValidationCells cells;
    cells.reason = p.out.reason;
    if (!cells.reason.empty()) return cells;
    try {
        cells.count = groupValidationCellCount(X, p.groupOfRow, p.options);
    } catch (const std::invalid_argument& error) {
        cells.reason = error.what();
    }
    return cells;
}

GroupValidationCell actorValidationCell(const Eigen::MatrixXd& X, int dofs,
                                        const std::vector<std::string>& actorOfSample,
                                        const std::vector<std::string>& styleOfSample,
                                        const ActorValidationOptions& options, int index) {
    const Prepared p = prepare(X, dofs, actorOfSample, styleOfSample, options);
    if (!p.out.reason.empty()) throw std::invalid_argument("validateAcrossActors: " + p.out.reason);
    return groupValidationCell(X, p.groupOfRow, p.options, index);
}

ActorValidation validateAcrossActors(const Eigen::MatrixXd& X, int dofs, const std::vector<std::string>& actorOfSample,
                                     const std::vector<std::string>& styleOfSample, const std::string& neutralStyle,
                                     const ActorValidationOptions& options) {
    Prepared p = prepare(X, dofs, actorOfSample, styleOfSample, options);
    ActorValidation& out = p.out;
    if (!out.reason.empty()) return out;
    const std::size_t samples = actorOfSample.size();
    try {
        out.curves = leaveOneGroupOut(X, p.groupOfRow, p.options);
    } catch (const std::invalid_argument& error) {
        if (!options.cells.empty()) throw;  // cells that are not this validation's: the caller's mistake
        out.reason = error.what();
        return out;
    }
    if (out.curves.cancelled) {
        out.cancelled = true;
        out.reason = "cancelled";
        return out;
    }
    const std::vector<double>& anechoic = out.curves.heldOutVaf[2];
    out.chosenSources = smallestSufficientSources(out.curves.sources, anechoic, options.tolerance);
    if (out.chosenSources < 0) {
        out.reason = "no held-out VAF is a number";
        return out;
    }
    const std::size_t best =
        static_cast<std::size_t>(std::max_element(anechoic.begin(), anechoic.end()) - anechoic.begin());
    const std::size_t chosen = static_cast<std::size_t>(out.chosenSources - out.curves.sources.front());
    char tolerance[32];
    std::snprintf(tolerance, sizeof tolerance, "%g", 100 * options.tolerance);
    out.chosenRule = "n = " + std::to_string(out.chosenSources) + ": the smallest n whose held-out VAF (" +
                     percent(anechoic[chosen]) + ") is within " + tolerance + " percentage points of the best (" +
                     percent(anechoic[best]) + " at n = " + std::to_string(out.curves.sources[best]) + ")";

    StyleConfusion& c = out.confusion;
    c.sources = options.classifySources;
    c.styles = styleOrder(styleOfSample, neutralStyle);
    std::vector<int> styleIndex(samples);
    for (std::size_t s = 0; s < samples; ++s)
        styleIndex[s] =
            static_cast<int>(std::find(c.styles.begin(), c.styles.end(), styleOfSample[s]) - c.styles.begin());
    const int K = static_cast<int>(c.styles.size());
    c.counts = Eigen::MatrixXi::Zero(K, K);
    for (const FoldWeights& fold : out.curves.folds)
        classifyFold(fold, dofs, static_cast<int>(X.rows()), styleIndex, K, c.counts);
    c.samples = static_cast<int>(samples);
    c.accuracy = samples ? static_cast<double>(c.counts.trace()) / static_cast<double>(samples) : 0;
    c.chance = samples ? static_cast<double>(c.counts.rowwise().sum().maxCoeff()) / static_cast<double>(samples) : 0;
    out.done = true;
    return out;
}

ActorValidation validateAcrossActors(const Dataset& data, const ActorValidationOptions& options) {
    if (options.groupBy != "actor" && options.groupBy != "take" && options.groupBy != "file")
        throw std::invalid_argument("validation: group by actor, take or file, not \"" + options.groupBy + "\"");
    std::vector<std::string> groups, styles;
    for (int s = 0; s < data.sampleCount(); ++s) {
        const TrialSummary& trial =
            data.trials[static_cast<std::size_t>(data.sampleTrial[static_cast<std::size_t>(s)])];
        groups.push_back(options.groupBy == "actor"  ? trial.label.actor
                         : options.groupBy == "take" ? trial.label.take
                                                     : trial.name);
        styles.push_back(trial.label.style);
    }
    ActorValidationOptions o = options;
    o.separation.periodic = data.selection != CycleSelection::WholeClip;
    return validateAcrossActors(data.X, static_cast<int>(data.dofs.size()), groups, styles, data.neutralStyle, o);
}

}  // namespace anechoic
