// Real-signal Fourier transforms (KissFFT, double precision) and circular delays.
#pragma once

#include <complex>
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

}  // namespace anechoic
