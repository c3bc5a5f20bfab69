// The demo walker's template curves: normative joint-angle shapes of level walking as Fourier
// series (kGaitHarmonics harmonics per angle), and a walker's reshaping of them.
#pragma once

#include "gait_generator.hpp"
#include "portable_math.hpp"

#include <array>

namespace anechoic::detail {

struct Harmonics {
    double mean = 0;
    std::array<double, kGaitHarmonics> cosine{}, sine{};
};

// The templates' Fourier series, fitted once from densely sampled keypoint curves (after
// Perry, "Gait Analysis", and Winter's normative data).
const std::array<Harmonics, kGaitAngleCount>& templateHarmonics();

// cos and sin of 2 pi k phase for k = 1..8, shared by every angle of one leg's cycle.
struct PhaseBasis {
    std::array<double, kGaitHarmonics> cosine{}, sine{};
    explicit PhaseBasis(double phase) {
        using portable::kPi;
        const double c1 = portable::portableCos(2 * kPi * phase), s1 = portable::portableSin(2 * kPi * phase);
        double c = c1, s = s1;
        for (int k = 0; k < kGaitHarmonics; ++k) {
            cosine[k] = c;
            sine[k] = s;
            const double next = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = next;
        }
    }
};

// Sum of the harmonics (without the mean).
double evaluateHarmonics(const Harmonics& h, const PhaseBasis& basis);

// A walker's harmonics: gain g and phase shift d of harmonic k turn a cos + b sin into
// g (a cos(x - d) + b sin(x - d)).
Harmonics shapeHarmonics(const Harmonics& h, const AngleShape& shape);

}  // namespace anechoic::detail
