// The template curves of the demo walker: keypoints of normative gait, interpolated and fitted
// by Fourier series once.
#include "detail/gait_template.hpp"

#include <vector>

namespace anechoic::detail {

namespace {

using portable::kPi;

struct Keypoint {
    double percent;  // of the ipsilateral gait cycle, heel strike at 0, toe-off at 60
    double degrees;
};

// Normative shapes of level walking at a comfortable speed (after Perry, "Gait Analysis",
// and Winter's normative data), smoothed by the 8-harmonic fit below.
const std::vector<Keypoint>& keypoints(int angle) {
    static const std::vector<Keypoint> table[kGaitAngleCount] = {
        /* PelvisTilt: about 8 deg anterior, so thighs lean 8 deg less than the clinical hip angle */
        {{0, 8}, {10, 7}, {25, 9}, {40, 8.5}, {50, 8}, {60, 7}, {75, 9}, {90, 8.5}},
        /* PelvisObliquity */ {{0, 0}, {12, 4.5}, {30, 2}, {50, 0}, {62, -4.5}, {80, -2}},
        /* PelvisRotation */ {{0, 4.5}, {10, 4}, {30, -1}, {50, -4.5}, {60, -4}, {80, 1}},
        /* TrunkFlexion */ {{0, 3}, {12, 4}, {30, 2.5}, {50, 3}, {62, 4}, {80, 2.5}},
        /* TrunkLateral */ {{0, 0}, {20, 1.5}, {50, 0}, {70, -1.5}},
        /* ThoraxRotation */ {{0, -3}, {25, 0}, {50, 3}, {75, 0}},
        /* NeckFlexion */ {{0, -1}, {25, 0}, {50, -1}, {75, 0}},
        /* HeadFlexion */ {{0, -4}, {15, -2}, {35, -3.5}, {50, -4}, {65, -2}, {85, -3.5}},
        /* HipFlexion: flexed at heel strike, extension peak in late stance, flexion peak in late swing */
        {{0, 30},
         {10, 27},
         {20, 18},
         {30, 8},
         {40, 0},
         {50, -8},
         {55, -10},
         {60, -5},
         {65, 2},
         {70, 12},
         {75, 22},
         {80, 30},
         {87, 34},
         {95, 32}},
        /* HipAdduction */ {{0, 0}, {10, 4}, {20, 6}, {35, 4}, {50, 0}, {60, -4}, {70, -5}, {85, -2}},
        /* HipRotation: slightly external on average, so the toes point out */
        {{0, -1}, {15, 2}, {40, -1}, {60, -6}, {80, -7}, {95, -3}},
        /* KneeFlexion: loading peak ~18 at 15 %, nearly straight at 40 %, swing peak ~60 at 72 % */
        {{0, 4},
         {5, 10},
         {12, 17},
         {15, 18},
         {20, 15},
         {30, 8},
         {40, 5},
         {45, 6},
         {50, 12},
         {55, 23},
         {60, 38},
         {65, 52},
         {70, 59},
         {73, 60},
         {78, 55},
         {85, 38},
         {90, 20},
         {95, 7}},
        /* AnkleDorsiflexion: plantarflexion after heel strike, dorsiflexion in stance, push-off */
        {{0, 0},
         {8, -5},
         {15, 0},
         {25, 5},
         {35, 8},
         {45, 11},
         {50, 9},
         {55, 2},
         {60, -10},
         {63, -16},
         {66, -18},
         {70, -12},
         {75, -5},
         {80, -1},
         {85, 1},
         {92, 1}},
        /* ToeExtension */ {{0, 10}, {8, 0}, {40, 0}, {50, 12}, {58, 30}, {65, 20}, {72, 8}, {85, 2}, {95, 8}},
        /* ClavicleProtraction: with the arm swinging forward */ {{5, -3}, {30, 0}, {55, 3}, {80, 0}},
        /* ClavicleElevation */ {{0, 1}, {20, -0.5}, {50, 1}, {70, -0.5}},
        /* ShoulderFlexion: arm back at ipsilateral heel strike, forward at mid-cycle */
        {{0, -19}, {5, -20}, {20, -14}, {35, -2}, {50, 8}, {57, 10}, {70, 4}, {85, -10}},
        /* ShoulderAbduction */ {{0, 8}, {15, 9.5}, {35, 7}, {50, 8}, {65, 9.5}, {85, 7}},
        /* ElbowFlexion: most flexed when the arm is forward */ {{5, 12}, {30, 18}, {58, 30}, {80, 22}},
        /* WristFlexion */ {{0, 5}, {25, 7}, {50, 10}, {75, 7}},
    };
    return table[angle];
}

// Periodic cubic Hermite (Catmull-Rom tangents) through the keypoints, at `percent`.
double interpolateKeypoints(const std::vector<Keypoint>& points, double percent) {
    const int n = static_cast<int>(points.size());
    auto at = [&](int i) {  // keypoint i of the periodic extension
        const int wraps = (i >= 0 ? i / n : -((-i + n - 1) / n));
        const Keypoint& k = points[i - wraps * n];
        return Keypoint{k.percent + 100.0 * wraps, k.degrees};
    };
    int i = -1;
    while (at(i + 1).percent <= percent) ++i;
    const Keypoint a = at(i), b = at(i + 1), before = at(i - 1), after = at(i + 2);
    const double h = b.percent - a.percent;
    const double ma = (b.degrees - before.degrees) / (b.percent - before.percent);
    const double mb = (after.degrees - a.degrees) / (after.percent - a.percent);
    const double u = (percent - a.percent) / h, u2 = u * u, u3 = u2 * u;
    return (2 * u3 - 3 * u2 + 1) * a.degrees + (u3 - 2 * u2 + u) * h * ma + (-2 * u3 + 3 * u2) * b.degrees +
           (u3 - u2) * h * mb;
}

}  // namespace

const std::array<Harmonics, kGaitAngleCount>& templateHarmonics() {
    static const std::array<Harmonics, kGaitAngleCount> fitted = [] {
        constexpr int samples = 200;
        std::array<Harmonics, kGaitAngleCount> out{};
        for (int a = 0; a < kGaitAngleCount; ++a) {
            for (int n = 0; n < samples; ++n) {
                const double y = interpolateKeypoints(keypoints(a), 100.0 * n / samples);
                out[a].mean += y / samples;
                for (int k = 0; k < kGaitHarmonics; ++k) {
                    const double theta = 2 * kPi * (k + 1) * n / samples;
                    out[a].cosine[k] += 2.0 / samples * y * portable::portableCos(theta);
                    out[a].sine[k] += 2.0 / samples * y * portable::portableSin(theta);
                }
            }
        }
        return out;
    }();
    return fitted;
}

double evaluateHarmonics(const Harmonics& h, const PhaseBasis& basis) {
    double sum = 0;
    for (int k = 0; k < kGaitHarmonics; ++k) sum += h.cosine[k] * basis.cosine[k] + h.sine[k] * basis.sine[k];
    return sum;
}

Harmonics shapeHarmonics(const Harmonics& h, const AngleShape& shape) {
    Harmonics out;
    out.mean = h.mean;
    for (int k = 0; k < kGaitHarmonics; ++k) {
        const double g = shape.harmonicGain[k];
        const double cd = portable::portableCos(shape.harmonicShift[k]),
                     sd = portable::portableSin(shape.harmonicShift[k]);
        out.cosine[k] = g * (h.cosine[k] * cd - h.sine[k] * sd);
        out.sine[k] = g * (h.cosine[k] * sd + h.sine[k] * cd);
    }
    return out;
}

}  // namespace anechoic::detail
