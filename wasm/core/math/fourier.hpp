// Real-signal Fourier transforms (KissFFT, double precision) and circular delays.
#pragma once

#include <complex>
#include <cstddef>
#include <memory>
#include <vector>

namespace anechoic {

using Spectrum = std::vector<std::complex<double>>;

// Half spectrum of a real signal of length n: bins 0..n/2 (n/2+1 values), unnormalised
// (X_k = sum_t x_t e^{-2 pi i k t / n}).
Spectrum realFft(const std::vector<double>& signal);

// Inverse of realFft for a signal of length n (bins beyond n/2 are implied by symmetry).
std::vector<double> inverseRealFft(const Spectrum& halfSpectrum, std::size_t n);

// x(t - delay) for a periodic, band-limited x, with a fractional delay in samples.
// The Nyquist bin of an even-length signal keeps only its real part of the ramp, so
// the result stays real and a delay of whole samples is an exact circular shift.
std::vector<double> circularDelay(const std::vector<double>& signal, double delaySamples);

// Transforms of one fixed length, with the twiddle factors computed once: the separation
// engine runs thousands of short transforms per iteration. The transforms are const and
// use caller-owned scratch, so one plan can serve several threads.
class FourierPlan {
public:
    explicit FourierPlan(std::size_t n);
    ~FourierPlan();
    FourierPlan(const FourierPlan&) = delete;
    FourierPlan& operator=(const FourierPlan&) = delete;

    std::size_t size() const { return n_; }

    // halfSpectrum[0..n/2] of the real signal[0..n-1] (same convention as realFft).
    void forward(const double* signal, std::complex<double>* halfSpectrum, Spectrum& scratch) const;

    // signal[t] = (1/n) (H_0 + 2 Re sum_{k=1}^{bins-1} H_k e^{2 pi i k t / n}) for bins-1 < n/2,
    // i.e. the real signal whose spectrum has the given low bins and zeros above them.
    void inverseLowBins(const std::complex<double>* lowBins, std::size_t bins, double* signal, Spectrum& scratch) const;

private:
    struct Kernels;
    std::size_t n_;
    std::unique_ptr<Kernels> kernels_;
};

}  // namespace anechoic
