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

// PCA for every n from one SVD of the training rows: in-sample VAF (fold < 0, the share of the
// singular values) or the held-out rows' residual after projection on the first n principal
// time courses, into residual[n][fold].
void pcaCell(const Eigen::MatrixXd& train, const Eigen::MatrixXd* test, const GroupValidationOptions& options,
             std::vector<double>& inSample, std::vector<std::vector<double>>& residual, int fold) {
    const PcaResult p = pca(train, options.maxSources);
    const Eigen::MatrixXd centred =
        test ? Eigen::MatrixXd(test->colwise() - test->rowwise().mean()) : Eigen::MatrixXd();
    const double total = p.singularValues.squaredNorm();
    double kept = 0;
    for (int j = 0; j < options.maxSources; ++j) {
        kept += p.singularValues[j] * p.singularValues[j];
        if (j + 1 < options.minSources) continue;
        const std::size_t c = static_cast<std::size_t>(j + 1 - options.minSources);
        if (!test) {
            inSample[c] = total > 0 ? kept / total : 1.0;
            continue;
        }
        // The rows of p.sources are orthogonal (singular values times V^T): normalised, a basis.
        Eigen::MatrixXd basis = p.sources.topRows(j + 1);
        for (int r = 0; r <= j; ++r)
            if (p.singularValues[r] > 0) basis.row(r) /= p.singularValues[r];
        residual[c][static_cast<std::size_t>(fold)] = (centred - centred * basis.transpose() * basis).squaredNorm();
    }
}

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

GroupValidationResult leaveOneGroupOut(const Eigen::MatrixXd& X, const std::vector<int>& groupOfRow,
                                       const GroupValidationOptions& options) {
    if (groupOfRow.size() != static_cast<std::size_t>(X.rows()))
        throw std::invalid_argument("leaveOneGroupOut: " + std::to_string(groupOfRow.size()) + " group labels for " +
                                    std::to_string(X.rows()) + " rows");
    if (options.minSources < 1 || options.maxSources < options.minSources)
        throw std::invalid_argument("leaveOneGroupOut: need 1 <= minSources <= maxSources, got " +
                                    std::to_string(options.minSources) + ".." + std::to_string(options.maxSources));
    if (options.methods.empty()) throw std::invalid_argument("leaveOneGroupOut: no methods");
    GroupValidationResult result;
    result.methods = options.methods;
    result.groups = groupOfRow;
    std::sort(result.groups.begin(), result.groups.end());
    result.groups.erase(std::unique(result.groups.begin(), result.groups.end()), result.groups.end());
    if (result.groups.size() < 2)
        throw std::invalid_argument("leaveOneGroupOut: needs at least 2 groups, the rows have " +
                                    std::to_string(result.groups.size()));
    const int K = static_cast<int>(result.groups.size());
    const std::vector<Fold> folds = makeFolds(X, groupOfRow, result.groups);
    int smallestTraining = static_cast<int>(X.rows());
    for (const Fold& f : folds) smallestTraining = std::min(smallestTraining, static_cast<int>(f.train.size()));
    const int rank = std::min<int>(smallestTraining, static_cast<int>(X.cols()) - 1);
    if (options.maxSources > rank)
        throw std::invalid_argument("leaveOneGroupOut: maxSources = " + std::to_string(options.maxSources) +
                                    " is more than the smallest training set supports (" + std::to_string(rank) + ")");
    for (int n = options.minSources; n <= options.maxSources; ++n) result.sources.push_back(n);
    const std::size_t N = result.sources.size(), M = options.methods.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    result.inSampleVaf.assign(M, std::vector<double>(N, nan));
    result.heldOutVaf.assign(M, std::vector<double>(N, nan));
    // residual[m][n][k]: ||X_k - X^_k||^2 of fold k.
    std::vector<std::vector<std::vector<double>>> residual(
        M, std::vector<std::vector<double>>(N, std::vector<double>(static_cast<std::size_t>(K), nan)));
    const bool keep = options.keepWeightsAt >= options.minSources && options.keepWeightsAt <= options.maxSources;
    if (keep) result.folds.resize(static_cast<std::size_t>(K));

    // The anechoic cells first, the largest n first (the slowest), then FastICA, then PCA.
    std::vector<Cell> queue;
    for (int pass = 0; pass < 3; ++pass)
        for (std::size_t c = N; c-- > 0;)
            for (std::size_t m = 0; m < M; ++m) {
                const BaselineMethod method = options.methods[m];
                const int kind = method == BaselineMethod::Pca ? 2 : method == BaselineMethod::FastIca ? 1 : 0;
                if (kind != pass || (kind == 2 && c != 0)) continue;
                for (int k = -1; k < K; ++k) queue.push_back({m, c, k});
            }

    std::mutex lock;
    std::atomic<bool> stop{false};
    std::atomic<std::size_t> next{0};
    int finished = 0;
    const auto runCell = [&](const Cell& cell) {
        const BaselineMethod method = options.methods[cell.method];
        const Eigen::MatrixXd& train = cell.fold < 0 ? X : folds[static_cast<std::size_t>(cell.fold)].Xtrain;
        const Eigen::MatrixXd* test = cell.fold < 0 ? nullptr : &folds[static_cast<std::size_t>(cell.fold)].Xtest;
        if (method == BaselineMethod::Pca) {
            pcaCell(train, test, options, result.inSampleVaf[cell.method], residual[cell.method], cell.fold);
            return;
        }
        const int n = result.sources[cell.n];
        if (method == BaselineMethod::FastIca) {
            FastIcaOptions ica;
            ica.components = n;
            ica.seed = options.fastIcaSeed;
            const FastIcaResult f = fastIca(train, ica);
            if (!test) {
                result.inSampleVaf[cell.method][cell.n] = f.vaf;
                return;
            }
            const Eigen::MatrixXd centred = test->colwise() - test->rowwise().mean();
            const Eigen::MatrixXd gram = f.sources * f.sources.transpose();
            const Eigen::MatrixXd weights = gram.ldlt().solve(f.sources * centred.transpose()).transpose();
            residual[cell.method][cell.n][static_cast<std::size_t>(cell.fold)] =
                (centred - weights * f.sources).squaredNorm();
            return;
        }
        SeparationOptions fit = options.separation;
        fit.sources = n;
        fit.positive = method == BaselineMethod::AnechoicPositive;
        fit.threads = 1;
        fit.progress = [&](const FitProgress&) { return !stop.load(); };
        const SeparationResult learned = separate(train, fit);
        if (!test) {
            result.inSampleVaf[cell.method][cell.n] = learned.vaf;
            return;
        }
        const RowFit held = fitRowsToSources(*test, learned.sources, fit);
        residual[cell.method][cell.n][static_cast<std::size_t>(cell.fold)] =
            (*test - held.reconstruction).squaredNorm();
        if (keep && n == options.keepWeightsAt &&
            (method == BaselineMethod::Anechoic || method == BaselineMethod::AnechoicPositive)) {
            const Fold& f = folds[static_cast<std::size_t>(cell.fold)];
            result.folds[static_cast<std::size_t>(cell.fold)] = {result.groups[cell.fold], f.train, f.test,
                                                                 learned.weights, held.weights};
        }
    };
    parallelFor(options.separation.threads, options.separation.threads, [&](int, int, int) {
        for (std::size_t q = next++; q < queue.size() && !stop; q = next++) {
            runCell(queue[q]);
            const std::lock_guard<std::mutex> guard(lock);
            ++finished;
            if (options.progress && !stop && !options.progress({finished, static_cast<int>(queue.size())})) stop = true;
        }
    });
    result.cancelled = stop;
    if (result.cancelled) {
        result.inSampleVaf.assign(M, std::vector<double>(N, nan));
        result.folds.clear();
        return result;
    }
    double total = 0;
    for (const Fold& f : folds) total += f.testTotal;
    for (std::size_t m = 0; m < M; ++m)
        for (std::size_t c = 0; c < N; ++c) {
            double sum = 0;
            for (double r : residual[m][c]) sum += r;
            result.heldOutVaf[m][c] = total > 0 ? 1.0 - sum / total : 1.0;
        }
    return result;
}

}  // namespace anechoic
