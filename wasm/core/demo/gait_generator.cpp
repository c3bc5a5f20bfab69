#include "gait_generator.hpp"

#include "detail/gait_template.hpp"
#include "portable_math.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace anechoic {
namespace {

using portable::axisRotation;
using portable::conjugate;
using portable::kPi;
using portable::Quat;
using portable::Vec3;

using detail::evaluateHarmonics;
using detail::Harmonics;
using detail::PhaseBasis;
using detail::shapeHarmonics;
using detail::templateHarmonics;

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
// Phases of a leg's cycle (0 = its heel strike): mid-stance, from which a foot pushes off until
// its toe-off at the stance fraction, and the late swing from which a foot may take the weight.
constexpr double kMidStance = 0.3;
constexpr double kLateSwing = 0.85;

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
// phase: no limit (nullopt) until that foot nears heel strike, none left from heel strike on,
// so the weight passes to the leading heel and the trailing toes leave the ground.
std::optional<double> pushOffAllowance(double otherPhase) {
    if (otherPhase < kMidStance) return 0.0;
    if (otherPhase < kLateSwing) return std::nullopt;
    return 5.0 * (1 - otherPhase) / 0.15;  // 0.15: the late swing's length (1 - kLateSwing, as written)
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

// Which foot carries the body and which of its points (0 heel, 1 ball, 2 toe tip) is pinned
// where on the ground, and the trailing foot of double support, held where it stands until its
// toe-off. Which point is pinned follows the noise-free pose (the error must not make the lock
// hop); where it is pinned, the measured pose of the previous frame.
class FootLock {
public:
    // The first frame: the walk starts on the foot nearer to mid-stance; the other one, if in
    // late stance, is held.
    void start(const Leg (&legs)[2], const double (&legPhase)[2], double stance) {
        auto fromMidStance = [&](int side) { return std::fabs(legPhase[side] - kMidStance); };
        lockedSide_ = fromMidStance(kLeft) < fromMidStance(kRight) ? kLeft : kRight;
        lockedPoint_ = lowestPoint(legs[lockedSide_]);
        anchorX_ = legs[lockedSide_].points[lockedPoint_].x;
        anchorZ_ = legs[lockedSide_].points[lockedPoint_].z;
        const int other = 1 - lockedSide_;
        if (legPhase[other] >= kMidStance && legPhase[other] < stance) {
            trailingSide_ = other;
            trailingPoint_ = lowestPoint(legs[other]) == 0 ? 0 : 1;
            trailingX_ = legs[other].points[trailingPoint_].x;
            trailingZ_ = legs[other].points[trailingPoint_].z;
        }
    }

    // Every later frame. The foot rolls heel -> ball -> toe tip: a point clearly lower than the
    // pinned one takes over where it stands (the margin keeps a flat foot from hopping between
    // points). The other foot takes the weight once it is lower, around its own heel strike only
    // (never back to a foot that is pushing off, which would make the lock flip); the foot it
    // takes over from is then held at its ball (the toes lie flat and the foot rolls over them),
    // or at its heel.
    void step(const Leg (&legs)[2], const double (&legPhase)[2]) {
        auto point = [&](int side, int k) -> const Vec3& { return legs[side].points[k]; };
        const int lowPoint = lowestPoint(legs[lockedSide_]);
        if (point(lockedSide_, lowPoint).y < point(lockedSide_, lockedPoint_).y - kRollMarginCm) {
            lockedPoint_ = lowPoint;
            anchorX_ = previousRoot_.x + previousPoints_[lockedSide_][lowPoint].x;
            anchorZ_ = previousRoot_.z + previousPoints_[lockedSide_][lowPoint].z;
        }
        const int other = 1 - lockedSide_;
        const bool otherStrikes = legPhase[other] > kLateSwing || legPhase[other] < kMidStance;
        const int otherPoint = lowestPoint(legs[other]);
        if (otherStrikes && point(other, otherPoint).y < point(lockedSide_, lockedPoint_).y) {
            trailingSide_ = lockedSide_;
            trailingPoint_ = lockedPoint_ == 0 ? 0 : 1;
            trailingX_ = previousRoot_.x + previousPoints_[lockedSide_][trailingPoint_].x;
            trailingZ_ = previousRoot_.z + previousPoints_[lockedSide_][trailingPoint_].z;
            lockedSide_ = other;
            lockedPoint_ = otherPoint;
            anchorX_ = previousRoot_.x + previousPoints_[other][otherPoint].x;
            anchorZ_ = previousRoot_.z + previousPoints_[other][otherPoint].z;
        }
    }

    // The trailing foot is let go once it carries the lock or has left late stance.
    void releaseTrailing(const double (&legPhase)[2], double stance) {
        if (trailingSide_ >= 0 &&
            (trailingSide_ == lockedSide_ || legPhase[trailingSide_] < kMidStance || legPhase[trailingSide_] >= stance))
            trailingSide_ = -1;
    }

    int trailingSide() const { return trailingSide_; }  // -1: none held
    int trailingPoint() const { return trailingPoint_; }

    // Where the held point goes: relative to the root the locked foot gives, on the locked
    // foot's ground.
    Vec3 trailingTarget(const Leg (&legs)[2]) const {
        const Vec3& locked = legs[lockedSide_].points[lockedPoint_];
        return {trailingX_ - anchorX_ + locked.x, lowestHeight(legs[lockedSide_]), trailingZ_ - anchorZ_ + locked.z};
    }

    // The root position that keeps the pinned point where it is in the measured pose (the error
    // moves the joints, as a motion-capture solver's does, but does not make a planted foot
    // slide), with the lowest measured point on the ground. Remembered for the next frame.
    Vec3 placeRoot(const Leg (&measured)[2]) {
        const Vec3& pinned = measured[lockedSide_].points[lockedPoint_];
        const double ground = std::min(lowestHeight(measured[kRight]), lowestHeight(measured[kLeft]));
        const Vec3 root{anchorX_ - pinned.x, -ground, anchorZ_ - pinned.z};
        previousRoot_ = root;
        for (int side : {kRight, kLeft})
            for (int k = 0; k < 3; ++k) previousPoints_[side][k] = measured[side].points[k];
        return root;
    }

private:
    static int lowestPoint(const Leg& leg) {
        int best = 0;
        for (int k = 1; k < 3; ++k)
            if (leg.points[k].y < leg.points[best].y) best = k;
        return best;
    }

    int lockedSide_ = kRight, lockedPoint_ = 0;
    double anchorX_ = 0, anchorZ_ = 0;
    int trailingSide_ = -1, trailingPoint_ = 0;
    double trailingX_ = 0, trailingZ_ = 0;
    Vec3 previousRoot_, previousPoints_[2][3];
};

// The walker's curves: the template harmonics reshaped per angle and side, the phase warp that
// moves toe-off to the stance fraction, the start/stop envelope and the per-cycle jitter.
struct WalkCurves {
    std::array<std::array<Harmonics, 2>, kGaitAngleCount> shaped;
    double stance = 0, warpStrength = 0, totalCycles = 0;
    double toeOut[2] = {0, 0};  // each foot's heading on the ground: its hip's mean external rotation

    explicit WalkCurves(const GaitParameters& p) {
        const std::array<Harmonics, kGaitAngleCount>& templates = templateHarmonics();
        for (int a = 0; a < kGaitAngleCount; ++a)
            for (int side : {kRight, kLeft}) shaped[a][side] = shapeHarmonics(templates[a], p.shapes[a][side]);
        // Phase warp x - c sin(2 pi x) / (2 pi): monotone, fixes heel strike, and moves the
        // template's toe-off (0.6) to the walker's stance fraction.
        stance = p.stanceFraction;
        warpStrength = 2 * kPi * (stance - 0.6) / portable::portableSin(2 * kPi * stance);
        totalCycles = p.startCycles + p.steadyCycles + p.stopCycles;
        for (int side : {kRight, kLeft})
            toeOut[side] = -(shaped[kHipRotation][side].mean + p.shapes[kHipRotation][side].offset);
    }
    double warp(double phase) const {
        return phase - warpStrength * portable::portableSin(2 * kPi * phase) / (2 * kPi);
    }
    double envelopeAt(const GaitParameters& p, double progress) const {
        if (progress < p.startCycles) return smoothstep(progress / p.startCycles);
        if (progress > totalCycles - p.stopCycles) return smoothstep((totalCycles - progress) / p.stopCycles);
        return 1.0;
    }
};

// The random factors of one walk, drawn in a fixed order from the walk's seed.
struct WalkJitter {
    portable::PortableRandom variability;
    CycleKnots cycleAmplitude, cyclePeriod, angleAmplitude;
    WalkJitter(const GaitParameters& p, int knots)
        : variability(portable::mixSeed(p.seed, 1)),
          cycleAmplitude(variability, knots, 1, p.cycleAmplitudeJitter),
          cyclePeriod(variability, knots, 1, p.cyclePeriodJitter),
          angleAmplitude(variability, knots, 2 * kGaitAngleCount, p.angleJitter) {}
};

// Every angle's template value at this frame, shaped, jittered and scaled by the envelope.
AngleValues templateAngles(const GaitParameters& p, const WalkCurves& curves, const WalkJitter& jitter, double progress,
                           double envelope, const PhaseBasis (&legBasis)[2]) {
    AngleValues values{};
    for (int a = 0; a < kGaitAngleCount; ++a) {
        for (int side : {kRight, kLeft}) {
            if (side == kLeft && !isPerSideAngle(a)) continue;
            const AngleShape& shape = p.shapes[a][side];
            const Harmonics& h = curves.shaped[a][side];
            const double factor =
                jitter.cycleAmplitude.at(progress, 0) * jitter.angleAmplitude.at(progress, 2 * a + side);
            const double walking = h.mean + shape.amplitude * factor * evaluateHarmonics(h, legBasis[side]);
            const double mean = h.mean;
            double value =
                shape.offset + mean + (kSlowestAmplitude + (1 - kSlowestAmplitude) * envelope) * (walking - mean);
            if (a == kKneeFlexion || a == kElbowFlexion) value = softNonNegative(value);
            values[2 * a + side] = value;
        }
    }
    return values;
}

// The closed-chain rules on the template angles: feet heading and lying flat, swing feet
// clearing the ground, a foot pushing off lifted so that the leading heel can strike. Both legs'
// rules use the other foot's lowest point as the ground. `trailingSide`: the foot held on the
// ground behind the leading one, which is not lifted.
void closeChains(const Quat& pelvis, const WalkCurves& curves, const double (&legPhase)[2], int trailingSide,
                 const LegGeometry& geometry, AngleValues& values) {
    const double s = curves.stance;
    for (int side : {kRight, kLeft}) {
        applyFootHeading(pelvis, values, side, curves.toeOut[side], toesFlatWeight(legPhase[side], s));
        applyFootFlat(pelvis, values, side, footFlatWeight(legPhase[side], s));
        applyToesFlat(pelvis, values, side, toesFlatWeight(legPhase[side], s));
    }
    for (int side : {kRight, kLeft}) {
        const double weight = swingWeight(legPhase[side], s);
        if (weight > 0) {
            const double reference = lowestHeight(poseLeg(pelvis, values, 1 - side, geometry));
            raiseFoot(pelvis, values, side, reference, kSwingClearanceCm * weight, 0.5, 30 * weight, geometry);
        }
    }
    for (int side : {kRight, kLeft}) {
        const std::optional<double> allowance = pushOffAllowance(legPhase[1 - side]);
        if (legPhase[side] >= kMidStance && legPhase[side] < s && allowance && side != trailingSide) {
            const double reference = lowestHeight(poseLeg(pelvis, values, 1 - side, geometry));
            raiseFoot(pelvis, values, side, reference, -*allowance, 0.0, 30, geometry);
        }
    }
}

LegGeometry legGeometry(const Motion& motion, const BodyProportions& body) {
    LegGeometry geometry;
    geometry.hip[kRight] = toVec3(motion.joints[kRightUpLeg].offset);
    geometry.hip[kLeft] = toVec3(motion.joints[kLeftUpLeg].offset);
    geometry.thigh = toVec3(motion.joints[kLeftLeg].offset);
    geometry.shank = toVec3(motion.joints[kLeftFoot].offset);
    geometry.ankleToBall = toVec3(motion.joints[kLeftToeBase].offset);
    geometry.heel = toVec3(demoHeelOffset(body));
    geometry.toeTip = Vec3{0, 0, body.ballToToeTip};
    return geometry;
}

// One frame's rotation channels: each joint's rotation in its parent's frame, with measurement
// error (the root position's error is drawn first, into positionError).
void writeRotations(const Motion& motion, const Orientations& o, MeasurementError& error, double* out,
                    double (&positionError)[3]) {
    for (int c = 0; c < 3; ++c) positionError[c] = error.next(c);
    for (int j = 0; j < kDemoJointCount; ++j) {
        const Quat local = j == kHips ? o.segment[j] : conjugate(o.segment[motion.joints[j].parent]) * o.segment[j];
        const portable::EulerZxy euler = portable::toEulerZxy(local);
        const int column = motion.joints[j].firstChannel + (j == kHips ? 3 : 0);
        out[column] = euler.z + error.next(column);
        out[column + 1] = euler.x + error.next(column + 1);
        out[column + 2] = euler.y + error.next(column + 2);
    }
}

// The legs as the frame's channels state them (with their measurement error).
void measuredLegs(const Motion& motion, const double* out, const LegGeometry& geometry, Leg (&measured)[2]) {
    const Quat measuredPelvis = fromEulerZxy(out + 3);
    for (int side : {kRight, kLeft}) {
        const int thigh = side == kLeft ? kLeftUpLeg : kRightUpLeg;
        auto rotation = [&](int joint) { return fromEulerZxy(out + motion.joints[joint].firstChannel); };
        measured[side].thigh = measuredPelvis * rotation(thigh);
        measured[side].shank = measured[side].thigh * rotation(thigh + 1);
        measured[side].foot = measured[side].shank * rotation(thigh + 2);
        measured[side].toes = measured[side].foot * rotation(thigh + 3);
        placeFootPoints(measuredPelvis, measured[side], side, geometry);
    }
}

}  // namespace

GeneratedWalk generateWalk(const GaitParameters& p) {
    validate(p);
    const WalkCurves curves(p);
    const double s = curves.stance;
    const double totalCycles = curves.totalCycles;
    const WalkJitter jitter(p, static_cast<int>(std::ceil(totalCycles)) + 2);
    MeasurementError measurementError(portable::mixSeed(p.seed, 2), kDemoJointCount * 3 + 3, p.fps, p.positionNoiseCm,
                                      p.angleNoiseDegrees);

    GeneratedWalk walk;
    Motion& motion = walk.motion;
    motion = makeDemoSkeleton(p.body);
    motion.frameTime = 1.0 / p.fps;
    const LegGeometry geometry = legGeometry(motion, p.body);
    FootLock lock;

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
        const double envelope = curves.envelopeAt(p, progress);
        const double rightPhase = p.startPhase + progress;
        const PhaseBasis legBasis[2] = {PhaseBasis(curves.warp(fraction(rightPhase))),
                                        PhaseBasis(curves.warp(fraction(rightPhase + 0.5)))};
        AngleValues values = templateAngles(p, curves, jitter, progress, envelope, legBasis);
        // Closed-chain rules first (they change the ankle and the swing leg), then the whole body.
        Orientations o;
        orientUpperBody(values, o);
        const double legPhase[2] = {fraction(rightPhase), fraction(rightPhase + 0.5)};
        closeChains(o.segment[kHips], curves, legPhase, lock.trailingSide(), geometry, values);
        Leg legs[2];
        for (int side : {kRight, kLeft}) legs[side] = poseLeg(o.segment[kHips], values, side, geometry);
        if (frame == 0)
            lock.start(legs, legPhase, s);
        else
            lock.step(legs, legPhase);
        lock.releaseTrailing(legPhase, s);
        if (const int held = lock.trailingSide(); held >= 0) {
            const double weight = 1 - smoothstep((legPhase[held] - (s - kReleaseCycles)) / kReleaseCycles);
            holdTrailingFoot(o.segment[kHips], values, held, lock.trailingPoint(), lock.trailingTarget(legs), weight,
                             geometry);
            legs[held] = poseLeg(o.segment[kHips], values, held, geometry);
        }
        for (int side : {kRight, kLeft}) {
            const int thigh = side == kLeft ? kLeftUpLeg : kRightUpLeg;
            o.segment[thigh] = legs[side].thigh;
            o.segment[thigh + 1] = legs[side].shank;
            o.segment[thigh + 2] = legs[side].foot;
            o.segment[thigh + 3] = legs[side].toes;
        }
        const std::size_t row = motion.frames.size();
        motion.frames.resize(row + static_cast<std::size_t>(motion.channelCount));
        double* out = motion.frames.data() + row;
        double positionError[3];
        writeRotations(motion, o, measurementError, out, positionError);
        Leg measured[2];
        measuredLegs(motion, out, geometry, measured);
        const Vec3 root = lock.placeRoot(measured);
        out[0] = root.x + positionError[0];
        out[1] = root.y + positionError[1];
        out[2] = root.z + positionError[2];
        walk.progress.push_back(progress);
        walk.envelope.push_back(envelope);
        walk.angles.push_back(values);

        progress += dt * (kSlowestCadence + (1 - kSlowestCadence) * envelope) /
                    (p.cycleSeconds * jitter.cyclePeriod.at(progress, 0));
    }
    motion.frameCount = static_cast<int>(walk.progress.size());
    return walk;
}

}  // namespace anechoic
