// The public API of the separation stage: options checked, rows centred, the restarts run and
// the best kept (detail/fit.hpp), the result reconstructed; rows fitted to fixed sources; the
// source signals' values and reconstructions.
#include "separation.hpp"

#include "detail/fit.hpp"
#include "detail/initialisation.hpp"
#include "detail/problem.hpp"
#include "detail/steps.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace anechoic {

using namespace detail;

namespace {

void validate(const Eigen::MatrixXd& X, const SeparationOptions& options, const char* who) {
    const std::string w = who;
    if (X.rows() < 1 || X.cols() < 3)
        throw std::invalid_argument(w + ": X must have at least 1 row and 3 samples, got " + std::to_string(X.rows()) +
                                    " x " + std::to_string(X.cols()));
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < X.cols(); ++t)
            if (!std::isfinite(X(i, t)))
                throw std::invalid_argument(w + ": X(" + std::to_string(i) + ", " + std::to_string(t) +
                                            ") is not finite");
    if (options.sources < 1 || options.sources > kMaxSources || options.sources > X.rows())
        throw std::invalid_argument(w + ": sources = " + std::to_string(options.sources) + " must be between 1 and " +
                                    std::to_string(std::min<Eigen::Index>(kMaxSources, X.rows())));
    if (options.restarts < 1) throw std::invalid_argument(w + ": restarts must be >= 1");
    if (options.maxIterations < 0) throw std::invalid_argument(w + ": maxIterations must be >= 0");
    if (options.threads < 1) throw std::invalid_argument(w + ": threads must be >= 1");
    if (options.delayCandidates < 1) throw std::invalid_argument(w + ": delayCandidates must be >= 1");
    if (options.searchInterval < 1) throw std::invalid_argument(w + ": searchInterval must be >= 1");
    if (!(options.tolerance >= 0)) throw std::invalid_argument(w + ": tolerance must be >= 0");
    if (!std::isfinite(options.maxDelay)) throw std::invalid_argument(w + ": maxDelay must be finite");
    if (options.nmfIterations < 0) throw std::invalid_argument(w + ": nmfIterations must be >= 0");
}

// Mean-removed rows, zero-padded to twice their length for non-periodic data.
Eigen::MatrixXd centredRows(const Eigen::MatrixXd& X, const Eigen::VectorXd& means, bool periodic) {
    const Eigen::Index N = X.cols();
    Eigen::MatrixXd centred = Eigen::MatrixXd::Zero(X.rows(), periodic ? N : 2 * N);
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < N; ++t) centred(i, t) = X(i, t) - means(i);
    return centred;
}

Eigen::VectorXd rowMeansOf(const Eigen::MatrixXd& X) {
    Eigen::VectorXd means(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        double sum = 0;
        for (Eigen::Index t = 0; t < X.cols(); ++t) sum += X(i, t);
        means(i) = sum / static_cast<double>(X.cols());
    }
    return means;
}

int chooseBandLimit(int requested, int period, const char* who) {
    const int highest = (period - 1) / 2;  // strictly below Nyquist: a delayed Nyquist term is not real
    if (requested < 0 || requested > highest)
        throw std::invalid_argument(std::string(who) + ": bandLimit " + std::to_string(requested) +
                                    " must be between 1 and " + std::to_string(highest) + " (0 = all)");
    return requested == 0 ? highest : requested;
}

SourceSignals toSignals(const Problem& p, const std::vector<cd>& S) {
    SourceSignals out;
    out.period = p.period;
    out.coefficients = Eigen::MatrixXcd::Zero(p.sources, p.bins + 1);
    const double scale = std::sqrt(p.period / 2.0);
    for (int j = 0; j < p.sources; ++j)
        for (int k = 0; k < p.bins; ++k) out.coefficients(j, k + 1) = scale * S[j * p.bins + k];
    return out;
}

// sum of squares of X - Xhat and of X - row means, in a fixed order (portable bits).
double squaredDistance(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat) {
    double sum = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < X.cols(); ++t) {
            const double d = X(i, t) - Xhat(i, t);
            sum += d * d;
        }
    return sum;
}

double centredEnergy(const Eigen::MatrixXd& X, const Eigen::VectorXd& means) {
    double sum = 0;
    for (Eigen::Index i = 0; i < X.rows(); ++i)
        for (Eigen::Index t = 0; t < X.cols(); ++t) {
            const double d = X(i, t) - means(i);
            sum += d * d;
        }
    return sum;
}

}  // namespace

const char* stopReasonName(StopReason reason) {
    switch (reason) {
        case StopReason::Converged:
            return "converged";
        case StopReason::IterationLimit:
            return "iteration limit";
        case StopReason::ExactFit:
            return "exact fit";
        case StopReason::Cancelled:
            return "cancelled";
    }
    return "unknown";
}

double SourceSignals::value(int source, double t) const {
    if (source < 0 || source >= count())
        throw std::out_of_range("SourceSignals::value: source " + std::to_string(source) + " is outside 0.." +
                                std::to_string(count() - 1));
    double sum = coefficients(source, 0).real();
    const cd step = unitPhasor(2.0 * kPi * t / period);
    cd phasor = step;
    for (int k = 1; k <= bandLimit(); ++k) {
        sum += 2.0 * (coefficients(source, k) * phasor).real();
        phasor *= step;
    }
    return sum / period;
}

Eigen::MatrixXd SourceSignals::sample(int samplesPerCycle) const {
    if (samplesPerCycle < 1) throw std::invalid_argument("SourceSignals::sample: samplesPerCycle must be >= 1");
    Eigen::MatrixXd out(count(), samplesPerCycle);
    for (int j = 0; j < count(); ++j)
        for (int u = 0; u < samplesPerCycle; ++u)
            out(j, u) = value(j, static_cast<double>(u) * period / samplesPerCycle);
    return out;
}

Eigen::MatrixXd reconstructRows(const SourceSignals& sources, const Eigen::MatrixXd& weights,
                                const Eigen::MatrixXd& delays, const Eigen::VectorXd& rowMeans, int samples) {
    const int n = sources.count(), K = sources.bandLimit(), P = sources.period;
    if (weights.cols() != n || delays.cols() != n || weights.rows() != delays.rows() ||
        rowMeans.size() != weights.rows())
        throw std::invalid_argument("reconstructRows: weights, delays and row means do not match the sources");
    if (samples < 1 || samples > P || 2 * K >= P)
        throw std::invalid_argument("reconstructRows: samples must be 1.." + std::to_string(P));
    std::vector<double> unitCos(static_cast<std::size_t>(P)), unitSin(unitCos.size());
    for (int m = 0; m < P; ++m) {
        unitCos[m] = portable::portableCos(2.0 * kPi * m / P);
        unitSin[m] = portable::portableSin(2.0 * kPi * m / P);
    }
    std::vector<cd> low(static_cast<std::size_t>(K + 1));
    Eigen::MatrixXd out(weights.rows(), samples);
    for (Eigen::Index i = 0; i < weights.rows(); ++i) {
        std::fill(low.begin(), low.end(), cd(0, 0));
        for (int j = 0; j < n; ++j) {
            const cd step = unitPhasor(-2.0 * kPi * delays(i, j) / P);
            cd phasor(1, 0);
            for (int k = 0; k <= K; ++k) {
                low[k] += weights(i, j) * phasor * sources.coefficients(j, k);
                phasor *= step;
            }
        }
        // x(t) = (1/P) (C_0 + 2 Re sum_k C_k e^{2 pi i k t / P})
        for (int t = 0; t < samples; ++t) {
            double sum = low[0].real();
            int m = 0;
            for (int k = 1; k <= K; ++k) {
                m += t;
                if (m >= P) m %= P;
                sum += 2.0 * (low[k].real() * unitCos[m] - low[k].imag() * unitSin[m]);
            }
            out(i, t) = sum / P + rowMeans(i);
        }
    }
    return out;
}

Eigen::VectorXd vafPerRow(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat) {
    if (X.rows() != Xhat.rows() || X.cols() != Xhat.cols()) throw std::invalid_argument("vafPerRow: shapes differ");
    const Eigen::VectorXd means = rowMeansOf(X);
    Eigen::VectorXd out(X.rows());
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        const double total = centredEnergy(X.row(i), means.segment(i, 1));
        out(i) = total > 0 ? 1.0 - squaredDistance(X.row(i), Xhat.row(i)) / total : 1.0;
    }
    return out;
}

std::vector<double> vafByLabel(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Xhat, const std::vector<int>& labels) {
    if (X.rows() != Xhat.rows() || X.cols() != Xhat.cols()) throw std::invalid_argument("vafByLabel: shapes differ");
    if (labels.size() != static_cast<std::size_t>(X.rows()))
        throw std::invalid_argument("vafByLabel: " + std::to_string(labels.size()) + " labels for " +
                                    std::to_string(X.rows()) + " rows");
    int groups = 0;
    for (std::size_t i = 0; i < labels.size(); ++i) {
        if (labels[i] < 0)
            throw std::invalid_argument("vafByLabel: label of row " + std::to_string(i) + " is negative");
        groups = std::max(groups, labels[i] + 1);
    }
    const Eigen::VectorXd means = rowMeansOf(X);
    std::vector<double> residual(static_cast<std::size_t>(groups), 0.0), total(residual.size(), 0.0);
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
        residual[labels[i]] += squaredDistance(X.row(i), Xhat.row(i));
        total[labels[i]] += centredEnergy(X.row(i), means.segment(i, 1));
    }
    std::vector<double> out(residual.size());
    for (std::size_t g = 0; g < out.size(); ++g) out[g] = total[g] > 0 ? 1.0 - residual[g] / total[g] : 1.0;
    return out;
}

namespace {

// The model of `previous` with one more source, in the problem's scaling: its sources, weights
// and delays, the new source (the last) grown from the residual they leave.
State warmStart(const Problem& p, const SeparationResult& previous) {
    const int n = previous.sources.count();
    if (n + 1 != p.sources || previous.period != p.period || previous.bandLimit != p.bins ||
        previous.weights.rows() != p.rows || previous.delays.rows() != p.rows || previous.weights.cols() != n ||
        previous.delays.cols() != n)
        throw std::invalid_argument(
            "separateFrom: the previous fit (" + std::to_string(n) + " sources, " +
            std::to_string(previous.weights.rows()) + " rows, period " + std::to_string(previous.period) +
            ", band limit " + std::to_string(previous.bandLimit) + ") is not one of " + std::to_string(p.sources - 1) +
            " sources on these " + std::to_string(p.rows) + " rows, period " + std::to_string(p.period) +
            ", band limit " + std::to_string(p.bins));
    State state;
    state.S.assign(static_cast<std::size_t>(p.sources * p.bins), cd(0, 0));
    const double scale = std::sqrt(2.0 / p.period);  // toSignals' inverse
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < p.bins; ++k) state.S[j * p.bins + k] = scale * previous.sources.coefficients(j, k + 1);
    state.A = Eigen::MatrixXd::Zero(p.rows, p.sources);
    state.T = Eigen::MatrixXd::Zero(p.rows, p.sources);
    state.A.leftCols(n) = previous.weights;
    state.T.leftCols(n) = previous.delays;
    return replaceSources(p, state, {n});
}

// What every restart of one fit shares: X's row means and the problem of its centred rows.
struct Prepared {
    Eigen::VectorXd rowMeans;
    Problem problem;
};

Prepared prepare(const Eigen::MatrixXd& X, const SeparationOptions& options, const char* who) {
    validate(X, options, who);
    Prepared out;
    out.rowMeans = rowMeansOf(X);
    const Eigen::MatrixXd centred = centredRows(X, out.rowMeans, options.periodic);
    out.problem =
        makeProblem(centred, chooseBandLimit(options.bandLimit, static_cast<int>(centred.cols()), who), options);
    return out;
}

// The kept fit polished (unless cancelled) and reconstructed; `rowIterations` is the work of all
// the restarts (the polish's budget), result.restartCosts and restartUsed already set.
SeparationResult finish(const Eigen::MatrixXd& X, const Prepared& prepared, FitContext& context, double rowIterations,
                        Fit& best, SeparationResult result) {
    const Problem& problem = prepared.problem;
    if (!context.cancelled) {
        polishKept(context, rowIterations, best);
        result.restartCosts[result.restartUsed] = best.cost();
    }
    result.rowMeans = prepared.rowMeans;
    result.sources = toSignals(problem, best.state.S);
    result.weights = best.state.A;
    result.delays = best.state.T;
    result.history = best.history;
    result.stopReason = context.cancelled ? StopReason::Cancelled : best.stop;
    result.bandLimit = problem.bins;
    result.period = problem.period;
    result.reconstruction =
        reconstructRows(result.sources, result.weights, result.delays, result.rowMeans, static_cast<int>(X.cols()));
    result.cost = squaredDistance(X, result.reconstruction);
    result.vafPerRow = vafPerRow(X, result.reconstruction);
    const double total = centredEnergy(X, result.rowMeans);
    result.vaf = total > 0 ? 1.0 - result.cost / total : 1.0;
    return result;
}

// Keeps `fit` as the best so far when it is strictly lower (the first of equal costs stays).
void consider(Fit&& fit, std::optional<Fit>& best, SeparationResult& result, double& rowIterations,
              const Problem& problem) {
    rowIterations += static_cast<double>(fit.history.size()) * problem.rows;
    const double cost = fit.cost();
    result.restartCosts.push_back(cost);
    if (!best || cost < best->cost()) {
        result.restartUsed = fit.restart;
        best = std::move(fit);
    }
}

// separate() and separateFrom(): the restarts (or the one warm start) run and the best kept,
// polished and reconstructed.
SeparationResult fitModel(const Eigen::MatrixXd& X, const SeparationOptions& options, const SeparationResult* previous,
                          const char* who) {
    const Prepared prepared = prepare(X, options, who);
    const Problem& problem = prepared.problem;
    FitContext context{problem, options};
    SeparationResult result;
    double rowIterations = 0;  // work of the restarts, for the polish's budget
    std::optional<Fit> best;
    const int restarts = previous ? 1 : options.restarts;
    for (int restart = 0; restart < restarts && !context.cancelled; ++restart)
        consider(previous ? runRestart(context, restart, warmStart(problem, *previous)) : runRestart(context, restart),
                 best, result, rowIterations, problem);
    return finish(X, prepared, context, rowIterations, *best, std::move(result));
}

}  // namespace

SeparationResult separate(const Eigen::MatrixXd& X, const SeparationOptions& options) {
    return fitModel(X, options, nullptr, "separate");
}

SeparationResult separateFrom(const Eigen::MatrixXd& X, const SeparationResult& previous,
                              const SeparationOptions& options) {
    return fitModel(X, options, &previous, "separateFrom");
}

RestartFit separateRestart(const Eigen::MatrixXd& X, const SeparationOptions& options, int restart) {
    if (restart < 0 || restart >= options.restarts)
        throw std::invalid_argument("separateRestart: restart " + std::to_string(restart) + " is not one of 0.." +
                                    std::to_string(options.restarts - 1));
    const Prepared prepared = prepare(X, options, "separateRestart");
    FitContext context{prepared.problem, options};
    Fit fit = runRestart(context, restart);
    RestartFit out;
    out.restart = restart;
    out.period = prepared.problem.period;
    out.spectra =
        Eigen::Map<const Eigen::MatrixXcd>(fit.state.S.data(), prepared.problem.bins, prepared.problem.sources)
            .transpose();
    out.weights = std::move(fit.state.A);
    out.delays = std::move(fit.state.T);
    out.rowCost = std::move(fit.state.rowCost);
    out.history = std::move(fit.history);
    out.stop = context.cancelled ? StopReason::Cancelled : fit.stop;
    out.plateau = fit.plateau;
    out.budget = fit.budget;
    return out;
}

SeparationResult separateRestarts(const Eigen::MatrixXd& X, const SeparationOptions& options,
                                  const std::vector<RestartFit>& restarts) {
    const Prepared prepared = prepare(X, options, "separateRestarts");
    const Problem& problem = prepared.problem;
    FitContext context{problem, options};
    SeparationResult result;
    double rowIterations = 0;
    std::optional<Fit> best;
    for (std::size_t r = 0; r < restarts.size() && !context.cancelled; ++r) {
        const RestartFit& in = restarts[r];
        if (in.restart != static_cast<int>(r) || in.period != problem.period || in.spectra.rows() != problem.sources ||
            in.spectra.cols() != problem.bins || in.weights.rows() != problem.rows ||
            in.weights.cols() != problem.sources || in.delays.rows() != problem.rows ||
            in.delays.cols() != problem.sources || in.rowCost.size() != problem.rows || in.history.empty())
            throw std::invalid_argument("separateRestarts: restart fit " + std::to_string(r) + " is not restart " +
                                        std::to_string(r) + " of " + std::to_string(problem.sources) +
                                        " sources on these " + std::to_string(problem.rows) + " rows (period " +
                                        std::to_string(problem.period) + ", band limit " +
                                        std::to_string(problem.bins) + ")");
        State state;
        state.S.resize(static_cast<std::size_t>(problem.sources * problem.bins));
        for (int j = 0; j < problem.sources; ++j)
            for (int k = 0; k < problem.bins; ++k) state.S[j * problem.bins + k] = in.spectra(j, k);
        state.A = in.weights;
        state.T = in.delays;
        state.rowCost = in.rowCost;
        Fit fit(context, in.restart, std::move(state));
        fit.history = in.history;
        fit.stop = in.stop;
        fit.plateau = in.plateau;
        fit.budget = in.budget;
        // A restart cancelled in its own process ends the fit there, as it does in separate().
        if (in.stop == StopReason::Cancelled) context.cancelled = true;
        consider(std::move(fit), best, result, rowIterations, problem);
    }
    if (restarts.size() != static_cast<std::size_t>(options.restarts) && !context.cancelled)
        throw std::invalid_argument("separateRestarts: " + std::to_string(restarts.size()) + " restart fits for " +
                                    std::to_string(options.restarts) + " restarts");
    return finish(X, prepared, context, rowIterations, *best, std::move(result));
}

RowFit fitRowsToSources(const Eigen::MatrixXd& X, const SourceSignals& sources, const SeparationOptions& options) {
    SeparationOptions rowOptions = options;
    rowOptions.sources = sources.count();
    validate(X, rowOptions, "fitRowsToSources");
    // One pass over fixed sources, not one of many iterations: search more peaks per source.
    rowOptions.delayCandidates = std::max(options.delayCandidates, 8);
    const int N = static_cast<int>(X.cols());
    const int period = options.periodic ? N : 2 * N;
    if (sources.period != period)
        throw std::invalid_argument("fitRowsToSources: the sources have period " + std::to_string(sources.period) +
                                    ", the rows need " + std::to_string(period) +
                                    (options.periodic ? " (periodic)" : " (zero-padded)"));
    RowFit fit;
    fit.rowMeans = rowMeansOf(X);
    const Problem problem =
        makeProblem(centredRows(X, fit.rowMeans, options.periodic), sources.bandLimit(), rowOptions);
    State state;
    state.S.resize(static_cast<std::size_t>(problem.sources * problem.bins));
    const double scale = std::sqrt(2.0 / period);
    for (int j = 0; j < problem.sources; ++j)
        for (int k = 0; k < problem.bins; ++k) state.S[j * problem.bins + k] = scale * sources.coefficients(j, k + 1);
    state.A = Eigen::MatrixXd::Zero(problem.rows, problem.sources);
    state.T = Eigen::MatrixXd::Zero(problem.rows, problem.sources);
    state.rowCost = Eigen::Map<const Eigen::VectorXd>(problem.energy.data(), problem.rows);  // zero weights
    // Two passes of the global row search: the first finds the basin, the second polishes.
    const std::vector<char> everyRow(static_cast<std::size_t>(problem.rows), 1);
    // Then the rows that still stand out try every placement.
    for (int pass = 0; pass < 2; ++pass) updateRows(problem, state, everyRow, problem.candidates);
    updateRows(problem, state, rowsForExhaustiveSearch(problem, state, kClearOutliers), problem.candidates);
    fit.weights = state.A;
    fit.delays = state.T;
    fit.reconstruction = reconstructRows(sources, fit.weights, fit.delays, fit.rowMeans, N);
    fit.vafPerRow = vafPerRow(X, fit.reconstruction);
    const double total = centredEnergy(X, fit.rowMeans);
    fit.vaf = total > 0 ? 1.0 - squaredDistance(X, fit.reconstruction) / total : 1.0;
    return fit;
}

}  // namespace anechoic
