#include "gait_generator.hpp"

#include "portable_math.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace anechoic {
namespace {

using portable::axisRotation;
using portable::conjugate;
using portable::kPi;
using portable::Quat;
using portable::Vec3;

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

const char* const kAngleNames[kGaitAngleCount] = {
    "PelvisTilt",        "PelvisObliquity", "PelvisRotation",    "TrunkFlexion", "TrunkLateral",
    "ThoraxRotation",    "NeckFlexion",     "HeadFlexion",       "HipFlexion",   "HipAdduction",
    "HipRotation",       "KneeFlexion",     "AnkleDorsiflexion", "ToeExtension", "ClavicleProtraction",
    "ClavicleElevation", "ShoulderFlexion", "ShoulderAbduction", "ElbowFlexion", "WristFlexion"};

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

struct Harmonics {
    double mean = 0;
    std::array<double, kGaitHarmonics> cosine{}, sine{};
};

// The templates' Fourier series, fitted once from densely sampled keypoint curves.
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

// cos and sin of 2 pi k phase for k = 1..8, shared by every angle of one leg's cycle.
struct PhaseBasis {
    std::array<double, kGaitHarmonics> cosine{}, sine{};
    explicit PhaseBasis(double phase) {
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
double evaluateHarmonics(const Harmonics& h, const PhaseBasis& basis) {
    double sum = 0;
    for (int k = 0; k < kGaitHarmonics; ++k) sum += h.cosine[k] * basis.cosine[k] + h.sine[k] * basis.sine[k];
    return sum;
}

// A walker's harmonics: gain g and phase shift d of harmonic k turn a cos + b sin into
// g (a cos(x - d) + b sin(x - d)).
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

double smoothstep(double x) {
    x = x < 0 ? 0 : (x > 1 ? 1 : x);
    return x * x * (3 - 2 * x);
}

// A joint that cannot hyperextend: a smooth max(x, 0).
double softNonNegative(double x) { return 0.5 * (x + std::sqrt(x * x + 1.0)); }

double fraction(double x) { return x - std::floor(x); }

// Minimum height of the swing foot above the stance foot (real walkers: 1-2 cm).
constexpr double kSwingClearanceCm = 1.5;
constexpr double kRollMarginCm = 0.2;
// A held trailing foot is let go over this part of the cycle before its toe-off.
constexpr double kReleaseCycles = 0.04;
// At the slow ends of a walk (envelope 0) excursions and cadence are this fraction of full walking.
constexpr double kSlowestAmplitude = 0.6;
constexpr double kSlowestCadence = 0.75;

// Random factors at whole cycles of progress, blended smoothly in between.
class CycleKnots {
public:
    CycleKnots(portable::PortableRandom& random, int knots, int channels, double sd) : channels_(channels) {
        values_.resize(static_cast<std::size_t>(knots) * channels);
        for (double& v : values_) v = 1.0 + sd * random.normal();
    }
    double at(double progress, int channel) const {
        const int knots = static_cast<int>(values_.size()) / channels_;
        const int i = std::min(static_cast<int>(std::floor(progress)), knots - 2);
        const double w = smoothstep(progress - i);
        const double a = values_[static_cast<std::size_t>(i) * channels_ + channel];
        const double b = values_[static_cast<std::size_t>(i + 1) * channels_ + channel];
        return a + (b - a) * w;
    }

private:
    int channels_;
    std::vector<double> values_;
};

// Motion-capture error is mostly slow (marker wobble, skin motion, solver), with a little
// jitter on top: per channel a first-order low-pass of white noise (time constant
// kNoiseSeconds, stationary sd `sd`) plus white noise of 15 % of that sd. Channels 0..2
// are the root position (cm), the rest rotations (degrees).
constexpr double kNoiseSeconds = 0.1;
class MeasurementError {
public:
    MeasurementError(std::uint64_t seed, int channels, int fps, double positionSd, double angleSd)
        : random_(seed), state_(static_cast<std::size_t>(channels)), sd_(static_cast<std::size_t>(channels), angleSd) {
        for (int c = 0; c < 3 && c < channels; ++c) sd_[c] = positionSd;
        keep_ = 1.0 - 1.0 / (kNoiseSeconds * fps);
        innovation_ = std::sqrt(1.0 - keep_ * keep_);
        for (std::size_t c = 0; c < state_.size(); ++c) state_[c] = sd_[c] * random_.normal();
    }
    double next(int channel) {
        double& e = state_[static_cast<std::size_t>(channel)];
        const double sd = sd_[static_cast<std::size_t>(channel)];
        e = keep_ * e + innovation_ * sd * random_.normal();
        return e + 0.15 * sd * random_.normal();
    }

private:
    portable::PortableRandom random_;
    std::vector<double> state_, sd_;
    double keep_ = 0, innovation_ = 0;
};

void check(bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("gait parameters: " + what);
}

void validate(const GaitParameters& p) {
    check(p.body.height >= 100 && p.body.height <= 250, "body height must be 100..250 cm");
    check(p.fps >= 10 && p.fps <= 1000, "fps must be 10..1000");
    check(p.cycleSeconds >= 0.6 && p.cycleSeconds <= 2.5, "cycle duration must be 0.6..2.5 s");
    check(p.stanceFraction >= 0.57 && p.stanceFraction <= 0.66, "stance fraction must be 0.57..0.66");
    check(p.startCycles > 0 && p.stopCycles > 0 && p.steadyCycles >= 0 &&
              p.startCycles + p.steadyCycles + p.stopCycles <= 50,
          "envelope must have positive start and stop and at most 50 cycles");
    check(p.cycleAmplitudeJitter >= 0 && p.cyclePeriodJitter >= 0 && p.angleJitter >= 0 && p.angleNoiseDegrees >= 0 &&
              p.positionNoiseCm >= 0 && p.cycleAmplitudeJitter <= 0.2 && p.cyclePeriodJitter <= 0.1 &&
              p.angleJitter <= 0.2,
          "jitter and noise must be non-negative (and jitter small)");
    check(std::isfinite(p.startPhase), "start phase must be finite");
}

// Segment orientations in the pelvis-centred world frame (no heading: the walk is along +Z).
struct Orientations {
    Quat segment[kDemoJointCount];
};

using AngleValues = std::array<double, 2 * kGaitAngleCount>;
inline double& angleOf(AngleValues& v, int angle, int side = kRight) { return v[2 * angle + side]; }
inline double angleOf(const AngleValues& v, int angle, int side = kRight) { return v[2 * angle + side]; }
double lateralSign(int side) { return side == kLeft ? 1.0 : -1.0; }  // the side's direction along X

// Pelvis, trunk, head and arms.
void orientUpperBody(const AngleValues& v, Orientations& o) {
    auto angle = [&](int a, int side = kRight) { return angleOf(v, a, side); };
    Quat* g = o.segment;
    g[kHips] = axisRotation(1, angle(kPelvisRotation)) * axisRotation(0, angle(kPelvisTilt)) *
               axisRotation(2, -angle(kPelvisObliquity));
    g[kSpine] = axisRotation(1, 0.5 * (angle(kPelvisRotation) + angle(kThoraxRotation))) *
                axisRotation(0, 0.5 * angle(kTrunkFlexion)) * axisRotation(2, 0.5 * angle(kTrunkLateral));
    g[kChest] = axisRotation(1, angle(kThoraxRotation)) * axisRotation(0, angle(kTrunkFlexion)) *
                axisRotation(2, angle(kTrunkLateral));
    g[kNeck] = g[kChest] * axisRotation(0, angle(kNeckFlexion));
    g[kHead] = g[kNeck] * axisRotation(0, angle(kHeadFlexion));
    for (int side : {kRight, kLeft}) {
        const double lateral = lateralSign(side);
        const int clavicle = side == kLeft ? kLeftShoulder : kRightShoulder;
        g[clavicle] = g[kChest] * axisRotation(1, -lateral * angle(kClavicleProtraction, side)) *
                      axisRotation(2, lateral * angle(kClavicleElevation, side));
        // The arm hangs from the T-pose by 90 deg minus abduction, then swings about the chest's lateral axis.
        g[clavicle + 1] = g[kChest] * axisRotation(0, -angle(kShoulderFlexion, side)) *
                          axisRotation(2, -lateral * (90.0 - angle(kShoulderAbduction, side)));
        // Elbow and wrist hinge about the hanging arm's forward-facing local Y axis.
        g[clavicle + 2] = g[clavicle + 1] * axisRotation(1, -lateral * angle(kElbowFlexion, side));
        g[clavicle + 3] = g[clavicle + 2] * axisRotation(1, -lateral * angle(kWristFlexion, side));
    }
}

// One leg: thigh, shank, foot and toes, and the foot's ground-contact points
// (heel, ball, toe tip) with the root at the origin.
struct Leg {
    Quat thigh, shank, foot, toes;
    Vec3 points[3];
};

struct LegGeometry {
    Vec3 hip[2], thigh, shank, ankleToBall, heel, toeTip;
};

Quat thighOrientation(const Quat& pelvis, const AngleValues& v, int side) {
    const double lateral = lateralSign(side);
    return pelvis * axisRotation(2, -lateral * angleOf(v, kHipAdduction, side)) *
           axisRotation(0, -angleOf(v, kHipFlexion, side)) * axisRotation(1, -lateral * angleOf(v, kHipRotation, side));
}

// The ground-contact points of a leg whose segment orientations are set.
void placeFootPoints(const Quat& pelvis, Leg& leg, int side, const LegGeometry& geometry) {
    const Vec3 hip = rotate(pelvis, geometry.hip[side]);
    const Vec3 knee = hip + rotate(leg.thigh, geometry.thigh);
    const Vec3 ankle = knee + rotate(leg.shank, geometry.shank);
    leg.points[1] = ankle + rotate(leg.foot, geometry.ankleToBall);
    leg.points[0] = ankle + rotate(leg.foot, geometry.heel);
    leg.points[2] = leg.points[1] + rotate(leg.toes, geometry.toeTip);
}

Leg poseLeg(const Quat& pelvis, const AngleValues& v, int side, const LegGeometry& geometry) {
    Leg leg;
    leg.thigh = thighOrientation(pelvis, v, side);
    leg.shank = leg.thigh * axisRotation(0, angleOf(v, kKneeFlexion, side));
    leg.foot = leg.shank * axisRotation(0, -angleOf(v, kAnkleDorsiflexion, side));
    leg.toes = leg.foot * axisRotation(0, -angleOf(v, kToeExtension, side));
    placeFootPoints(pelvis, leg, side, geometry);
    return leg;
}

// The rotation a channel triple "Zrotation Xrotation Yrotation" stands for.
Quat fromEulerZxy(const double* zxy) {
    return axisRotation(2, zxy[0]) * axisRotation(0, zxy[1]) * axisRotation(1, zxy[2]);
}

double lowestHeight(const Leg& leg) { return std::min(leg.points[0].y, std::min(leg.points[1].y, leg.points[2].y)); }

// Weight of the foot-flat rule over the stance phase (phase in cycles, s = stance fraction):
// from just after heel strike to heel rise the stance foot lies flat on the ground.
double footFlatWeight(double phase, double s) {
    const double scale = s / 0.6;
    if (phase > 0.5 * scale) return 0;
    return smoothstep(phase / (0.08 * scale)) * (1 - smoothstep((phase - 0.38 * scale) / (0.12 * scale)));
}

// Weight of the flat-toes rule: from foot flat through heel rise to toe-off the toes lie
// on the ground while the foot rolls over them.
double toesFlatWeight(double phase, double s) {
    if (phase > s + 0.05) return 0;
    return smoothstep((phase - 0.04) / 0.06) * (1 - smoothstep((phase - s + 0.01) / 0.06));
}

// Weight of the clearance rule over the swing phase.
double swingWeight(double phase, double s) {
    if (phase <= s) return 0;
    const double x = (phase - s) / (1 - s);
    return smoothstep(x / 0.15) * (1 - smoothstep((x - 0.8) / 0.2));
}

// The stance ankle is not prescribed but follows from contact: it takes the angle that
// puts the foot flat, given the shank's inclination (a closed kinematic chain).
void applyFootFlat(const Quat& pelvis, AngleValues& v, int side, double weight) {
    if (weight <= 0) return;
    const Quat shank = thighOrientation(pelvis, v, side) * axisRotation(0, angleOf(v, kKneeFlexion, side));
    const Vec3 down = rotate(shank, Vec3{0, -1, 0});
    const double inclination =
        portable::portableAtan2(down.z, -down.y) / portable::kDegree;  // ankle ahead of knee: positive
    double& ankle = angleOf(v, kAnkleDorsiflexion, side);
    ankle += weight * (-inclination - ankle);
}

// A stance foot does not twist on the ground: the hip's rotation takes up the pelvis's, so
// the foot keeps its heading `toeOut` (degrees, positive = toes out).
void applyFootHeading(const Quat& pelvis, AngleValues& v, int side, double toeOut, double weight) {
    if (weight <= 0) return;
    const double lateral = lateralSign(side);
    double& rotation = angleOf(v, kHipRotation, side);
    const double target = rotation;
    for (int iteration = 0; iteration < 2; ++iteration) {
        const Quat foot = thighOrientation(pelvis, v, side) * axisRotation(0, angleOf(v, kKneeFlexion, side)) *
                          axisRotation(0, -angleOf(v, kAnkleDorsiflexion, side));
        const Vec3 forward = rotate(foot, Vec3{0, 0, 1});
        const double heading =
            portable::portableAtan2(forward.x, forward.z) / portable::kDegree;  // towards +X: positive
        // Internal rotation turns the toes towards the midline, about the nearly vertical thigh.
        rotation += lateral * (heading - lateral * toeOut);
    }
    rotation = target + weight * (rotation - target);
}

// The toes of a stance foot follow from contact too: flat on the ground.
void applyToesFlat(const Quat& pelvis, AngleValues& v, int side, double weight) {
    if (weight <= 0) return;
    const Quat foot = thighOrientation(pelvis, v, side) * axisRotation(0, angleOf(v, kKneeFlexion, side)) *
                      axisRotation(0, -angleOf(v, kAnkleDorsiflexion, side));
    const Vec3 forward = rotate(foot, Vec3{0, 0, 1});
    const double pitch = portable::portableAtan2(forward.y, std::sqrt(forward.x * forward.x + forward.z * forward.z)) /
                         portable::kDegree;
    double& toes = angleOf(v, kToeExtension, side);
    toes += weight * (-pitch - toes);
}

// Raises a foot by extra flexion u >= 0 (degrees) of knee, ankle and (share of) hip until
// its lowest point is at least `needed` cm above `reference`, as walkers do to clear the
// ground. Two secant steps on u suffice; u is bounded by maxFlexion, which shrinks to 0
// towards standing still (a flat foot cannot be raised by flexing a little).

void raiseFoot(const Quat& pelvis, AngleValues& v, int side, double reference, double needed, double hipShare,
               double maxFlexion, const LegGeometry& geometry) {
    auto clearance = [&](double u) {
        AngleValues trial = v;
        angleOf(trial, kKneeFlexion, side) += u;
        angleOf(trial, kHipFlexion, side) += hipShare * u;
        angleOf(trial, kAnkleDorsiflexion, side) += 0.5 * u;
        return lowestHeight(poseLeg(pelvis, trial, side, geometry)) - reference;
    };
    const double c0 = clearance(0);
    if (c0 >= needed) return;
    double u = 0, cu = c0, step = 5;
    for (int iteration = 0; iteration < 2; ++iteration) {
        const double c1 = clearance(u + step);
        const double slope = (c1 - cu) / step;
        if (!(slope > 1e-6)) break;
        const double next = std::min(maxFlexion, std::max(0.0, u + (needed - cu) / slope));
        step = std::max(0.5, std::fabs(next - u));
        u = next;
        cu = clearance(u);
    }
    angleOf(v, kKneeFlexion, side) += u;
    angleOf(v, kHipFlexion, side) += hipShare * u;
    angleOf(v, kAnkleDorsiflexion, side) += 0.5 * u;
}

// How far (cm) a foot pushing off may still be below the other foot, by the other foot's
// phase: no limit until that foot nears heel strike, none left from heel strike on, so
// the weight passes to the leading heel and the trailing toes leave the ground.
double pushOffAllowance(double otherPhase) {
    if (otherPhase < 0.3) return 0;
    if (otherPhase < 0.85) return 1e9;
    return 5.0 * (1 - otherPhase) / 0.15;
}

Vec3 toVec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// The trailing foot of double support stays where it stands until toe-off (the template
// angles of two legs do not close the chain by themselves): hip flexion, ankle dorsiflexion
// and hip adduction take the angles that put its pinned point at `target` (relative to the
// root), the toes keep their pitch, and the knee keeps its gait curve. Newton steps on a numerical Jacobian; `weight`
// blends the correction out towards toe-off.
void holdTrailingFoot(const Quat& pelvis, AngleValues& v, int side, int pointIndex, const Vec3& target, double weight,
                      const LegGeometry& geometry) {
    if (weight <= 0) return;
    constexpr double kMaxCorrection = 25;  // degrees
    auto pointAt = [&](const double(&u)[3]) {
        AngleValues trial = v;
        angleOf(trial, kHipFlexion, side) += u[0];
        angleOf(trial, kAnkleDorsiflexion, side) += u[1];
        angleOf(trial, kHipAdduction, side) += u[2];
        angleOf(trial, kToeExtension, side) -= u[0] + u[1];
        const Vec3 p = poseLeg(pelvis, trial, side, geometry).points[pointIndex];
        return std::array<double, 3>{p.x, p.y, p.z};
    };
    double u[3] = {0, 0, 0};
    for (int iteration = 0; iteration < 3; ++iteration) {
        const std::array<double, 3> at = pointAt(u);
        double jacobian[3][3];  // [coordinate][unknown], per degree
        for (int k = 0; k < 3; ++k) {
            double step[3] = {u[0], u[1], u[2]};
            step[k] += 1;
            const std::array<double, 3> moved = pointAt(step);
            for (int c = 0; c < 3; ++c) jacobian[c][k] = moved[c] - at[c];
        }
        const double r[3] = {target.x - at[0], target.y - at[1], target.z - at[2]};
        // Cramer's rule: J du = r.
        auto det3 = [](const double(&m)[3][3]) {
            return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                   m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                   m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        };
        const double determinant = det3(jacobian);
        if (!(std::fabs(determinant) > 1e-9)) break;
        double du[3];
        for (int k = 0; k < 3; ++k) {
            double replaced[3][3];
            for (int c = 0; c < 3; ++c)
                for (int j = 0; j < 3; ++j) replaced[c][j] = j == k ? r[c] : jacobian[c][j];
            du[k] = det3(replaced) / determinant;
        }
        for (int k = 0; k < 3; ++k) u[k] = std::min(kMaxCorrection, std::max(-kMaxCorrection, u[k] + du[k]));
    }
    angleOf(v, kHipFlexion, side) += weight * u[0];
    angleOf(v, kAnkleDorsiflexion, side) += weight * u[1];
    angleOf(v, kHipAdduction, side) += weight * u[2];
    angleOf(v, kToeExtension, side) -= weight * (u[0] + u[1]);
}

}  // namespace

const char* gaitAngleName(int angle) {
    if (angle < 0 || angle >= kGaitAngleCount)
        throw std::out_of_range("gait angle " + std::to_string(angle) + " does not exist");
    return kAngleNames[angle];
}

double gaitTemplate(int angle, double phase) {
    const Harmonics& h = templateHarmonics().at(static_cast<std::size_t>(angle));
    return h.mean + evaluateHarmonics(h, PhaseBasis(fraction(phase)));
}
double gaitTemplateMean(int angle) { return templateHarmonics().at(static_cast<std::size_t>(angle)).mean; }

GeneratedWalk generateWalk(const GaitParameters& p) {
    validate(p);
    const std::array<Harmonics, kGaitAngleCount>& templates = templateHarmonics();
    std::array<std::array<Harmonics, 2>, kGaitAngleCount> shaped;
    for (int a = 0; a < kGaitAngleCount; ++a)
        for (int side : {kRight, kLeft}) shaped[a][side] = shapeHarmonics(templates[a], p.shapes[a][side]);

    // Phase warp x - c sin(2 pi x) / (2 pi): monotone, fixes heel strike, and moves the
    // template's toe-off (0.6) to the walker's stance fraction.
    const double s = p.stanceFraction;
    const double warpStrength = 2 * kPi * (s - 0.6) / portable::portableSin(2 * kPi * s);
    auto warp = [&](double phase) { return phase - warpStrength * portable::portableSin(2 * kPi * phase) / (2 * kPi); };

    const double totalCycles = p.startCycles + p.steadyCycles + p.stopCycles;
    auto envelopeAt = [&](double progress) {
        if (progress < p.startCycles) return smoothstep(progress / p.startCycles);
        if (progress > totalCycles - p.stopCycles) return smoothstep((totalCycles - progress) / p.stopCycles);
        return 1.0;
    };

    portable::PortableRandom variability(portable::mixSeed(p.seed, 1));
    MeasurementError measurementError(portable::mixSeed(p.seed, 2), kDemoJointCount * 3 + 3, p.fps, p.positionNoiseCm,
                                      p.angleNoiseDegrees);
    const int knots = static_cast<int>(std::ceil(totalCycles)) + 2;
    const CycleKnots cycleAmplitude(variability, knots, 1, p.cycleAmplitudeJitter);
    const CycleKnots cyclePeriod(variability, knots, 1, p.cyclePeriodJitter);
    const CycleKnots angleAmplitude(variability, knots, 2 * kGaitAngleCount, p.angleJitter);

    // Each foot's heading on the ground: the external rotation of its hip, on average.
    double toeOut[2];
    for (int side : {kRight, kLeft})
        toeOut[side] = -(shaped[kHipRotation][side].mean + p.shapes[kHipRotation][side].offset);

    GeneratedWalk walk;
    Motion& motion = walk.motion;
    motion = makeDemoSkeleton(p.body);
    motion.frameTime = 1.0 / p.fps;
    const BodyProportions& body = p.body;
    LegGeometry geometry;
    geometry.hip[kRight] = toVec3(motion.joints[kRightUpLeg].offset);
    geometry.hip[kLeft] = toVec3(motion.joints[kLeftUpLeg].offset);
    geometry.thigh = toVec3(motion.joints[kLeftLeg].offset);
    geometry.shank = toVec3(motion.joints[kLeftFoot].offset);
    geometry.ankleToBall = toVec3(motion.joints[kLeftToeBase].offset);
    geometry.heel = toVec3(demoHeelOffset(body));
    geometry.toeTip = Vec3{0, 0, body.ballToToeTip};

    // Foot lock state: which foot and which of its points (heel, ball, toe tip) is pinned where.
    int lockedSide = kRight, lockedPoint = 0;
    double anchorX = 0, anchorZ = 0;
    // The foot the weight has left, held until toe-off: side (-1 = none), point, where.
    int trailingSide = -1, trailingPoint = 0;
    double trailingX = 0, trailingZ = 0;
    Vec3 previousRoot, previousPoints[2][3];

    double progress = 0;
    const double dt = 1.0 / p.fps;
    // The walk's duration is known only roughly (cadence varies): reserve for the slowest case.
    const std::size_t frameEstimate =
        static_cast<std::size_t>(totalCycles * p.cycleSeconds * 1.2 / kSlowestCadence * p.fps) + 16;
    motion.frames.reserve(frameEstimate * static_cast<std::size_t>(motion.channelCount));
    walk.progress.reserve(frameEstimate);
    walk.envelope.reserve(frameEstimate);
    walk.angles.reserve(frameEstimate);
    for (int frame = 0; progress < totalCycles; ++frame) {
        const double envelope = envelopeAt(progress);
        const double rightPhase = p.startPhase + progress;
        const PhaseBasis legBasis[2] = {PhaseBasis(warp(fraction(rightPhase))),
                                        PhaseBasis(warp(fraction(rightPhase + 0.5)))};
        std::array<double, 2 * kGaitAngleCount> values{};
        for (int a = 0; a < kGaitAngleCount; ++a) {
            for (int side : {kRight, kLeft}) {
                if (side == kLeft && !isPerSideAngle(a)) continue;
                const AngleShape& shape = p.shapes[a][side];
                const double jitter = cycleAmplitude.at(progress, 0) * angleAmplitude.at(progress, 2 * a + side);
                const double walking = shaped[a][side].mean +
                                       shape.amplitude * jitter * evaluateHarmonics(shaped[a][side], legBasis[side]);
                const double mean = shaped[a][side].mean;
                double value =
                    shape.offset + mean + (kSlowestAmplitude + (1 - kSlowestAmplitude) * envelope) * (walking - mean);
                if (a == kKneeFlexion || a == kElbowFlexion) value = softNonNegative(value);
                values[2 * a + side] = value;
            }
        }
        // Closed-chain rules first (they change the ankle and the swing leg), then the whole body.
        Orientations o;
        orientUpperBody(values, o);
        const double legPhase[2] = {fraction(rightPhase), fraction(rightPhase + 0.5)};
        for (int side : {kRight, kLeft}) {
            applyFootHeading(o.segment[kHips], values, side, toeOut[side], toesFlatWeight(legPhase[side], s));
            applyFootFlat(o.segment[kHips], values, side, footFlatWeight(legPhase[side], s));
            applyToesFlat(o.segment[kHips], values, side, toesFlatWeight(legPhase[side], s));
        }
        // Both legs' rules use the other foot's lowest point as the ground: swing feet clear it,
        // a foot pushing off lifts so that the leading heel can strike.
        for (int side : {kRight, kLeft}) {
            const double weight = swingWeight(legPhase[side], s);
            if (weight > 0) {
                const double reference = lowestHeight(poseLeg(o.segment[kHips], values, 1 - side, geometry));
                raiseFoot(o.segment[kHips], values, side, reference, kSwingClearanceCm * weight, 0.5, 30 * weight,
                          geometry);
            }
        }
        for (int side : {kRight, kLeft}) {
            const double allowance = pushOffAllowance(legPhase[1 - side]);
            // (A foot already held on the ground behind the leading one is not lifted.)
            if (legPhase[side] >= 0.3 && legPhase[side] < s && allowance < 1e8 && side != trailingSide) {
                const double reference = lowestHeight(poseLeg(o.segment[kHips], values, 1 - side, geometry));
                raiseFoot(o.segment[kHips], values, side, reference, -allowance, 0.0, 30, geometry);
            }
        }
        Leg legs[2];
        for (int side : {kRight, kLeft}) legs[side] = poseLeg(o.segment[kHips], values, side, geometry);

        // Which point is pinned follows the noise-free pose (the error must not make the lock hop);
        // where it is pinned, the measured pose (previousRoot, previousPoints).
        auto lowest = [&](int side) {
            int best = 0;
            for (int k = 1; k < 3; ++k)
                if (legs[side].points[k].y < legs[side].points[best].y) best = k;
            return best;
        };
        auto point = [&](int side, int k) -> const Vec3& { return legs[side].points[k]; };
        if (frame == 0) {
            // The walk starts on the foot nearer to mid-stance; the other one, if in late stance, is held.
            auto fromMidStance = [&](int side) { return std::fabs(legPhase[side] - 0.3); };
            lockedSide = fromMidStance(kLeft) < fromMidStance(kRight) ? kLeft : kRight;
            lockedPoint = lowest(lockedSide);
            anchorX = point(lockedSide, lockedPoint).x;
            anchorZ = point(lockedSide, lockedPoint).z;
            const int other = 1 - lockedSide;
            if (legPhase[other] >= 0.3 && legPhase[other] < s) {
                trailingSide = other;
                trailingPoint = lowest(other) == 0 ? 0 : 1;
                trailingX = point(other, trailingPoint).x;
                trailingZ = point(other, trailingPoint).z;
            }
        } else {
            // The foot rolls heel -> ball -> toe tip: a point clearly lower than the pinned one
            // takes over where it stands (the margin keeps a flat foot from hopping between points).
            const int lowPoint = lowest(lockedSide);
            if (point(lockedSide, lowPoint).y < point(lockedSide, lockedPoint).y - kRollMarginCm) {
                lockedPoint = lowPoint;
                anchorX = previousRoot.x + previousPoints[lockedSide][lowPoint].x;
                anchorZ = previousRoot.z + previousPoints[lockedSide][lowPoint].z;
            }
            // The other foot takes the weight once it is lower, around its own heel strike only
            // (never back to a foot that is pushing off, which would make the lock flip).
            const int other = 1 - lockedSide;
            const bool otherStrikes = legPhase[other] > 0.85 || legPhase[other] < 0.3;
            const int otherPoint = lowest(other);
            if (otherStrikes && point(other, otherPoint).y < point(lockedSide, lockedPoint).y) {
                // Held at its ball (the toes lie flat and the foot rolls over them), or at its heel.
                trailingSide = lockedSide;
                trailingPoint = lockedPoint == 0 ? 0 : 1;
                trailingX = previousRoot.x + previousPoints[lockedSide][trailingPoint].x;
                trailingZ = previousRoot.z + previousPoints[lockedSide][trailingPoint].z;
                lockedSide = other;
                lockedPoint = otherPoint;
                anchorX = previousRoot.x + previousPoints[other][otherPoint].x;
                anchorZ = previousRoot.z + previousPoints[other][otherPoint].z;
            }
        }
        if (trailingSide >= 0 &&
            (trailingSide == lockedSide || legPhase[trailingSide] < 0.3 || legPhase[trailingSide] >= s))
            trailingSide = -1;
        if (trailingSide >= 0) {
            // Its target relative to the root the locked foot gives, on the locked foot's ground.
            const Vec3 target{trailingX - anchorX + point(lockedSide, lockedPoint).x, lowestHeight(legs[lockedSide]),
                              trailingZ - anchorZ + point(lockedSide, lockedPoint).z};
            const double weight = 1 - smoothstep((legPhase[trailingSide] - (s - kReleaseCycles)) / kReleaseCycles);
            holdTrailingFoot(o.segment[kHips], values, trailingSide, trailingPoint, target, weight, geometry);
            legs[trailingSide] = poseLeg(o.segment[kHips], values, trailingSide, geometry);
        }
        for (int side : {kRight, kLeft}) {
            const int thigh = side == kLeft ? kLeftUpLeg : kRightUpLeg;
            o.segment[thigh] = legs[side].thigh;
            o.segment[thigh + 1] = legs[side].shank;
            o.segment[thigh + 2] = legs[side].foot;
            o.segment[thigh + 3] = legs[side].toes;
        }
        // Channels: each joint's rotation in its parent's frame, with measurement error.
        const std::size_t row = motion.frames.size();
        motion.frames.resize(row + static_cast<std::size_t>(motion.channelCount));
        double* out = motion.frames.data() + row;
        double positionError[3];
        for (int c = 0; c < 3; ++c) positionError[c] = measurementError.next(c);
        for (int j = 0; j < kDemoJointCount; ++j) {
            const Quat local = j == kHips ? o.segment[j] : conjugate(o.segment[motion.joints[j].parent]) * o.segment[j];
            const portable::EulerZxy euler = portable::toEulerZxy(local);
            const int column = motion.joints[j].firstChannel + (j == kHips ? 3 : 0);
            out[column] = euler.z + measurementError.next(column);
            out[column + 1] = euler.x + measurementError.next(column + 1);
            out[column + 2] = euler.y + measurementError.next(column + 2);
        }
        // The legs as the channels state them. The root is placed so that the pinned foot point
        // stays put in this measured pose: the error moves the joints, as a motion-capture
        // solver's does, but does not make a planted foot slide.
        const Quat measuredPelvis = fromEulerZxy(out + 3);
        Leg measured[2];
        for (int side : {kRight, kLeft}) {
            const int thigh = side == kLeft ? kLeftUpLeg : kRightUpLeg;
            auto rotation = [&](int joint) { return fromEulerZxy(out + motion.joints[joint].firstChannel); };
            measured[side].thigh = measuredPelvis * rotation(thigh);
            measured[side].shank = measured[side].thigh * rotation(thigh + 1);
            measured[side].foot = measured[side].shank * rotation(thigh + 2);
            measured[side].toes = measured[side].foot * rotation(thigh + 3);
            placeFootPoints(measuredPelvis, measured[side], side, geometry);
        }

        auto measuredPoint = [&](int side, int k) -> const Vec3& { return measured[side].points[k]; };
        const double ground = std::min(lowestHeight(measured[kRight]), lowestHeight(measured[kLeft]));
        const Vec3 root{anchorX - measuredPoint(lockedSide, lockedPoint).x, -ground,
                        anchorZ - measuredPoint(lockedSide, lockedPoint).z};
        previousRoot = root;
        for (int side : {kRight, kLeft})
            for (int k = 0; k < 3; ++k) previousPoints[side][k] = measured[side].points[k];
        out[0] = root.x + positionError[0];
        out[1] = root.y + positionError[1];
        out[2] = root.z + positionError[2];
        walk.progress.push_back(progress);
        walk.envelope.push_back(envelope);
        walk.angles.push_back(values);

        progress +=
            dt * (kSlowestCadence + (1 - kSlowestCadence) * envelope) / (p.cycleSeconds * cyclePeriod.at(progress, 0));
    }
    motion.frameCount = static_cast<int>(walk.progress.size());
    return walk;
}

}  // namespace anechoic
