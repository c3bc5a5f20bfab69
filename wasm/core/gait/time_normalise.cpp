#include "time_normalise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {

namespace {
constexpr double kTwoPi = 6.28318530717958647692;

struct Twiddles {
    int frames = 0, samples = 0;
    std::vector<double> cosFrame, sinFrame, cosSample, sinSample;  // at 2 pi j / frames, 2 pi j / samples
};

// The tables of the last (frames, samples) asked for: a corpus has few distinct cycle lengths.
const Twiddles& twiddles(int frames, int samples) {
    thread_local Twiddles w;
    if (w.frames == frames && w.samples == samples) return w;
    const auto fill = [](int count, std::vector<double>& c, std::vector<double>& s) {
        c.resize(count);
        s.resize(count);
        for (int j = 0; j < count; ++j) {
            c[j] = std::cos(kTwoPi * j / count);
            s[j] = std::sin(kTwoPi * j / count);
        }
    };
    fill(frames, w.cosFrame, w.sinFrame);
    fill(samples, w.cosSample, w.sinSample);
    w.frames = frames;
    w.samples = samples;
    return w;
}
}  // namespace

std::vector<double> normaliseCycle(const FrameSignal& x, int start, int end, int samples, bool removeDrift) {
    const int m = end - start;
    if (m < 2 || samples < 1)
        throw std::invalid_argument("a cycle needs at least 2 frames and 1 sample (got frames " +
                                    std::to_string(start) + ".." + std::to_string(end) + ", " +
                                    std::to_string(samples) + " samples)");
    const double drift = removeDrift ? x(end) - x(start) : 0.0;
    std::vector<double> y(m);
    for (int t = 0; t < m; ++t) y[t] = x(start + t) - drift * t / m;
    // DFT of the m cycle values (m is a few dozen to a few hundred frames: direct is fine), with
    // the sines and cosines from tables: phase 2 pi k t / m only takes the m values 2 pi j / m
    // (j = k t mod m), and the resampling phase 2 pi k u / m = 2 pi k s / samples the samples
    // values 2 pi j / samples. Calling sin and cos for every term made this the cost of the
    // synthesis model (every channel of every kept cycle; 16 s of the page's analysis).
    const Twiddles& w = twiddles(m, samples);
    const int half = m / 2;
    std::vector<double> re(half + 1, 0.0), im(half + 1, 0.0);
    for (int k = 0; k <= half; ++k)
        for (int t = 0, j = 0; t < m; ++t, j = j + k < m ? j + k : j + k - m) {
            re[k] += y[t] * w.cosFrame[j];
            im[k] -= y[t] * w.sinFrame[j];
        }
    std::vector<double> out(samples);
    for (int s = 0; s < samples; ++s) {
        double v = re[0];
        for (int k = 1, j = s; k <= half; ++k, j = j + s < samples ? j + s : j + s - samples) {
            // The Nyquist bin of an even m counts once, as a cosine: this keeps the result real
            // and still passes through every frame value.
            const double weight = (m % 2 == 0 && k == half) ? 1.0 : 2.0;
            v += weight * (re[k] * w.cosSample[j] - im[k] * w.sinSample[j]);
        }
        out[s] = v / m;
    }
    return out;
}

void rotateCycle(std::vector<double>& cycle, double phase) {
    const int n = static_cast<int>(cycle.size());
    if (n == 0) return;
    const int shift = ((static_cast<int>(std::lround(phase * n)) % n) + n) % n;
    std::rotate(cycle.begin(), cycle.begin() + shift, cycle.end());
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
