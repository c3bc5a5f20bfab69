#include "group_validation.hpp"

#include "fastica.hpp"
#include "parallel_for.hpp"
#include "pca.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace anechoic {
namespace {

Eigen::MatrixXd selectRows(const Eigen::MatrixXd& X, const std::vector<int>& rows) {
    Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), X.cols());
    for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = X.row(rows[r]);
    return out;
}

double centredEnergy(const Eigen::MatrixXd& X) { return (X.colwise() - X.rowwise().mean()).squaredNorm(); }

// One piece of work: the in-sample fit (fold -1) or one held-out fold, of one method at one n
// (PCA: every n at once, from one SVD).
struct Cell {
    std::size_t method = 0, n = 0;
    int fold = -1;
};

struct Fold {
    std::vector<int> train, test;
    Eigen::MatrixXd Xtrain, Xtest;
    double testTotal = 0;
};

// Fold k holds out the rows of groups[k].
std::vector<Fold> makeFolds(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow,
                            const std::vector<int>& groups) {
    std::vector<Fold> folds(groups.size());
    for (std::size_t k = 0; k < groups.size(); ++k) {
        Fold& f = folds[k];
        for (int i = 0; i < X.rows(); ++i)
            (groupOfRow[static_cast<std::size_t>(i)] == groups[k] ? f.test : f.train).push_back(i);
        f.Xtrain = selectRows(X, f.train);
        f.Xtest = selectRows(X, f.test);
        f.testTotal = centredEnergy(f.Xtest);
    }
    return folds;
}

// What every cell of a validation shares: the folds, the n range and the cell queue.
struct Plan {
    std::vector<int> groups;  // the distinct group ids, ascending: fold k holds out groups[k]
    std::vector<Fold> folds;
    std::vector<int> sources;  // minSources..maxSources
    std::vector<Cell> queue;
    bool keep = false;  // the anechoic folds' weights at keepWeightsAt are kept
};

Plan makePlan(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow, const GroupValidationOptions& options) {
    if (groupOfRow.size() != static_cast<std::size_t>(X.rows()))
        throw std::invalid_argument("leaveOneGroupOut: " + std::to_string(groupOfRow.size()) + " group labels for " +
                                    std::to_string(X.rows()) + " rows");
    if (options.minSources < 1 || options.maxSources < options.minSources)
        throw std::invalid_argument("leaveOneGroupOut: need 1 <= minSources <= maxSources, got " +
                                    std::to_string(options.minSources) + ".." + std::to_string(options.maxSources));
    if (options.methods.empty()) throw std::invalid_argument("leaveOneGroupOut: no methods");
    Plan plan;
    plan.groups = groupOfRow;
    std::sort(plan.groups.begin(), plan.groups.end());
    plan.groups.erase(std::unique(plan.groups.begin(), plan.groups.end()), plan.groups.end());
    if (plan.groups.size() < 2)
        throw std::invalid_argument("leaveOneGroupOut: needs at least 2 groups, the rows have " +
                                    std::to_string(plan.groups.size()));
    plan.folds = makeFolds(X, groupOfRow, plan.groups);
    int smallestTraining = static_cast<int>(X.rows());
    for (const Fold& f : plan.folds) smallestTraining = std::min(smallestTraining, static_cast<int>(f.train.size()));
    const int rank = std::min<int>(smallestTraining, static_cast<int>(X.cols()) - 1);
    if (options.maxSources > rank)
        throw std::invalid_argument("leaveOneGroupOut: maxSources = " + std::to_string(options.maxSources) +
                                    " is more than the smallest training set supports (" + std::to_string(rank) + ")");
    for (int n = options.minSources; n <= options.maxSources; ++n) plan.sources.push_back(n);
    plan.keep = options.keepWeightsAt >= options.minSources && options.keepWeightsAt <= options.maxSources;
    // The anechoic cells first, the largest n first (the slowest), then FastICA, then PCA.
    const int K = static_cast<int>(plan.groups.size());
    for (int pass = 0; pass < 3; ++pass)
        for (std::size_t c = plan.sources.size(); c-- > 0;)
            for (std::size_t m = 0; m < options.methods.size(); ++m) {
                const BaselineMethod method = options.methods[m];
                const int kind = method == BaselineMethod::Pca ? 2 : method == BaselineMethod::FastIca ? 1 : 0;
                if (kind != pass || (kind == 2 && c != 0)) continue;
                for (int k = -1; k < K; ++k) plan.queue.push_back({m, c, k});
            }
    return plan;
}

// PCA for every n from one SVD of the training rows: per n, the in-sample VAF (the share of the
// singular values) or the held-out rows' residual after projection on the first n principal time
// courses.
std::vector<double> pcaValues(const Eigen::MatrixXd& train, const Eigen::MatrixXd* test,
                              const GroupValidationOptions& options) {
    const PcaResult p = pca(train, options.maxSources);
    const Eigen::MatrixXd centred =
        test ? Eigen::MatrixXd(test->colwise() - test->rowwise().mean()) : Eigen::MatrixXd();
    const double total = p.singularValues.squaredNorm();
    std::vector<double> values;
    double kept = 0;
    for (int j = 0; j < options.maxSources; ++j) {
        kept += p.singularValues[j] * p.singularValues[j];
        if (j + 1 < options.minSources) continue;
        if (!test) {
            values.push_back(total > 0 ? kept / total : 1.0);
            continue;
        }
        // The rows of p.sources are orthogonal (singular values times V^T): normalised, a basis.
        Eigen::MatrixXd basis = p.sources.topRows(j + 1);
        for (int r = 0; r <= j; ++r)
            if (p.singularValues[r] > 0) basis.row(r) /= p.singularValues[r];
        values.push_back((centred - centred * basis.transpose() * basis).squaredNorm());
    }
    return values;
}

// Cell `index` of the plan; keepGoing() false stops an anechoic fit early (the cell is then void).
GroupValidationCell runCell(const Plan& plan, const Eigen::MatrixXd& X, const GroupValidationOptions& options,
                            int index, const std::function<bool()>& keepGoing) {
    const Cell& cell = plan.queue[static_cast<std::size_t>(index)];
    const Fold* fold = cell.fold < 0 ? nullptr : &plan.folds[static_cast<std::size_t>(cell.fold)];
    const Eigen::MatrixXd& train = fold ? fold->Xtrain : X;
    const Eigen::MatrixXd* test = fold ? &fold->Xtest : nullptr;
    const BaselineMethod method = options.methods[cell.method];
    GroupValidationCell out;
    out.index = index;
    if (method == BaselineMethod::Pca) {
        out.values = pcaValues(train, test, options);
        return out;
    }
    const int n = plan.sources[cell.n];
    if (method == BaselineMethod::FastIca) {
        FastIcaOptions ica;
        ica.components = n;
        ica.seed = options.fastIcaSeed;
        const FastIcaResult f = fastIca(train, ica);
        if (!test) {
            out.values = {f.vaf};
            return out;
        }
        const Eigen::MatrixXd centred = test->colwise() - test->rowwise().mean();
        const Eigen::MatrixXd gram = f.sources * f.sources.transpose();
        const Eigen::MatrixXd weights = gram.ldlt().solve(f.sources * centred.transpose()).transpose();
        out.values = {(centred - weights * f.sources).squaredNorm()};
        return out;
    }
    SeparationOptions fit = options.separation;
    fit.sources = n;
    fit.positive = method == BaselineMethod::AnechoicPositive;
    fit.threads = 1;
    fit.progress = [&](const FitProgress&) { return keepGoing(); };
    const SeparationResult learned = separate(train, fit);
    if (!test) {
        out.values = {learned.vaf};
        return out;
    }
    const RowFit held = fitRowsToSources(*test, learned.sources, fit);
    out.values = {(*test - held.reconstruction).squaredNorm()};
    if (plan.keep && n == options.keepWeightsAt) {
        out.trainWeights = learned.weights;
        out.testWeights = held.weights;
    }
    return out;
}

// The cells given to be joined (options.cells) in the plan's order; throws naming the first that
// is not one of the plan's.
std::vector<const GroupValidationCell*> givenCells(const Plan& plan, const GroupValidationOptions& options) {
    const std::size_t count = plan.queue.size();
    if (options.cells.size() != count)
        throw std::invalid_argument("leaveOneGroupOut: " + std::to_string(options.cells.size()) +
                                    " cells given to join, the validation has " + std::to_string(count));
    std::vector<const GroupValidationCell*> byIndex(count, nullptr);
    for (const GroupValidationCell& cell : options.cells) {
        const std::string which = "leaveOneGroupOut: cell " + std::to_string(cell.index);
        if (cell.index < 0 || static_cast<std::size_t>(cell.index) >= count)
            throw std::invalid_argument(which + " is not one of 0.." + std::to_string(count - 1));
        if (byIndex[static_cast<std::size_t>(cell.index)]) throw std::invalid_argument(which + " is given twice");
        const Cell& at = plan.queue[static_cast<std::size_t>(cell.index)];
        const std::size_t values = options.methods[at.method] == BaselineMethod::Pca ? plan.sources.size() : 1;
        if (cell.values.size() != values)
            throw std::invalid_argument(which + " has " + std::to_string(cell.values.size()) + " values, not " +
                                        std::to_string(values) + ": it was computed with other options");
        byIndex[static_cast<std::size_t>(cell.index)] = &cell;
    }
    return byIndex;
}

}  // namespace

int smallestSufficientSources(const std::vector<int>& sources, const std::vector<double>& heldOutVaf,
                              double tolerance) {
    double best = -std::numeric_limits<double>::infinity();
    for (double v : heldOutVaf)
        if (std::isfinite(v)) best = std::max(best, v);
    if (!std::isfinite(best)) return -1;
    for (std::size_t i = 0; i < sources.size() && i < heldOutVaf.size(); ++i)
        if (std::isfinite(heldOutVaf[i]) && heldOutVaf[i] >= best - tolerance) return sources[i];
    return -1;
}

int groupValidationCellCount(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow,
                             const GroupValidationOptions& options) {
    return static_cast<int>(makePlan(X, groupOfRow, options).queue.size());
}

GroupValidationCell groupValidationCell(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow,
                                        const GroupValidationOptions& options, int index) {
    const Plan plan = makePlan(X, groupOfRow, options);
    if (index < 0 || static_cast<std::size_t>(index) >= plan.queue.size())
        throw std::invalid_argument("groupValidationCell: cell " + std::to_string(index) + " is not one of 0.." +
                                    std::to_string(plan.queue.size() - 1));
    return runCell(plan, X, options, index, [] { return true; });
}

GroupValidationResult leaveOneGroupOut(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow,
                                       const GroupValidationOptions& options) {
    const Plan plan = makePlan(X, groupOfRow, options);
    GroupValidationResult result;
    result.methods = options.methods;
    result.groups = plan.groups;
    result.sources = plan.sources;
    const std::size_t N = plan.sources.size(), M = options.methods.size(), K = plan.groups.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    result.inSampleVaf.assign(M, std::vector<double>(N, nan));
    result.heldOutVaf.assign(M, std::vector<double>(N, nan));

    std::vector<const GroupValidationCell*> cells;
    std::vector<GroupValidationCell> computed;
    if (!options.cells.empty()) {
        cells = givenCells(plan, options);
    } else {
        computed.resize(plan.queue.size());
        std::mutex lock;
        std::atomic<bool> stop{false};
        std::atomic<std::size_t> next{0};
        int finished = 0;
        parallelFor(options.separation.threads, options.separation.threads, [&](int, int, int) {
            for (std::size_t q = next++; q < plan.queue.size() && !stop; q = next++) {
                computed[q] = runCell(plan, X, options, static_cast<int>(q), [&] { return !stop.load(); });
                const std::lock_guard<std::mutex> guard(lock);
                ++finished;
                if (options.progress && !stop && !options.progress({finished, static_cast<int>(plan.queue.size())}))
                    stop = true;
            }
        });
        if (stop) {
            result.cancelled = true;
            return result;
        }
        for (const GroupValidationCell& cell : computed) cells.push_back(&cell);
    }

    // residual[m][n][k]: ||X_k - X^_k||^2 of fold k.
    std::vector<std::vector<std::vector<double>>> residual(
        M, std::vector<std::vector<double>>(N, std::vector<double>(K, nan)));
    if (plan.keep) result.folds.resize(K);
    for (std::size_t q = 0; q < plan.queue.size(); ++q) {
        const Cell& at = plan.queue[q];
        const GroupValidationCell& cell = *cells[q];
        const bool everyN = options.methods[at.method] == BaselineMethod::Pca;  // one SVD gives every n
        for (std::size_t v = 0; v < cell.values.size(); ++v) {
            const std::size_t c = everyN ? v : at.n;
            if (at.fold < 0)
                result.inSampleVaf[at.method][c] = cell.values[v];
            else
                residual[at.method][c][static_cast<std::size_t>(at.fold)] = cell.values[v];
        }
        if (at.fold >= 0 && cell.trainWeights.size() > 0) {
            const std::size_t k = static_cast<std::size_t>(at.fold);
            const Fold& f = plan.folds[k];
            result.folds[k] = {plan.groups[k], f.train, f.test, cell.trainWeights, cell.testWeights};
        }
    }
    double total = 0;
    for (const Fold& f : plan.folds) total += f.testTotal;
    for (std::size_t m = 0; m < M; ++m)
        for (std::size_t c = 0; c < N; ++c) {
            double sum = 0;
            for (double r : residual[m][c]) sum += r;
            result.heldOutVaf[m][c] = total > 0 ? 1.0 - sum / total : 1.0;
        }
    return result;
}

}  // namespace anechoic
