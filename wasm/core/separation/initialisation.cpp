// Initialisation (step I of the paper and the greedy and random starts) and source replacement.
#include "detail/initialisation.hpp"

#include "detail/steps.hpp"
#include "nmf.hpp"
#include "seeded_random.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace anechoic::detail {

namespace {

// One shift-invariant greedy source grown from the residual spectra (rows x bins): the
// shift-aligned average of the rows' residuals (each row aligned to the template by its best
// cross-correlation lag, sign allowed without positivity, weighted by that correlation), refined
// a few times from one template row; every row then fits it by weight and lag and subtracts it
// from its residual. The template is the row with the most residual energy, or (random !=
// nullptr) a row drawn with probability ~ residual energy. Writes source j of `state`; returns
// false when no residual is left.
bool growSource(const Problem& p, std::vector<cd>& residual, SeededRandom* random, int j, State& state) {
    const int K = p.bins, P = p.period, M = p.rows;
    // Template averages use at most ~600 evenly spaced rows; the final fit uses all.
    const int stride = std::max(1, M / 600);
    std::vector<double> corr(static_cast<std::size_t>(P));
    std::vector<cd> product(static_cast<std::size_t>(K)), s(static_cast<std::size_t>(K)), sum(s.size());
    auto bestLag = [&](int i, int& lagOut, double& valueOut) {
        const cd* r = &residual[static_cast<std::size_t>(i) * K];
        for (int k = 0; k < K; ++k) product[k] = std::conj(s[k]) * r[k];
        for (int d = 0; d < P; ++d) corr[d] = 0;
        for (int k = 0; k < K; ++k) {
            const double zr = product[k].real(), zi = product[k].imag();
            const double* cs = &p.cycleCos[static_cast<std::size_t>(k) * P];
            const double* sn = &p.cycleSin[static_cast<std::size_t>(k) * P];
            for (int d = 0; d < P; ++d) corr[d] += zr * cs[d] - zi * sn[d];
        }
        int top = 0;
        double topScore = -std::numeric_limits<double>::infinity();
        for (int d = 0; d < P; ++d) {
            const double score = p.positive ? corr[d] : std::abs(corr[d]);
            if (score > topScore) {
                topScore = score;
                top = d;
            }
        }
        lagOut = top;
        valueOut = corr[top];
    };
    std::vector<double> rowEnergy(static_cast<std::size_t>(M), 0.0);
    double total = 0;
    for (int i = 0; i < M; ++i) {
        for (int k = 0; k < K; ++k) rowEnergy[i] += std::norm(residual[static_cast<std::size_t>(i) * K + k]);
        total += rowEnergy[i];
    }
    int chosen = static_cast<int>(std::max_element(rowEnergy.begin(), rowEnergy.end()) - rowEnergy.begin());
    if (random && total > 0) {
        double u = random->uniform() * total;
        for (int i = 0; i < M; ++i) {
            u -= rowEnergy[i];
            if (u < 0) {
                chosen = i;
                break;
            }
        }
    }
    if (rowEnergy[chosen] <= 0) return false;
    const double norm0 = std::sqrt(rowEnergy[chosen]);
    for (int k = 0; k < K; ++k) s[k] = residual[static_cast<std::size_t>(chosen) * K + k] / norm0;
    for (int round = 0; round < 4; ++round) {
        std::fill(sum.begin(), sum.end(), cd(0, 0));
        for (int i = 0; i < M; i += stride) {
            int d;
            double c;
            bestLag(i, d, c);
            if (p.positive && c <= 0) continue;
            const cd* r = &residual[static_cast<std::size_t>(i) * K];
            for (int k = 0; k < K; ++k) {
                const int m = static_cast<int>((static_cast<long long>(k + 1) * d) % P);
                sum[k] += c * cd(p.unitCos[m], p.unitSin[m]) * r[k];
            }
        }
        double power = 0;
        for (int k = 0; k < K; ++k) power += std::norm(sum[k]);
        if (!(power > 0)) break;
        const double scale = 1.0 / std::sqrt(power);
        for (int k = 0; k < K; ++k) s[k] = sum[k] * scale;
    }
    for (int k = 0; k < K; ++k) state.S[j * K + k] = s[k];
    for (int i = 0; i < M; ++i) {
        int d;
        double c;
        bestLag(i, d, c);
        const double a = p.positive ? std::max(c, 0.0) : c;  // ||s|| = 1
        state.A(i, j) = a;
        state.T(i, j) = wrapDelay(d, P);
        cd* r = &residual[static_cast<std::size_t>(i) * K];
        for (int k = 0; k < K; ++k) {
            const int m = static_cast<int>((static_cast<long long>(k + 1) * d) % P);
            r[k] -= a * cd(p.unitCos[m], -p.unitSin[m]) * s[k];
        }
    }
    return true;
}

// Shift-invariant greedy start: the sources grown one after the other, each from the residual
// the previous ones leave.
State greedyInitialise(const Problem& p, SeededRandom* random) {
    const int n = p.sources, K = p.bins, M = p.rows;
    std::vector<cd> residual = p.spectra;
    State state;
    state.S.assign(static_cast<std::size_t>(n * K), cd(0, 0));
    state.A = Eigen::MatrixXd::Zero(M, n);
    state.T = Eigen::MatrixXd::Zero(M, n);
    for (int j = 0; j < n; ++j)
        if (!growSource(p, residual, random, j, state)) break;
    return state;
}

// Step I of the paper: |x_i(k)|^2 ~ sum_j |a_ij|^2 |S_j(k)|^2 by NMF gives the weights' and
// sources' magnitudes; the source phases come from step (a) at the starting delays (tau = 0 as
// in the paper, or random ones).
State nmfInitialise(const Problem& p, int nmfIterations, SeededRandom& random, bool zeroDelays) {
    const int n = p.sources, K = p.bins;
    Eigen::MatrixXd power(p.rows, K);
    for (int i = 0; i < p.rows; ++i)
        for (int k = 0; k < K; ++k) power(i, k) = std::norm(p.row(i)[k]);
    const NmfResult nmf = nonNegativeFactorisation(power, n, nmfIterations, random.next());
    State state;
    state.A = nmf.W.cwiseSqrt();
    state.T = Eigen::MatrixXd::Zero(p.rows, n);
    if (!zeroDelays)
        for (int i = 0; i < p.rows; ++i)
            for (int j = 0; j < n; ++j) state.T(i, j) = random.uniform(-p.bound, p.bound);
    state.S.assign(static_cast<std::size_t>(n * K), cd(0, 0));
    updateSources(p, state);
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < K; ++k) {
            const double magnitude = std::sqrt(nmf.H(j, k));
            cd& value = state.S[j * K + k];
            const double r = std::abs(value);
            value = r > 0 ? value * (magnitude / r) : cd(magnitude, 0);
        }
    return state;
}

// Random smooth sources (harmonic k drawn with amplitude ~ 1/k), every row placed by the global
// delay search: the start of signed fits' odd restarts. From step I, signed fits landed in the
// right basin in none of 96 measured restarts (the power spectra lose the signs that tell
// sources apart); from random sources, in about 1 of 10, as from the greedy start.
State randomSourcesInitialise(const Problem& p, SeededRandom& random) {
    const int n = p.sources, K = p.bins;
    State state;
    state.S.assign(static_cast<std::size_t>(n * K), cd(0, 0));
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < K; ++k) {
            const double amplitude = 1.0 / (1 + k);
            state.S[j * K + k] = cd(amplitude * random.uniform(-1, 1), amplitude * random.uniform(-1, 1));
        }
    state.A = Eigen::MatrixXd::Zero(p.rows, n);
    state.T = Eigen::MatrixXd::Zero(p.rows, n);
    state.rowCost = Eigen::Map<const Eigen::VectorXd>(p.energy.data(), p.rows);
    updateRows(p, state, std::vector<char>(static_cast<std::size_t>(p.rows), 1), p.candidates);
    return state;
}

}  // namespace

State initialise(const Problem& p, const SeparationOptions& options, int restart) {
    SeededRandom random(SeededRandom::mix(options.seed + static_cast<std::uint64_t>(restart)));
    State state;
    if (restart == 0)
        state = greedyInitialise(p, nullptr);
    else if (restart % 2 == 0)
        state = greedyInitialise(p, &random);
    else if (!p.positive)
        state = randomSourcesInitialise(p, random);
    else
        state = nmfInitialise(p, options.nmfIterations, random, restart == 1);
    for (int i = 0; i < p.rows; ++i)
        for (int j = 0; j < p.sources; ++j) state.T(i, j) = clampDelay(p, state.T(i, j));
    normalise(p, state);
    computeCosts(p, state);
    return state;
}

State replaceSources(const Problem& p, const State& state, const std::vector<int>& regrow) {
    const int n = p.sources, K = p.bins;
    State trial = state;
    for (int j : regrow) trial.A.col(j).setZero();
    std::vector<cd> residual = p.spectra;
    std::vector<cd> delayed(static_cast<std::size_t>(n * K));
    double tau[kMaxSources];
    for (int i = 0; i < p.rows; ++i) {
        for (int l = 0; l < n; ++l) tau[l] = trial.T(i, l);
        delaySources(p, trial.S.data(), tau, n, delayed.data());
        cd* r = &residual[static_cast<std::size_t>(i) * K];
        for (int l = 0; l < n; ++l)
            for (int k = 0; k < K; ++k) r[k] -= trial.A(i, l) * delayed[l * K + k];
    }
    for (int j : regrow) {
        growSource(p, residual, nullptr, j, trial);
        for (int i = 0; i < p.rows; ++i) trial.T(i, j) = clampDelay(p, trial.T(i, j));
    }
    normalise(p, trial);
    computeCosts(p, trial);
    return trial;
}

}  // namespace anechoic::detail
