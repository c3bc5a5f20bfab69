// The range of motion as rotation vectors: see detail/joint_range.hpp.
#include "detail/joint_range.hpp"

#include "motion.hpp"
#include "portable_math.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace anechoic::detail {

Eigen::Vector3d logMap(Eigen::Quaterniond q) {
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    const double s = q.vec().norm();
    if (s < 1e-12) return 2.0 * q.vec();
    return 2.0 * std::atan2(s, q.w()) / s * q.vec();
}

Eigen::Quaterniond expMap(const Eigen::Vector3d& v) {
    const double angle = v.norm();
    if (angle < 1e-12) return Eigen::Quaterniond(1.0, v.x() / 2, v.y() / 2, v.z() / 2).normalized();
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

std::vector<bool> rangeJoints(const SynthesisModel& m) {
    const std::vector<Joint>& joints = m.skeleton.joints;
    std::vector<bool> checked(joints.size(), false);
    for (std::size_t j = 0; j < joints.size(); ++j)
        for (ChannelType c : joints[j].channels) checked[j] = checked[j] || isRotation(c);
    for (int j = m.translationJoint; j >= 0; j = joints[j].parent) checked[j] = false;
    return checked;
}

namespace {

constexpr int kPhases = 64;

// Every channel of a mean cycle (channels x (harmonics + 1) Fourier coefficients) at phase i / kPhases.
void cycleFrame(const Eigen::MatrixXcd& cycles, int i, std::vector<double>& frame) {
    const std::complex<double> step = std::polar(1.0, 2.0 * portable::kPi * i / kPhases);
    std::vector<std::complex<double>> powers(cycles.cols(), 1.0);
    for (std::size_t k = 1; k < powers.size(); ++k) powers[k] = powers[k - 1] * step;
    frame.resize(cycles.rows());
    for (Eigen::Index c = 0; c < cycles.rows(); ++c) {
        std::complex<double> sum = 0;
        for (Eigen::Index k = 1; k < cycles.cols(); ++k) sum += cycles(c, k) * powers[k];
        frame[c] = cycles(c, 0).real() + 2.0 * sum.real();
    }
}

Eigen::MatrixXd emptyRange(std::size_t joints) {
    Eigen::MatrixXd range(joints, 6);
    range.leftCols(3).setConstant(std::numeric_limits<double>::infinity());
    range.rightCols(3).setConstant(-std::numeric_limits<double>::infinity());
    return range;
}

// Widens row j of `range` by the joint's rotation in `frame`.
void widen(Eigen::MatrixXd& range, std::size_t j, const Joint& joint, const Eigen::Quaterniond& reference,
           const double* frame) {
    const Eigen::Vector3d v = rotationAboutReference(joint, reference, frame);
    range.row(j).head(3) = range.row(j).head(3).cwiseMin(v.transpose());
    range.row(j).tail(3) = range.row(j).tail(3).cwiseMax(v.transpose());
}

// The range over every style's mean cycle (kPhases phases), widening `range`.
void widenByMeanCycles(const SynthesisModel& m, const std::vector<bool>& checked,
                       const std::vector<Eigen::Quaterniond>& reference, Eigen::MatrixXd& range) {
    std::vector<double> frame;
    for (const StyleTables& t : m.perStyle)
        for (int i = 0; i < kPhases; ++i) {
            cycleFrame(t.channelCycles, i, frame);
            for (std::size_t j = 0; j < checked.size(); ++j)
                if (checked[j]) widen(range, j, m.skeleton.joints[j], reference[j], frame.data());
        }
}

}  // namespace

std::vector<Eigen::Quaterniond> referenceRotations(const SynthesisModel& m) {
    const std::vector<Joint>& joints = m.skeleton.joints;
    const std::vector<bool> checked = rangeJoints(m);
    std::vector<Eigen::Vector4d> sums(joints.size(), Eigen::Vector4d::Zero());
    std::vector<Eigen::Quaterniond> first(joints.size(), Eigen::Quaterniond::Identity());
    std::vector<double> frame;
    for (int i = 0; i < kPhases; ++i) {
        cycleFrame(m.perStyle[0].channelCycles, i, frame);
        for (std::size_t j = 0; j < joints.size(); ++j) {
            if (!checked[j]) continue;
            const Eigen::Quaterniond q = localRotation(joints[j], frame.data());
            if (i == 0) first[j] = q;
            // q and -q are one rotation: average the copies on the first phase's side.
            sums[j] += (q.dot(first[j]) < 0 ? -1.0 : 1.0) * q.coeffs();
        }
    }
    std::vector<Eigen::Quaterniond> out(joints.size(), Eigen::Quaterniond::Identity());
    for (std::size_t j = 0; j < joints.size(); ++j)
        if (checked[j]) out[j].coeffs() = sums[j].normalized();
    return out;
}

RangeOfMotion rangeOfMotion(const SynthesisModel& m) {
    RangeOfMotion out;
    out.checked = rangeJoints(m);
    out.reference = referenceRotations(m);
    out.recorded = m.jointRange.rows() == static_cast<Eigen::Index>(m.skeleton.joints.size());
    if (out.recorded) {
        out.range = m.jointRange;
    } else {
        out.range = emptyRange(out.checked.size());
        widenByMeanCycles(m, out.checked, out.reference, out.range);
    }
    return out;
}

Eigen::MatrixXd recordedJointRange(const SynthesisModel& m, const std::vector<RecordedTrial>& trials) {
    const std::vector<Joint>& joints = m.skeleton.joints;
    const std::vector<bool> checked = rangeJoints(m);
    const std::vector<Eigen::Quaterniond> reference = referenceRotations(m);
    Eigen::MatrixXd range = emptyRange(joints.size());
    for (const RecordedTrial& trial : trials)
        for (int ci : trial.gait->keptCycleIndices()) {
            const GaitCycle& cycle = trial.gait->cycles[ci];
            if (cycle.endFrame - cycle.startFrame < 2) continue;
            for (int f = cycle.startFrame; f <= cycle.endFrame; ++f) {
                const int loop = trial.gait->loopPeriod;
                const double* frame =
                    trial.motion->frame(std::min(loop > 0 ? f % loop : f, trial.motion->frameCount - 1));
                for (std::size_t j = 0; j < joints.size(); ++j)
                    if (checked[j]) widen(range, j, joints[j], reference[j], frame);
            }
        }
    widenByMeanCycles(m, checked, reference, range);
    for (std::size_t j = 0; j < joints.size(); ++j)
        if (!checked[j]) range.row(j).setZero();
    return range;
}

Eigen::Vector3d rotationAboutReference(const Joint& joint, const Eigen::Quaterniond& reference, const double* frame) {
    return logMap(reference.conjugate() * localRotation(joint, frame)) / portable::kDegree;
}

}  // namespace anechoic::detail
