#include "anechoic_synthetic.hpp"

#include "portable_math.hpp"
#include "seeded_random.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {

SyntheticMixture makeSyntheticMixture(const SyntheticMixtureOptions& o) {
    if (o.rows < 1 || o.samples < 3 || o.sources < 1 || o.harmonics < 1 || 2 * o.harmonics >= o.samples)
        throw std::invalid_argument(
            "makeSyntheticMixture: need rows >= 1, sources >= 1 and 1 <= harmonics < samples / 2");
    if (o.cycles < 1) throw std::invalid_argument("makeSyntheticMixture: cycles must be >= 1");
    SeededRandom random(o.seed);
    const double pi = portable::kPi;
    SyntheticMixture m;
    m.sources.period = o.samples;
    m.sources.coefficients = Eigen::MatrixXcd::Zero(o.sources, o.harmonics + 1);
    for (int j = 0; j < o.sources; ++j) {
        double power = 0;
        for (int k = 1; k <= o.harmonics; ++k) {
            const double magnitude = std::pow(k, -o.harmonicDecay) * (0.5 + random.uniform());
            m.sources.coefficients(j, k) = std::polar(magnitude, random.uniform(-pi, pi));
            power += 2 * magnitude * magnitude;
        }
        // Unit RMS: (1/N) sum_t s^2 = (1/N^2) sum over both half spectra of |S_k|^2.
        m.sources.coefficients.row(j) *= o.samples / std::sqrt(power);
    }
    const double reach = o.maxDelay < 0 ? o.samples / 2.0 : o.maxDelay;
    m.weights.resize(o.rows, o.sources);
    m.delays.resize(o.rows, o.sources);
    m.rowMeans.resize(o.rows);
    for (int i = 0; i < o.rows; ++i) {
        const int first = i - i % o.cycles;  // the trial's first cycle
        const bool firstCycle = i == first;
        for (int j = 0; j < o.sources; ++j) {
            if (firstCycle) {
                double w = random.uniform(o.minWeight, 1.0);
                if (!o.positive && random.uniform() < 0.5) w = -w;
                m.weights(i, j) = w;
                m.delays(i, j) = random.uniform(-reach, reach);
            } else {
                m.weights(i, j) = m.weights(first, j) * (1 + o.weightJitter * random.uniform(-1.0, 1.0));
                m.delays(i, j) = m.delays(first, j) + o.delayJitter * random.uniform(-1.0, 1.0);
            }
        }
        m.rowMeans(i) = random.uniform(-o.rowMeanScale, o.rowMeanScale);
    }
    m.clean = reconstructRows(m.sources, m.weights, m.delays, m.rowMeans, o.samples);
    const double rms = std::sqrt((m.clean.colwise() - m.rowMeans).squaredNorm() / static_cast<double>(m.clean.size()));
    m.X = m.clean;
    if (o.noise > 0)
        for (Eigen::Index e = 0; e < m.X.size(); ++e) m.X.data()[e] += o.noise * rms * random.normal();
    return m;
}

}  // namespace anechoic
