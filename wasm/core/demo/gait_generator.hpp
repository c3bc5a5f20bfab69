// A kinematic model of human walking, independent of the anechoic mixture model.
//
// Each anatomical angle follows its own template gait curve (normative shapes after Perry
// and Winter: two knee-flexion peaks, hip extension in late stance, ankle push-off...),
// stored as 8 Fourier harmonics of the ipsilateral gait cycle. A walker bends the template:
// gains and phase shifts of single harmonics, amplitude and offset per angle and side, and
// a nonlinear phase warp that moves toe-off to the walker's stance fraction. Cycle-to-cycle
// variability, a speed-up and slow-down envelope and measurement error follow.
// The root is not prescribed: forward kinematics finds the lowest point of the feet and
// the stance foot is pinned to the ground, so the stride follows from leg length and
// joint angles and the feet do not slide.
#pragma once

#include "demo_skeleton.hpp"
#include "motion.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace anechoic {

constexpr int kGaitHarmonics = 8;

// Anatomical angles in degrees, positive = the named direction. Angles before
// kHipFlexion belong to the whole body and follow the right leg's cycle; the others
// exist once per side and follow their own leg's cycle (arms the ipsilateral leg's, so
// an arm swings forward while its leg swings back).
enum GaitAngle : int {
    kPelvisTilt,       // anterior
    kPelvisObliquity,  // right hip up
    kPelvisRotation,   // right hip forward
    kTrunkFlexion,     // forward lean of the chest in the world
    kTrunkLateral,     // lean towards the right
    kThoraxRotation,   // right shoulder forward
    kNeckFlexion,      // relative to the chest
    kHeadFlexion,      // relative to the neck
    kHipFlexion,
    kHipAdduction,
    kHipRotation,  // internal
    kKneeFlexion,
    kAnkleDorsiflexion,
    kToeExtension,  // toes up at the ball of the foot
    kClavicleProtraction,
    kClavicleElevation,
    kShoulderFlexion,  // relative to the chest, sagittal
    kShoulderAbduction,
    kElbowFlexion,
    kWristFlexion,
    kGaitAngleCount
};
inline bool isPerSideAngle(int angle) { return angle >= kHipFlexion; }

enum Side : int { kRight = 0, kLeft = 1 };

// How one walk's curve of one angle differs from the template.
struct AngleShape {
    double amplitude = 1;  // scales the excursion about the cycle mean
    double offset = 0;     // degrees added to the whole curve (posture), also when standing
    std::array<double, kGaitHarmonics> harmonicGain{1, 1, 1, 1, 1, 1, 1, 1};  // harmonic k+1
    std::array<double, kGaitHarmonics> harmonicShift{};                       // radians of harmonic k+1
};

struct GaitParameters {
    BodyProportions body;
    int fps = 60;
    double cycleSeconds = 1.1;    // stride time at full speed
    double stanceFraction = 0.6;  // toe-off as a fraction of the cycle, 0.57..0.66
    double startPhase = 0;        // right-leg phase at the first frame, cycles
    // Envelope, in gait cycles: the walk speeds up from slow walking (60 % of the excursions,
    // 75 % of the cadence), keeps its speed, and slows down again.
    double startCycles = 0.75, steadyCycles = 3, stopCycles = 0.75;
    // [angle][side]; whole-body angles use side kRight only.
    std::array<std::array<AngleShape, 2>, kGaitAngleCount> shapes{};
    double cycleAmplitudeJitter = 0.03;  // sd of a per-cycle factor on every excursion
    double cyclePeriodJitter = 0.02;     // sd of a per-cycle factor on the cycle duration
    double angleJitter = 0.04;           // sd of a per-cycle factor on each angle's excursion
    // Measurement error on every rotation channel and on the root position: slow (low-pass,
    // 0.1 s) error of this sd plus 15 % of it as white jitter.
    double angleNoiseDegrees = 0.3;
    double positionNoiseCm = 0.1;
    std::uint64_t seed = 0;  // variability and noise
};

struct GeneratedWalk {
    Motion motion;
    std::vector<double> progress;  // per frame: right-leg gait cycles since the first frame
    std::vector<double> envelope;  // per frame: 0 slow .. 1 full walking
    // Per frame, noise-free ground-truth angles: [angle * 2 + side].
    std::vector<std::array<double, 2 * kGaitAngleCount>> angles;
};

// Throws std::invalid_argument for parameters outside the ranges above.
GeneratedWalk generateWalk(const GaitParameters& parameters);

}  // namespace anechoic
