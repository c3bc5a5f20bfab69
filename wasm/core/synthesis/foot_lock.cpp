#include "detail/foot_lock.hpp"

#include "euler.hpp"
#include "flexion_setting.hpp"
#include "portable_math.hpp"

#include <algorithm>
#include <cmath>

namespace anechoic::detail {

void writeLocal(const Joint& joint, const Eigen::Quaterniond& local, double* channels) {
    EulerOrder order;
    std::array<int, 3> columns;
    eulerChannels(joint, order, columns);
    const Eigen::Vector3d near(channels[columns[0]], channels[columns[1]], channels[columns[2]]);
    const Eigen::Vector3d angles = quaternionToEuler(local, order, near);
    for (int i = 0; i < 3; ++i) channels[columns[i]] = angles[i];
}

using portable::kPi;

namespace {

double smoothstep(double t) { return t * t * (3 - 2 * t); }

// The world turn (rotation vector) about the ankle that lowers the toes, at `toe` from the ankle, by
// `drop`, in the vertical plane through both.
Eigen::Vector3d toeTurn(const Eigen::Vector3d& toe, double drop, int up) {
    const double length = toe.norm();
    Eigen::Vector3d across = toe;
    across[up] = 0;
    if (!(length > 0) || !(across.norm() > 1e-9 * length)) return Eigen::Vector3d::Zero();
    const double height = std::max(toe[up] - drop, -length);
    Eigen::Vector3d lowered = across.normalized() * std::sqrt(length * length - height * height);
    lowered[up] = height;
    const Eigen::AngleAxisd turn(Eigen::Quaterniond::FromTwoVectors(toe, lowered));
    return turn.angle() * turn.axis();
}

// A stance foot above the ground is pulled down only beyond this part of the contact band (0.01
// leg lengths): pinned to the planted height, crouched stances (the demo's fearful and sad) had
// their knees straightened, one-hot walks read back at VAF 0.945 (fearful); unpinned, a stance foot
// floated (Bandai: 11 of 134 vectors lost the balance target).
constexpr double kPinTolerance = 0.25;

// Judged per sample, the feet swapped roles at hand-overs for a few samples (Bandai chimpira 2: a
// lifting foot stalling in the air was pulled down while the grounded one was raised by the swing
// clearance): stances shorter than this part of the cycle are swings. (Filling as short gaps between
// stances too held more sliding feet but moved the demo's one-hot hips and knees off the model, VAF
// read back 0.937 for sad.)
constexpr double kShortestStance = 1.0 / 32;

// The first touch-down (stance after swing) in the periodic sequence `on`; -1 when the foot is
// always or never on the ground.
int firstTouchDown(const std::vector<bool>& on) {
    const int M = static_cast<int>(on.size());
    for (int i = 0; i < M; ++i)
        if (on[i] && !on[(i + M - 1) % M]) return i;
    return -1;
}

// Turns the runs of stance in the periodic sequence `on` that are shorter than `shortest` into
// swing (nothing when the foot is always in stance).
void dropShortStances(std::vector<bool>& on, int shortest) {
    const int M = static_cast<int>(on.size());
    const int start = firstTouchDown(on);
    if (start < 0) return;
    for (int k = 0; k < M;) {
        const int i = (start + k) % M;
        int length = 0;
        while (length < M && on[(i + length) % M] == on[i]) ++length;
        if (on[i] && length < shortest)
            for (int s = 0; s < length; ++s) on[(i + s) % M] = false;
        k += length;
    }
}

}  // namespace

LegChain legChainOf(const std::vector<Joint>& joints, int ankle, const std::vector<SynthesisDof>& dofs) {
    LegChain leg;
    if (ankle < 0 || ankle >= static_cast<int>(joints.size())) return leg;
    const int knee = joints[ankle].parent;
    const int hip = knee >= 0 ? joints[knee].parent : -1;
    if (hip < 0) return leg;
    EulerOrder order;
    std::array<int, 3> columns;
    for (int j : {hip, knee, ankle})
        if (!eulerChannels(joints[j], order, columns)) return leg;
    leg.hip = hip;
    leg.knee = knee;
    leg.ankle = ankle;
    for (std::size_t i = 0; i < dofs.size(); ++i) {
        const SynthesisDof& d = dofs[i];
        const bool kneeFlexion = (d.dof.joint == AngleJoint::KneeL || d.dof.joint == AngleJoint::KneeR) &&
                                 d.dof.component == AngleComponent::Flexion;
        if (kneeFlexion && d.frames.available && d.frames.parentJoint == hip && d.frames.childJoint == knee) {
            leg.hingeInHip = flexionAxis(d.dof.joint, d.frames.parentLocal, d.frames.side).normalized();
            leg.kneeDof = static_cast<int>(i);
            leg.kneeAngle = d.dof.joint;
            leg.kneeFrames = d.frames;
        }
    }
    return leg;
}

Eigen::MatrixXd footLockTable(const FootSamples& samples, int up, double band, double slow, double clearance) {
    const int M = static_cast<int>(samples.clearance.size());
    const bool toes = static_cast<int>(samples.toeClearance.size()) == M && static_cast<int>(samples.toe.size()) == M;
    Eigen::MatrixXd table = Eigen::MatrixXd::Zero(M, 12);
    std::array<std::vector<bool>, 2> stance{{std::vector<bool>(M), std::vector<bool>(M)}};
    for (int side = 0; side < 2; ++side)
        for (int i = 0; i < M; ++i) {
            Eigen::Vector3d step = samples.to[i][side] - samples.from[i][side];
            step[up] = 0;
            stance[side][i] = samples.clearance[i][side] < band && step.norm() < slow;
        }
    for (auto& on : stance) dropShortStances(on, static_cast<int>(std::ceil(kShortestStance * M)));
    // A walk has no flight: where neither foot would be planted, the one that touched down last
    // stays planted until the other lands (doubled slow styles, e.g. Bandai old 2, had both feet
    // up for a fifth of the cycle, the grounded one sliding at 130 cm/s).
    int start = -1;
    for (int i = 0; i < M && start < 0; ++i)
        if (stance[0][i] != stance[1][i]) start = i;
    if (start >= 0) {
        int newest = stance[0][start] ? 0 : 1;
        for (int k = 0; k < M; ++k) {
            const int i = (start + k) % M, previous = (i + M - 1) % M;
            for (int side = 0; side < 2; ++side)
                if (stance[side][i] && !stance[side][previous]) newest = side;
            if (!stance[0][i] && !stance[1][i]) stance[newest][i] = true;
        }
    }
    for (int side = 0; side < 2; ++side) {
        const std::vector<bool>& on = stance[side];
        const int first = firstTouchDown(on);
        if (first < 0) continue;  // always or never on the ground: nothing to lock against
        std::vector<Eigen::Vector3d> d(M, Eigen::Vector3d::Zero());
        // How far the toes are turned down about the ankle. A stance foot on its ankle whose toes rise
        // again after they came down stood on its heel, toes up to 40° (Bandai old 2 and sad 2: the
        // doubled styles' ankle rotations), the ankle held at its planted height: the toes stay as low
        // as they were since touch-down (within the pin tolerance), or at the pivot's height.
        std::vector<double> drop(M, 0.0);
        double lowestToes = 0;
        // Stances: integrate against the pivot's motion from touch-down on.
        for (int k = 0; k < M; ++k) {
            const int i = (first + k) % M, previous = (i + M - 1) % M;
            if (!on[i]) continue;
            Eigen::Vector3d value = Eigen::Vector3d::Zero();
            if (on[previous] && k > 0)
                value = d[previous] - (samples.to[previous][side] - samples.from[previous][side]);
            const double c = samples.clearance[i][side];
            value[up] = c < 0 ? -c : -std::max(0.0, c - kPinTolerance * band);
            d[i] = value;
            if (!toes) continue;
            const double t = samples.toeClearance[i][side];
            lowestToes = on[previous] && k > 0 ? std::min(lowestToes, t) : t;
            drop[i] = std::max(0.0, t - std::max(lowestToes + kPinTolerance * band, c));
        }
        // Swings: from the lift-off's offset to the next touch-down's; raised to the clearance
        // while the other foot carries the body (raising both would float the walker).
        for (int k = 0; k < M; ++k) {
            const int i = (first + k) % M;
            if (on[i] || !on[(i + M - 1) % M]) continue;
            int length = 0;
            while (!on[(i + length) % M]) ++length;
            const Eigen::Vector3d start = d[(i + M - 1) % M], end = d[(i + length) % M];
            const double startDrop = drop[(i + M - 1) % M], endDrop = drop[(i + length) % M];
            for (int s = 0; s < length; ++s) {
                const int j = (i + s) % M;
                const double w = smoothstep((s + 1.0) / (length + 1.0));
                d[j] = start + (end - start) * w;
                // The toes no lower than the pivot: a lifted foot pitches down by itself (Bandai sad 2
                // from 13° toes-up to 70° down within a tenth of the cycle); turned further, its toes
                // pointed into the floor.
                if (toes)
                    drop[j] = std::min(startDrop + (endDrop - startDrop) * w,
                                       std::max(0.0, samples.toeClearance[j][side] - samples.clearance[j][side]));
                if (stance[1 - side][j]) d[j][up] = std::max(d[j][up], clearance - samples.clearance[j][side]);
            }
        }
        for (int i = 0; i < M; ++i) {
            table.block<1, 3>(i, 3 * side) = d[i].transpose();
            if (drop[i] > 0)
                table.block<1, 3>(i, 6 + 3 * side) = toeTurn(samples.toe[i][side], drop[i], up).transpose();
        }
    }
    return table;
}

void moveAnkle(const std::vector<Joint>& joints, const LegChain& leg, const Eigen::Vector3d& offset, double* channels,
               const std::vector<Eigen::Quaterniond>& rotations, const std::vector<Eigen::Vector3d>& positions,
               const Eigen::Vector3d& footTurn) {
    const Eigen::Vector3d hip = positions[leg.hip], knee = positions[leg.knee], ankle = positions[leg.ankle];
    const Eigen::Vector3d target = ankle + offset;
    const Eigen::Vector3d u = hip - knee, v = ankle - knee;
    const double a = u.norm(), b = v.norm();
    if (!(a > 0) || !(b > 0)) return;
    // Knee: the interior angle that puts the ankle at the target's distance from the hip.
    const double reach = std::clamp((target - hip).norm(), std::abs(a - b) + 1e-6 * (a + b), (1 - 1e-4) * (a + b));
    const auto interior = [&](double c) {
        return std::acos(std::clamp((a * a + b * b - c * c) / (2 * a * b), -1.0, 1.0));
    };
    Eigen::Quaterniond kneeTurn = Eigen::Quaterniond::Identity();
    if (leg.hingeInHip.squaredNorm() > 0) {
        // Turning v by φ about the hinge h: u.(R v) = A + B cos φ + C sin φ, which must equal
        // (a² + b² - reach²) / 2; of the two solutions the one nearest the current pose (φ = 0).
        const Eigen::Vector3d h = rotations[leg.hip] * leg.hingeInHip;
        const Eigen::Vector3d along = h.dot(v) * h, across = v - along;
        const double A = u.dot(along), B = u.dot(across), C = u.dot(h.cross(across));
        const double R = std::hypot(B, C);
        if (R > 1e-9 * a * b) {
            const double delta = std::atan2(C, B);
            const double spread = std::acos(std::clamp(((a * a + b * b - reach * reach) / 2 - A) / R, -1.0, 1.0));
            const auto wrapped = [](double x) { return std::remainder(x, 2 * kPi); };
            const double plus = wrapped(delta + spread), minus = wrapped(delta - spread);
            double turn = std::abs(plus) < std::abs(minus) ? plus : minus;
            // Turning the shank by φ about the flexion axis raises the flexion by φ: never below the
            // straightest knee of the styles (nor straighter than the pose already is).
            const double flexion = anglesBetweenFrames(
                leg.kneeAngle, rotations[leg.hip].toRotationMatrix() * leg.kneeFrames.parentLocal,
                rotations[leg.knee].toRotationMatrix() * leg.kneeFrames.childLocal, leg.kneeFrames.side)[0];
            turn = std::max(turn, std::min(0.0, (leg.straightest - flexion) * kPi / 180));
            kneeTurn = Eigen::AngleAxisd(turn, h);
        }
    } else {
        const Eigen::Vector3d bend = u.cross(v);
        if (bend.norm() > 1e-9 * a * b)
            kneeTurn = Eigen::AngleAxisd(interior(reach) - interior((ankle - hip).norm()), bend.normalized());
    }
    // Hip: swing the leg so the ankle points at the target.
    const Eigen::Vector3d bent = knee + kneeTurn * v;
    const Eigen::Quaterniond hipTurn = Eigen::Quaterniond::FromTwoVectors(bent - hip, target - hip);
    const Eigen::Quaterniond hipWorld = hipTurn * rotations[leg.hip];
    const Eigen::Quaterniond kneeWorld = hipTurn * kneeTurn * rotations[leg.knee];
    const int hipParent = joints[leg.hip].parent;
    const Eigen::Quaterniond parent = hipParent >= 0 ? rotations[hipParent] : Eigen::Quaterniond::Identity();
    writeLocal(joints[leg.hip], parent.conjugate() * hipWorld, channels);
    writeLocal(joints[leg.knee], hipWorld.conjugate() * kneeWorld, channels);
    const double angle = footTurn.norm();
    const Eigen::Quaterniond foot =
        angle > 0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, footTurn / angle)) * rotations[leg.ankle]
                  : rotations[leg.ankle];
    writeLocal(joints[leg.ankle], kneeWorld.conjugate() * foot, channels);
}

}  // namespace anechoic::detail
