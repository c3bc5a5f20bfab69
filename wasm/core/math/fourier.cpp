#include "fourier.hpp"

#include "portable_math.hpp"

#include <kissfft/kissfft.hh>

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {

namespace {
using portable::kPi;
}

Spectrum realFft(const std::vector<double>& signal) {
    const std::size_t n = signal.size();
    if (n == 0) throw std::invalid_argument("realFft: the signal is empty");
    // kissfft's transform_real needs an even length; the complex transform covers the rest.
    std::vector<std::complex<double>> in(signal.begin(), signal.end()), out(n);
    kissfft<double>(n, false).transform(in.data(), out.data());
    out.resize(n / 2 + 1);
    return out;
}

std::vector<double> inverseRealFft(const Spectrum& halfSpectrum, std::size_t n) {
    if (n == 0 || halfSpectrum.size() != n / 2 + 1)
        throw std::invalid_argument("inverseRealFft: expected " + std::to_string(n / 2 + 1) + " bins for length " +
                                    std::to_string(n) + ", got " + std::to_string(halfSpectrum.size()));
    std::vector<std::complex<double>> full(n), out(n);
    for (std::size_t k = 0; k < halfSpectrum.size(); ++k) full[k] = halfSpectrum[k];
    for (std::size_t k = halfSpectrum.size(); k < n; ++k) full[k] = std::conj(halfSpectrum[n - k]);
    kissfft<double>(n, true).transform(full.data(), out.data());
    std::vector<double> signal(n);
    for (std::size_t t = 0; t < n; ++t) signal[t] = out[t].real() / static_cast<double>(n);
    return signal;
}

std::vector<double> circularDelay(const std::vector<double>& signal, double delaySamples) {
    const std::size_t n = signal.size();
    Spectrum spectrum = realFft(signal);
    for (std::size_t k = 0; k < spectrum.size(); ++k) {
        const double phase = -2.0 * kPi * static_cast<double>(k) * delaySamples / static_cast<double>(n);
        if (n % 2 == 0 && k == n / 2)
            spectrum[k] *= std::cos(phase);
        else
            spectrum[k] *= std::polar(1.0, phase);
    }
    return inverseRealFft(spectrum, n);
}

struct FourierPlan::Kernels {
    kissfft<double> forward, inverse;
    explicit Kernels(std::size_t n) : forward(n, false), inverse(n, true) {}
};

FourierPlan::FourierPlan(std::size_t n) : n_(n) {
    if (n == 0) throw std::invalid_argument("FourierPlan: the length is zero");
    kernels_ = std::make_unique<Kernels>(n);
}

FourierPlan::~FourierPlan() = default;

void FourierPlan::forward(const double* signal, std::complex<double>* halfSpectrum, Spectrum& scratch) const {
    scratch.resize(2 * n_);
    for (std::size_t t = 0; t < n_; ++t) scratch[t] = signal[t];
    kernels_->forward.transform(scratch.data(), scratch.data() + n_);
    for (std::size_t k = 0; k <= n_ / 2; ++k) halfSpectrum[k] = scratch[n_ + k];
}

void FourierPlan::inverseLowBins(const std::complex<double>* lowBins, std::size_t bins, double* signal,
                                 Spectrum& scratch) const {
    if (bins == 0 || 2 * (bins - 1) >= n_)
        throw std::invalid_argument("FourierPlan::inverseLowBins: " + std::to_string(bins) +
                                    " bins do not stay below the Nyquist bin of length " + std::to_string(n_));
    scratch.assign(2 * n_, std::complex<double>(0.0, 0.0));
    scratch[0] = lowBins[0];
    for (std::size_t k = 1; k < bins; ++k) {
        scratch[k] = lowBins[k];
        scratch[n_ - k] = std::conj(lowBins[k]);
    }
    kernels_->inverse.transform(scratch.data(), scratch.data() + n_);
    const double scale = 1.0 / static_cast<double>(n_);
    for (std::size_t t = 0; t < n_; ++t) signal[t] = scratch[n_ + t].real() * scale;
}

}  // namespace anechoic
