#include "cross_validation.hpp"

#include "seeded_random.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace anechoic {

namespace {
Eigen::MatrixXd selectRows(const Eigen::MatrixXd& X, const std::vector<int>& rows) {
    Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), X.cols());
    for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Eigen::Index>(r)) = X.row(rows[r]);
    return out;
}

double residualEnergy(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat) { return (X - Xhat).squaredNorm(); }
double centredEnergy(const Eigen::MatrixXd& X) { return (X.colwise() - X.rowwise().mean()).squaredNorm(); }
}  // namespace

CrossValidationResult crossValidateSources(const Eigen::MatrixXd& X, const std::vector<int>& trialOfRow,
                                           const CrossValidationOptions& options) {
    if (trialOfRow.size() != static_cast<std::size_t>(X.rows()))
        throw std::invalid_argument("crossValidateSources: " + std::to_string(trialOfRow.size()) +
                                    " trial labels for " + std::to_string(X.rows()) + " rows");
    if (options.minSources < 1 || options.maxSources < options.minSources)
        throw std::invalid_argument("crossValidateSources: need 1 <= minSources <= maxSources");
    std::vector<int> trials = trialOfRow;
    std::sort(trials.begin(), trials.end());
    trials.erase(std::unique(trials.begin(), trials.end()), trials.end());
    if (options.folds < 2 || options.folds > static_cast<int>(trials.size()))
        throw std::invalid_argument("crossValidateSources: folds = " + std::to_string(options.folds) +
                                    " must be between 2 and the number of trials (" + std::to_string(trials.size()) +
                                    ")");
    // Balanced folds over a seeded shuffle of the trials (Fisher-Yates on raw draws).
    std::vector<int> order(trials.size());
    for (std::size_t t = 0; t < order.size(); ++t) order[t] = static_cast<int>(t);
    SeededRandom random(options.seed);
    for (std::size_t t = order.size(); t > 1; --t) std::swap(order[t - 1], order[random.next() % t]);
    CrossValidationResult result;
    result.foldOfTrial.assign(trials.size(), 0);
    for (std::size_t q = 0; q < order.size(); ++q) result.foldOfTrial[order[q]] = static_cast<int>(q % options.folds);
    std::vector<int> foldOfRow(trialOfRow.size());
    for (std::size_t i = 0; i < trialOfRow.size(); ++i)
        foldOfRow[i] =
            result.foldOfTrial[std::lower_bound(trials.begin(), trials.end(), trialOfRow[i]) - trials.begin()];

    const int steps = (options.maxSources - options.minSources + 1) * options.folds;
    int step = 0;
    for (int n = options.minSources; n <= options.maxSources; ++n) {
        double trainResidual = 0, trainTotal = 0, testResidual = 0, testTotal = 0;
        for (int fold = 0; fold < options.folds; ++fold) {
            std::vector<int> train, test;
            for (std::size_t i = 0; i < foldOfRow.size(); ++i)
                (foldOfRow[i] == fold ? test : train).push_back(static_cast<int>(i));
            const Eigen::MatrixXd Xtrain = selectRows(X, train), Xtest = selectRows(X, test);
            SeparationOptions fit = options.separation;
            fit.sources = n;
            fit.progress = nullptr;
            const SeparationResult learned = separate(Xtrain, fit);
            trainResidual += residualEnergy(Xtrain, learned.reconstruction);
            trainTotal += centredEnergy(Xtrain);
            const RowFit held = fitRowsToSources(Xtest, learned.sources, fit);
            testResidual += residualEnergy(Xtest, held.reconstruction);
            testTotal += centredEnergy(Xtest);
            ++step;
            if (options.progress && !options.progress({n, fold, step, steps})) {
                result.cancelled = true;
                return result;
            }
        }
        result.sources.push_back(n);
        result.trainingVaf.push_back(trainTotal > 0 ? 1.0 - trainResidual / trainTotal : 1.0);
        result.heldOutVaf.push_back(testTotal > 0 ? 1.0 - testResidual / testTotal : 1.0);
    }
    return result;
}

}  // namespace anechoic
