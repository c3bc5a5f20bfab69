#include "lasso.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace anechoic {

double softThreshold(double z, double threshold) {
    if (z > threshold) return z - threshold;
    if (z < -threshold) return z + threshold;
    return 0.0;
}

namespace {

void checkCells(const OneHotCells& cells, double gamma) {
    if (cells.count.rows() != cells.sum.rows() || cells.count.cols() != cells.sum.cols())
        throw std::invalid_argument("one-hot lasso: cell counts and sums differ in shape");
    if (cells.groups() < 1 || cells.styles() < 1) throw std::invalid_argument("one-hot lasso: no cells");
    if (!(gamma >= 0) || !std::isfinite(gamma))
        throw std::invalid_argument("one-hot lasso: gamma must be a finite number >= 0, got " + std::to_string(gamma));
    if ((cells.count.array() < 0).any()) throw std::invalid_argument("one-hot lasso: negative cell count");
}

// Count-weighted mean of the intercepts of observed groups, given to groups without observations.
void fillEmptyGroups(const OneHotCells& cells, Eigen::VectorXd& intercepts) {
    const Eigen::VectorXd groupCounts = cells.count.rowwise().sum();
    const double total = groupCounts.sum();
    double mean = 0;
    for (int g = 0; g < cells.groups(); ++g)
        if (groupCounts[g] > 0) mean += groupCounts[g] * intercepts[g];
    mean = total > 0 ? mean / total : 0.0;
    for (int g = 0; g < cells.groups(); ++g)
        if (groupCounts[g] <= 0) intercepts[g] = mean;
}

// At or above gammaMax every effect is 0 and the intercepts are the group means. Returned
// directly so that gamma = gammaMax gives exact zeros despite rounding in the general path.
bool allEffectsVanish(const OneHotCells& cells, double gamma, OneHotLassoSolution& solution) {
    if (!(gamma > 0) || gamma < gammaMax(cells)) return false;
    const Eigen::VectorXd groupCounts = cells.count.rowwise().sum();
    const Eigen::VectorXd groupSums = cells.sum.rowwise().sum();
    solution.intercepts = Eigen::VectorXd::Zero(cells.groups());
    for (int g = 0; g < cells.groups(); ++g)
        if (groupCounts[g] > 0) solution.intercepts[g] = groupSums[g] / groupCounts[g];
    fillEmptyGroups(cells, solution.intercepts);
    solution.effects = Eigen::VectorXd::Zero(cells.styles());
    return true;
}

}  // namespace

OneHotLassoSolution solveSingleGroup(const OneHotCells& cells, double gamma) {
    checkCells(cells, gamma);
    if (cells.groups() != 1) throw std::invalid_argument("one-hot lasso: the closed form needs exactly one group");
    OneHotLassoSolution zero;
    if (allEffectsVanish(cells, gamma, zero)) return zero;
    const int styles = cells.styles();
    const Eigen::VectorXd n = cells.count.row(0).transpose();
    const Eigen::VectorXd s = cells.sum.row(0).transpose();
    const double n0 = n[0];
    const double m0 = n0 > 0 ? s[0] / n0 : 0.0;
    const double total = n.sum();

    auto h = [&](double x) {
        double value = n0 * (x - m0);
        for (int k = 1; k < styles; ++k)
            if (n[k] > 0) value += std::clamp(n[k] * x - s[k], -gamma / 2, gamma / 2);
        return value;
    };
    std::vector<double> points;
    for (int k = 1; k < styles; ++k)
        if (n[k] > 0) {
            const double mk = s[k] / n[k];
            points.push_back(mk - gamma / (2 * n[k]));
            points.push_back(mk + gamma / (2 * n[k]));
        }

    double a0 = 0;
    if (points.empty() || gamma == 0) {
        // gamma = 0: every style's effect absorbs its mean, so a_0 is the neutral mean; without
        // neutral observations any a_0 is optimal and the pooled mean is taken.
        a0 = n0 > 0 ? m0 : (total > 0 ? s.sum() / total : 0.0);
    } else {
        std::sort(points.begin(), points.end());
        std::vector<double> values(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) values[i] = h(points[i]);
        const std::size_t last = points.size() - 1;
        // Outside the breakpoints every clip is saturated and h has slope n0 (h(points[0]) < 0 and
        // h(points[last]) > 0 when n0 = 0, so these branches then never run).
        auto crossing = [&](std::size_t i) {  // root of h on [points[i], points[i + 1]]
            const double rise = values[i + 1] - values[i];
            return rise > 0 ? points[i] - values[i] * (points[i + 1] - points[i]) / rise : points[i];
        };
        double lo, hi;
        std::size_t first = 0;
        while (first <= last && values[first] < 0) ++first;
        if (first == 0)
            lo = points[0] - values[0] / n0;
        else if (first > last)
            lo = points[last] - values[last] / n0;
        else
            lo = crossing(first - 1);
        std::size_t after = points.size();  // one past the last index with h <= 0
        while (after > 0 && values[after - 1] > 0) --after;
        if (after == 0)
            hi = lo;
        else if (after - 1 == last)
            hi = points[last] - values[last] / n0;
        else
            hi = crossing(after - 1);
        a0 = 0.5 * (lo + hi);
    }

    OneHotLassoSolution solution;
    solution.intercepts = Eigen::VectorXd::Constant(1, a0);
    solution.effects = Eigen::VectorXd::Zero(styles);
    for (int k = 1; k < styles; ++k)
        if (n[k] > 0) solution.effects[k] = softThreshold(s[k] / n[k] - a0, gamma / (2 * n[k]));
    return solution;
}

OneHotLassoSolution solveByCoordinateDescent(const OneHotCells& cells, double gamma,
                                             const CoordinateDescentOptions& options,
                                             const OneHotLassoSolution& start) {
    checkCells(cells, gamma);
    OneHotLassoSolution zero;
    if (allEffectsVanish(cells, gamma, zero)) return zero;
    const int groups = cells.groups(), styles = cells.styles();
    const Eigen::VectorXd groupCounts = cells.count.rowwise().sum();
    const Eigen::VectorXd styleCounts = cells.count.colwise().sum().transpose();
    const Eigen::VectorXd groupSums = cells.sum.rowwise().sum();
    const Eigen::VectorXd styleSums = cells.sum.colwise().sum().transpose();
    const double total = groupCounts.sum();
    const double overallMean = total > 0 ? groupSums.sum() / total : 0.0;
    double scale = 0;
    for (int g = 0; g < groups; ++g)
        for (int k = 0; k < styles; ++k)
            if (cells.count(g, k) > 0)
                scale = std::max(scale, std::abs(cells.sum(g, k) / cells.count(g, k) - overallMean));
    if (scale == 0) scale = std::max(std::abs(overallMean), 1.0);
    const double step = options.tolerance * scale;

    OneHotLassoSolution x;
    x.effects = start.effects.size() == styles ? start.effects : Eigen::VectorXd::Zero(styles);
    x.effects[0] = 0;
    x.intercepts = Eigen::VectorXd::Zero(groups);
    auto updateIntercepts = [&] {  // exact given the effects: mean residual of each group
        double change = 0;
        for (int g = 0; g < groups; ++g) {
            if (groupCounts[g] <= 0) continue;
            const double mu = (groupSums[g] - cells.count.row(g).dot(x.effects)) / groupCounts[g];
            change = std::max(change, std::abs(mu - x.intercepts[g]));
            x.intercepts[g] = mu;
        }
        return change;
    };
    auto updateEffects = [&] {  // exact given the intercepts: soft-thresholded mean residual
        double change = 0;
        for (int k = 1; k < styles; ++k) {
            double c = 0;
            if (styleCounts[k] > 0) {
                const double z = (styleSums[k] - cells.count.col(k).dot(x.intercepts)) / styleCounts[k];
                c = softThreshold(z, gamma / (2 * styleCounts[k]));
            }
            change = std::max(change, std::abs(c - x.effects[k]));
            x.effects[k] = c;
        }
        return change;
    };
    // The slow direction of the two blocks is a common shift (every mu_g + d, every observed
    // c_k - d), which changes only the neutral predictions: minimise exactly along it too,
    //     A d^2 - 2 B d + gamma sum_k |c_k - d|,  A = neutral count, B = neutral residual sum,
    // a strictly convex piecewise quadratic whose kinks are the c_k.
    const double neutralCount = styleCounts[0];
    std::vector<double> kinks;
    auto updateShift = [&] {
        if (neutralCount <= 0) return 0.0;
        const double B = styleSums[0] - cells.count.col(0).dot(x.intercepts);
        kinks.clear();
        for (int k = 1; k < styles; ++k)
            if (styleCounts[k] > 0) kinks.push_back(x.effects[k]);
        std::sort(kinks.begin(), kinks.end());
        const int K = static_cast<int>(kinks.size());
        double d = 0;
        bool found = false;
        for (int below = 0; below <= K && !found; ++below) {  // smooth piece with `below` kinks under d
            const double candidate = (B - 0.5 * gamma * (2 * below - K)) / neutralCount;
            const bool inside =
                (below == 0 || candidate >= kinks[below - 1]) && (below == K || candidate <= kinks[below]);
            if (inside) d = candidate, found = true;
        }
        for (int j = 0; j < K && !found; ++j) {  // otherwise the minimum sits on a kink
            const double left = neutralCount * kinks[j] - B + 0.5 * gamma * (2 * j - K);
            if (left <= 0 && left + gamma >= 0) d = kinks[j], found = true;
        }
        if (!found || d == 0) return 0.0;
        for (int g = 0; g < groups; ++g) x.intercepts[g] += d;
        for (int k = 1; k < styles; ++k)
            if (styleCounts[k] > 0) x.effects[k] = x.effects[k] == d ? 0.0 : x.effects[k] - d;
        return std::abs(d);
    };
    updateIntercepts();
    x.converged = false;
    for (x.sweeps = 1; x.sweeps <= options.maxSweeps; ++x.sweeps) {
        const double change = std::max({updateEffects(), updateIntercepts(), updateShift()});
        if (change <= step) {
            x.converged = true;
            break;
        }
    }
    x.sweeps = std::min(x.sweeps, options.maxSweeps);
    fillEmptyGroups(cells, x.intercepts);
    return x;
}

double gammaMax(const OneHotCells& cells) {
    checkCells(cells, 0);
    const Eigen::VectorXd groupCounts = cells.count.rowwise().sum();
    const Eigen::VectorXd groupSums = cells.sum.rowwise().sum();
    Eigen::VectorXd groupMeans = Eigen::VectorXd::Zero(cells.groups());
    for (int g = 0; g < cells.groups(); ++g)
        if (groupCounts[g] > 0) groupMeans[g] = groupSums[g] / groupCounts[g];
    double result = 0;
    for (int k = 1; k < cells.styles(); ++k)
        result = std::max(result, 2 * std::abs(cells.sum.col(k).sum() - cells.count.col(k).dot(groupMeans)));
    return result;
}

double kktViolation(const OneHotCells& cells, double gamma, const OneHotLassoSolution& solution) {
    checkCells(cells, gamma);
    Eigen::MatrixXd residual = cells.sum;  // residual sums per cell
    for (int g = 0; g < cells.groups(); ++g)
        for (int k = 0; k < cells.styles(); ++k)
            residual(g, k) -= cells.count(g, k) * (solution.intercepts[g] + solution.effects[k]);
    double worst = 0;
    for (int g = 0; g < cells.groups(); ++g) worst = std::max(worst, std::abs(2 * residual.row(g).sum()));
    for (int k = 1; k < cells.styles(); ++k) {
        const double gradient = -2 * residual.col(k).sum();  // of the squared error
        const double c = solution.effects[k];
        worst = std::max(
            worst, c != 0 ? std::abs(gradient + gamma * (c > 0 ? 1 : -1)) : std::max(0.0, std::abs(gradient) - gamma));
    }
    return worst;
}

}  // namespace anechoic
