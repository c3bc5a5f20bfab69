// The Synthesizer (synthesis.hpp): the model's consistency checks, the blend of a style vector and
// the pose at any phase. Ground contact and the foot lock of a blend are in ground_contact.cpp.
#include "synthesis.hpp"

#include "detail/foot_lock.hpp"
#include "detail/joint_range.hpp"
#include "detail/rotation_blend.hpp"
#include "euler.hpp"
#include "flexion_setting.hpp"
#include "portable_math.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace anechoic {
namespace {

using cd = std::complex<double>;
using portable::kPi;

// Re c_0 + 2 Re sum_{k=1}^{K} c_k z^k, with powers[k] = z^k.
double seriesValue(const cd* coefficients, int harmonics, const cd* powers) {
    double sum = 0;
    for (int k = 1; k <= harmonics; ++k) sum += (coefficients[k] * powers[k]).real();
    return coefficients[0].real() + 2.0 * sum;
}

// Value at `phase` of the series in column `column` of coefficient rows 0..K.
double columnSeries(const Eigen::MatrixXcd& coefficients, int column, double phase) {
    const int K = static_cast<int>(coefficients.rows()) - 1;
    const cd step = std::polar(1.0, 2.0 * kPi * phase);
    cd power = step;
    double sum = 0;
    const cd* c = coefficients.col(column).data();
    for (int k = 1; k <= K; ++k) {
        sum += (c[k] * power).real();
        power *= step;
    }
    return c[0].real() + 2.0 * sum;
}

}  // namespace

Synthesizer::Synthesizer(SynthesisModel model) : model_(std::move(model)) {
    const SynthesisModel& m = model_;
    const int styles = m.styleCount() + 1;
    const int features = static_cast<int>(m.dofs.size()) * m.sources.count();
    if (static_cast<int>(m.perStyle.size()) != styles || m.neutralWeights.size() != features ||
        m.styleEffects.rows() != features || m.styleEffects.cols() != m.styleCount())
        throw std::invalid_argument("synthesis model: per-style tables do not match the styles, DoFs and sources");
    for (int s = 0; s < styles; ++s) {
        const StyleTables& t = m.perStyle[s];
        if (t.channelCycles.rows() != m.channelCount() || t.channelCycles.cols() != m.harmonics + 1 ||
            t.channelDisplacement.size() != m.channelCount() || t.delays.size() != features ||
            t.dofMeans.size() != static_cast<int>(m.dofs.size()) || !(t.cycleSeconds > 0) ||
            t.flexionCalibration.rows() != static_cast<int>(m.dofs.size()) ||
            t.flexionCalibration.cols() != m.harmonics + 1)
            throw std::invalid_argument("synthesis model: the tables of style " + std::to_string(s) +
                                        " have the wrong size");
    }
    const int jointCount = static_cast<int>(m.skeleton.joints.size());
    if (m.translationJoint < 0 || m.translationJoint >= jointCount)
        throw std::invalid_argument("synthesis model: the translation joint " + std::to_string(m.translationJoint) +
                                    " is outside 0.." + std::to_string(jointCount - 1));
    rootPositionAxis_.assign(m.channelCount(), -1);
    const Joint& carrier = m.skeleton.joints[m.translationJoint];
    for (std::size_t c = 0; c < carrier.channels.size(); ++c)
        if (!isRotation(carrier.channels[c])) {
            rootPositionAxis_[carrier.firstChannel + c] = channelAxis(carrier.channels[c]);
            carrierChannel_[channelAxis(carrier.channels[c])] = carrier.firstChannel + static_cast<int>(c);
        }
    if (m.ground.available) {
        if (m.ground.verticalAxis < 0 || m.ground.verticalAxis > 2 || !(m.ground.legLength > 0))
            throw std::invalid_argument(
                "synthesis model: ground contact needs a vertical axis 0..2 and a positive leg length");
        for (const std::vector<FootPoint>& foot : m.ground.feet) {
            if (foot.empty()) throw std::invalid_argument("synthesis model: ground contact has a foot without points");
            for (const FootPoint& point : foot)
                if (point.joint < 0 || point.joint >= jointCount ||
                    point.endSite >= static_cast<int>(m.skeleton.endSites.size()) ||
                    (point.endSite >= 0 && m.skeleton.endSites[point.endSite].parent != point.joint) ||
                    !std::isfinite(point.plantedHeight))
                    throw std::invalid_argument(
                        "synthesis model: a foot point of the ground contact names no joint or end site of the skeleton");
        }
    }
    for (std::size_t d = 0; d < m.dofs.size(); ++d) {
        const SynthesisDof& dof = m.dofs[d];
        if (!dof.applied) continue;
        if (dof.frames.parentJoint < 0 || dof.frames.parentJoint >= jointCount || dof.frames.childJoint < 0 ||
            dof.frames.childJoint >= jointCount ||
            !isStrictAncestor(m.skeleton.joints, dof.frames.parentJoint, dof.frames.childJoint))
            throw std::invalid_argument("synthesis model: DoF " + dof.dof.name() + " has invalid segment joints");
        EulerOrder order;
        std::array<int, 3> columns;
        if (!eulerChannels(m.skeleton.joints[dof.frames.childJoint], order, columns))
            throw std::invalid_argument("synthesis model: DoF " + dof.dof.name() +
                                        " acts on a joint without three rotation channels");
        dofOrder_.push_back(static_cast<int>(d));
    }
    std::stable_sort(dofOrder_.begin(), dofOrder_.end(),
                     [&](int a, int b) { return m.dofs[a].frames.childJoint < m.dofs[b].frames.childJoint; });
    if (m.ground.available)
        for (int side = 0; side < 2; ++side)
            legs_[side] = detail::legChainOf(m.skeleton.joints, m.ground.feet[side][0].joint, m.dofs);
    // The lock's straightest knee: the lowest knee flexion of the styles' trajectories (as poses set it).
    std::vector<Eigen::MatrixXcd> trajectories;
    for (LegChain& leg : legs_) {
        if (leg.kneeDof < 0 || !m.dofs[leg.kneeDof].applied) continue;
        if (trajectories.empty())
            for (int s = 0; s <= m.styleCount(); ++s) trajectories.push_back(styleTrajectories(s));
        leg.straightest = 360;
        for (int s = 0; s <= m.styleCount(); ++s) {
            const Eigen::MatrixXcd calibration = m.perStyle[s].flexionCalibration.transpose();
            const Eigen::MatrixXcd trajectory = trajectories[s].transpose();
            constexpr int kPhases = 256;
            for (int k = 0; k < kPhases; ++k) {
                const double phase = static_cast<double>(k) / kPhases;
                leg.straightest = std::min(leg.straightest, columnSeries(trajectory, leg.kneeDof, phase) +
                                                                columnSeries(calibration, leg.kneeDof, phase));
            }
        }
    }
    for (const LegChain& leg : legs_)
        if (leg.valid())
            for (int joint : {leg.hip, leg.knee, leg.ankle}) {
                const Joint& j = m.skeleton.joints[joint];
                for (std::size_t c = 0; c < j.channels.size(); ++c)
                    if (isRotation(j.channels[c])) lockChannels_.push_back(j.firstChannel + static_cast<int>(c));
            }
    // A foot whose own joints (or those below) are modelled DoFs follows the model instead.
    for (int side = 0; side < 2; ++side) {
        const int ankle = legs_[side].ankle;
        keepFoot_[side] = legs_[side].valid() && !dofOrder_.empty();
        for (int d : dofOrder_) {
            const int child = m.dofs[d].frames.childJoint;
            if (ankle >= 0 && (child == ankle || isStrictAncestor(m.skeleton.joints, ankle, child)))
                keepFoot_[side] = false;
        }
    }
    rangeOfMotion_ = detail::rangeOfMotion(m);
}

BlendedStyle Synthesizer::blend(const Eigen::VectorXd& e) const {
    const SynthesisModel& m = model_;
    if (e.size() != m.styleCount())
        throw std::invalid_argument("synthesis: " + std::to_string(e.size()) + " style values given, the model has " +
                                    std::to_string(m.styleCount()) + " styles");
    if (!e.allFinite()) throw std::invalid_argument("synthesis: style values must be finite numbers");
    // Table T of StyleTables blended: T_neutral + sum_k e_k (T_k - T_neutral).
    const auto mix = [&](auto StyleTables::*table) {
        const auto& neutral = m.perStyle[0].*table;
        auto out = neutral;
        for (int k = 0; k < m.styleCount(); ++k) out += e[k] * (m.perStyle[k + 1].*table - neutral);
        return out;
    };
    BlendedStyle b;
    b.styleValues = e;
    b.channelCoefficients = mix(&StyleTables::channelCycles);
    detail::blendRotationChannels(m, e, b.channelCoefficients);
    b.displacement = mix(&StyleTables::channelDisplacement);
    b.delays = mix(&StyleTables::delays);
    const bool styleWeights = m.perStyle[0].weights.size() > 0;
    b.weights = styleWeights ? mix(&StyleTables::weights) : Eigen::VectorXd(m.neutralWeights + m.styleEffects * e);
    b.cycleSeconds = mix(&StyleTables::cycleSeconds);
    if (!(b.cycleSeconds > 0))
        throw std::invalid_argument("synthesis: these style values give a cycle duration of " +
                                    std::to_string(b.cycleSeconds) + " s (the blend is extrapolated too far)");
    b.flexionCalibration = mix(&StyleTables::flexionCalibration);
    // Each style's modelled trajectories (its fitted weights and delays), blended linearly. Blending the delays instead
    // mixed the phases of sources that trade delay for weight between styles, and the legs of blends stepped as little
    // as a quarter stride. (Column 0, the DoF means, blends with them.)
    const Eigen::MatrixXcd neutral = styleTrajectories(0);
    b.dofCoefficients = neutral;
    for (int k = 0; k < m.styleCount(); ++k)
        if (e[k] != 0) b.dofCoefficients += e[k] * (styleTrajectories(k + 1) - neutral);
    // Row-major access in pose(): transpose once so each row's coefficients are contiguous.
    b.channelCoefficients.transposeInPlace();
    b.dofCoefficients.transposeInPlace();
    b.flexionCalibration.transposeInPlace();
    b.groundCorrection = Eigen::MatrixXd::Zero(0, 3);
    applyFootFlat(b);
    applyGroundContact(b);
    if (sharedStyle_.size() == e.size() && sharedStyle_ == e) {
        b.footFlat.resize(0, 2);
        b.lockEffect = sharedEffect_;
    } else {
        applyFootLock(b);    // and its effect
        applyLockEffect(b);  // the flat stance foot's alone, where there is no lock
    }
    return b;
}

Eigen::MatrixXcd Synthesizer::styleTrajectories(int style) const {
    const SynthesisModel& m = model_;
    const StyleTables& t = m.perStyle[style];
    const int dofs = static_cast<int>(m.dofs.size()), n = m.sources.count(), K = m.sources.bandLimit();
    const double period = m.sources.period;
    Eigen::VectorXd weights = t.weights;
    if (weights.size() == 0)  // model files written before the styles' own weights
        weights = style == 0 ? m.neutralWeights : Eigen::VectorXd(m.neutralWeights + m.styleEffects.col(style - 1));
    Eigen::MatrixXcd out = Eigen::MatrixXcd::Zero(dofs, K + 1);
    for (int d = 0; d < dofs; ++d) {
        out(d, 0) = t.dofMeans[d];
        for (int j = 0; j < n; ++j) {
            const int p = d * n + j;
            const cd step = std::polar(1.0, -2.0 * kPi * t.delays[p] / period);
            cd ramp = step;
            for (int k = 1; k <= K; ++k) {
                out(d, k) += weights[p] / period * m.sources.coefficients(j, k) * ramp;
                ramp *= step;
            }
        }
    }
    return out;
}

double Synthesizer::dofValue(const BlendedStyle& b, int dof, double phase) const {
    return columnSeries(b.dofCoefficients, dof, phase);
}

double Synthesizer::flexionTarget(const BlendedStyle& b, int dof, double phase) const {
    return columnSeries(b.dofCoefficients, dof, phase) + columnSeries(b.flexionCalibration, dof, phase);
}

Eigen::Vector3d Synthesizer::translationOf(int joint, const double* channels) const {
    const Joint& j = model_.skeleton.joints[joint];
    Eigen::Vector3d t = j.offset;
    for (std::size_t c = 0; c < j.channels.size(); ++c) {
        if (isRotation(j.channels[c])) continue;
        const int axis = channelAxis(j.channels[c]);
        const double value = channels[j.firstChannel + c];
        t[axis] = (model_.positionsReplaceOffsets && j.parent >= 0) ? value : t[axis] + value;
    }
    return t;
}

void Synthesizer::forwardKinematics(const double* channels, std::vector<Eigen::Quaterniond>& rotations,
                                    std::vector<Eigen::Vector3d>* positions, int fromJoint) const {
    const auto& joints = model_.skeleton.joints;
    for (int j = fromJoint; j < static_cast<int>(joints.size()); ++j) {
        const Eigen::Quaterniond local = localRotation(joints[j], channels);
        const int p = joints[j].parent;
        rotations[j] = p < 0 ? local : rotations[p] * local;
        if (positions)
            (*positions)[j] = p < 0 ? translationOf(j, channels)
                                    : Eigen::Vector3d((*positions)[p] + rotations[p] * translationOf(j, channels));
    }
}

void Synthesizer::pose(const BlendedStyle& b, double cycles, double* channels) const {
    pose(b, cycles, channels, nullptr);
}

void Synthesizer::pose(const BlendedStyle& b, double cycles, double* channels, double* freeLegs) const {
    const SynthesisModel& m = model_;
    const double whole = std::floor(cycles), phase = cycles - whole;
    const int H = m.harmonics;
    const int K = static_cast<int>(b.dofCoefficients.rows()) - 1;
    const int maxPower = std::max(H, K);
    thread_local std::vector<cd> powers;
    powers.resize(maxPower + 1);
    const cd step = std::polar(1.0, 2.0 * kPi * phase);
    powers[0] = 1.0;
    for (int k = 1; k <= maxPower; ++k) powers[k] = powers[k - 1] * step;
    for (int c = 0; c < m.channelCount(); ++c)
        channels[c] =
            seriesValue(b.channelCoefficients.col(c).data(), H, powers.data()) + b.displacement[c] * (whole + phase);
    if (b.groundCorrection.rows() > 0) {
        double correction[3];
        detail::periodicCatmullRom(b.groundCorrection, phase, correction);
        for (int a = 0; a < 3; ++a)
            if (carrierChannel_[a] >= 0) channels[carrierChannel_[a]] += correction[a];
    }
    if (!dofOrder_.empty() && b.dofCoefficients.rows() > 0)
        setFlexions(b, phase, powers.data(), channels, freeLegs);
    else if (freeLegs)
        for (std::size_t c = 0; c < lockChannels_.size(); ++c) freeLegs[c] = channels[lockChannels_[c]];
    if (b.footLock.rows() > 0) lockFeet(b, phase, channels);
    if (b.lockEffect.rows() > 0) {
        thread_local std::vector<double> change;
        change.resize(lockChannels_.size());
        detail::periodicCatmullRom(b.lockEffect, phase, change.data());
        for (std::size_t c = 0; c < lockChannels_.size(); ++c) channels[lockChannels_[c]] += change[c];
    }
}

void Synthesizer::setFlexions(const BlendedStyle& b, double phase, const cd* powers, double* channels,
                              double* freeLegs) const {
    const SynthesisModel& m = model_;
    const int H = m.harmonics;
    const int K = static_cast<int>(b.dofCoefficients.rows()) - 1;
    // Local rotations once (the trigonometry); after a joint is turned only products are redone.
    thread_local std::vector<Eigen::Quaterniond> locals, rotations;
    jointRotations(m.skeleton.joints, channels, locals, rotations);
    std::array<Eigen::Quaterniond, 2> foot, ankle;
    for (int side = 0; side < 2; ++side)
        if (keepFoot_[side]) {
            foot[side] = rotations[legs_[side].ankle];
            ankle[side] = locals[legs_[side].ankle];
        }
    for (int d : dofOrder_) {
        const SynthesisDof& dof = m.dofs[d];
        const double target = seriesValue(b.dofCoefficients.col(d).data(), K, powers) +
                              seriesValue(b.flexionCalibration.col(d).data(), H, powers);
        setFlexion(m.skeleton.joints, dof.dof.joint, dof.frames, target, channels, locals, rotations);
    }
    // A stance foot keeps the base pose's world orientation (the styles' recorded mean cycles, flat
    // on the ground), a swing foot its ankle angle: the ankle is not a modelled DoF, and following
    // the shank that the model's hip and knee turned, the demo's stance toes were lifted 2-8 cm
    // (sad) with the heel down; keeping the world orientation in swing too dragged the toes of
    // walks whose modelled knee flexes less than the data's (happy).
    if (freeLegs)
        for (std::size_t c = 0; c < lockChannels_.size(); ++c) freeLegs[c] = channels[lockChannels_[c]];
    if (b.footFlat.rows() == 0) return;
    double flat[2];
    detail::periodicCatmullRom(b.footFlat, phase, flat);
    for (int side = 0; side < 2; ++side)
        if (keepFoot_[side]) {
            const Eigen::Quaterniond kept = rotations[legs_[side].knee].conjugate() * foot[side];
            detail::writeLocal(m.skeleton.joints[legs_[side].ankle],
                               ankle[side].slerp(std::clamp(flat[side], 0.0, 1.0), kept), channels);
        }
}

void Synthesizer::lockFeet(const BlendedStyle& b, double phase, double* channels) const {
    double offsets[12];
    detail::periodicCatmullRom(b.footLock, phase, offsets);
    thread_local std::vector<Eigen::Quaterniond> rotations;
    thread_local std::vector<Eigen::Vector3d> positions;
    rotations.resize(model_.skeleton.joints.size());
    positions.resize(model_.skeleton.joints.size());
    forwardKinematics(channels, rotations, &positions, 0);
    // The legs are separate chains: moving one leaves the other's joints where they were.
    for (int side = 0; side < 2; ++side)
        detail::moveAnkle(model_.skeleton.joints, legs_[side], Eigen::Vector3d(offsets + 3 * side), channels, rotations,
                          positions, Eigen::Vector3d(offsets + 6 + 3 * side));
}

double Synthesizer::cycleSeconds(const Eigen::VectorXd& e) const { return blend(e).cycleSeconds; }

Eigen::Vector3d Synthesizer::stride(const Eigen::VectorXd& e) const {
    const BlendedStyle b = blend(e);
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (int c = 0; c < model_.channelCount(); ++c)
        if (rootPositionAxis_[c] >= 0) out[rootPositionAxis_[c]] += b.displacement[c];
    return out;
}

}  // namespace anechoic
