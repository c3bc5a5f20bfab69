#include "time_normalise.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {

std::vector<double> normaliseCycle(const FrameSignal& x, int start, int end, int samples, bool removeDrift) {
    const int m = end - start;
    if (m < 2 || samples < 1)
        throw std::invalid_argument("a cycle needs at least 2 frames and 1 sample (got frames " +
                                    std::to_string(start) + ".." + std::to_string(end) + ", " +
                                    std::to_string(samples) + " samples)");
    const double drift = removeDrift ? x(end) - x(start) : 0.0;
    std::vector<double> y(m);
    for (int t = 0; t < m; ++t) y[t] = x(start + t) - drift * t / m;
    // DFT of the m cycle values (m is a few dozen to a few hundred frames: direct is fine).
    constexpr double kTwoPi = 6.28318530717958647692;
    const int half = m / 2;
    std::vector<double> re(half + 1, 0.0), im(half + 1, 0.0);
    for (int k = 0; k <= half; ++k)
        for (int t = 0; t < m; ++t) {
            const double phase = kTwoPi * k * t / m;
            re[k] += y[t] * std::cos(phase);
            im[k] -= y[t] * std::sin(phase);
        }
    std::vector<double> out(samples);
    for (int s = 0; s < samples; ++s) {
        const double u = static_cast<double>(s) * m / samples;  // position in frames
        double v = re[0];
        for (int k = 1; k <= half; ++k) {
            // The Nyquist bin of an even m counts once, as a cosine: this keeps the result real
            // and still passes through every frame value.
            const double weight = (m % 2 == 0 && k == half) ? 1.0 : 2.0;
            const double phase = kTwoPi * k * u / m;
            v += weight * (re[k] * std::cos(phase) - im[k] * std::sin(phase));
        }
        out[s] = v / m;
    }
    return out;
}

std::vector<double> normaliseClip(const FrameSignal& x, int frameCount, int samples) {
    if (frameCount < 2 || samples < 2)
        throw std::invalid_argument("a clip needs at least 2 frames and 2 samples (got " + std::to_string(frameCount) +
                                    " frames, " + std::to_string(samples) + " samples)");
    const int n = frameCount;
    std::vector<double> y(n), second(n, 0.0), c(n, 0.0);
    for (int t = 0; t < n; ++t) y[t] = x(t);
    // Natural cubic spline through every frame (tridiagonal system, Thomas algorithm).
    for (int i = 1; i + 1 < n; ++i) {
        const double rhs = 6.0 * (y[i + 1] - 2.0 * y[i] + y[i - 1]);
        const double denominator = 4.0 - c[i - 1];
        c[i] = 1.0 / denominator;
        second[i] = (rhs - second[i - 1]) / denominator;
    }
    for (int i = n - 2; i >= 1; --i) second[i] -= c[i] * second[i + 1];
    std::vector<double> out(samples);
    for (int s = 0; s < samples; ++s) {
        const double u = static_cast<double>(s) * (n - 1) / (samples - 1);
        const int i = std::min(n - 2, static_cast<int>(std::floor(u)));
        const double a = u - i, b = 1.0 - a;
        out[s] = b * y[i] + a * y[i + 1] + ((b * b * b - b) * second[i] + (a * a * a - a) * second[i + 1]) / 6.0;
    }
    return out;
}

}  // namespace anechoic
