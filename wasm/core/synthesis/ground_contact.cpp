// Ground contact of a blend (synthesis.hpp): the carrier's height and horizontal path from one
// sampled cycle, then the stance feet locked with a two-bone IK (detail/foot_lock.hpp).
#include "synthesis.hpp"

#include "detail/foot_lock.hpp"
#include "fourier.hpp"
#include "portable_math.hpp"

#include <algorithm>
#include <cmath>
#include <complex>

namespace anechoic {
namespace {

using cd = std::complex<double>;
using portable::kPi;
// Poses per cycle sampled for the ground contact (its table; the poses' harmonics need several
// samples per period for the interpolation), the clearance (fraction of the leg length) below
// which a foot may carry weight, and the ground speed (fraction of the data's walking speed)
// above which it does not.
constexpr int kGroundSamples = 256;
constexpr double kContactBand = 0.04;
constexpr double kPlantedSpeed = 0.5;
// The least height (fraction of the leg length) of a swing foot's lowest point above its planted height.
constexpr double kSwingClearance = 0.025;
// The ground speed (fraction of the walking speed) from which a foot of the base pose is in swing
// (its stance slides up to about 0.75 of it there: the carrier moves at constant speed).
constexpr double kFlatSpeed = 1.0;

// The carrier's horizontal velocity per sample (per cycle) against the planted feet: each foot's
// lowest point, weighted by how near the ground it is (clearance per sample and point, rows of P)
// and how slowly it would move over the ground at the data's speed (`velocity`: per point and
// horizontal axis, relative to the carrier); returns the mean (the travel per cycle).
Eigen::Vector2d carrierVelocityFromFeet(const std::vector<double>& clearance,
                                        const std::vector<std::vector<double>>& velocity,
                                        const std::array<std::vector<int>, 2>& sidePoints,
                                        const Eigen::Vector2d& stride, double band, double slow,
                                        std::array<std::vector<double>, 2>& carrierVelocity) {
    const int M = static_cast<int>(velocity[0].size());
    const int P = static_cast<int>(velocity.size()) / 2;
    const Eigen::Vector2d direction =
        stride.norm() > 0 ? Eigen::Vector2d(stride.normalized()) : Eigen::Vector2d::UnitX();
    carrierVelocity = {{std::vector<double>(M), std::vector<double>(M)}};
    Eigen::Vector2d footTravel = Eigen::Vector2d::Zero();
    for (int i = 0; i < M; ++i) {
        double weightSum = 0, best = 1e300;
        Eigen::Vector2d v = Eigen::Vector2d::Zero(), stanceVelocity = Eigen::Vector2d::Zero();
        for (int side = 0; side < 2; ++side) {
            int nearest = sidePoints[side][0];
            for (int p : sidePoints[side])
                if (clearance[static_cast<std::size_t>(i) * P + p] <
                    clearance[static_cast<std::size_t>(i) * P + nearest])
                    nearest = p;
            const Eigen::Vector2d relativeVelocity(velocity[2 * nearest][i], velocity[2 * nearest + 1][i]);
            const double x = clearance[static_cast<std::size_t>(i) * P + nearest] / band;
            const double y = (relativeVelocity + stride).norm() / slow;
            const double rank = x + std::max(0.0, relativeVelocity.dot(direction)) / slow;
            if (rank < best) {
                best = rank;
                stanceVelocity = relativeVelocity;
            }
            if (x >= 1 || y >= 1) continue;
            const double weight = (1 - x) * (1 - x) * (1 - y) * (1 - y);
            v -= weight * relativeVelocity;
            weightSum += weight;
        }
        v = weightSum > 0 ? Eigen::Vector2d(v / weightSum) : Eigen::Vector2d(-stanceVelocity);
        carrierVelocity[0][i] = v[0];
        carrierVelocity[1][i] = v[1];
        footTravel += v / M;
    }
    return footTravel;
}

}  // namespace

void Synthesizer::applyGroundContact(BlendedStyle& b) const {
    const SynthesisModel& m = model_;
    const GroundContact& g = m.ground;
    if (!g.available) return;
    // One cycle of poses without the correction: feet relative to the carrier, and their clearance.
    const int M = kGroundSamples;
    const int up = g.verticalAxis;
    const int joints = static_cast<int>(m.skeleton.joints.size());
    const int carrier = m.translationJoint, carrierParent = m.skeleton.joints[carrier].parent;
    std::vector<const FootPoint*> points;
    std::array<std::vector<int>, 2> sidePoints;
    for (int side = 0; side < 2; ++side)
        for (const FootPoint& point : g.feet[side]) {
            sidePoints[side].push_back(static_cast<int>(points.size()));
            points.push_back(&point);
        }
    const int P = static_cast<int>(points.size());
    std::vector<double> channels(m.channelCount());
    std::vector<Eigen::Quaterniond> rotations(joints);
    std::vector<Eigen::Vector3d> positions(joints);
    std::vector<Eigen::Vector3d> carrierPath(M);
    std::vector<std::vector<double>> relative(2 * P, std::vector<double>(M));  // point p, horizontal axis h: row 2p + h
    std::vector<double> clearance(static_cast<std::size_t>(M) * P), lift(M);
    std::array<int, 2> horizontal{{(up + 1) % 3, (up + 2) % 3}};
    Eigen::Matrix3d parentAxes =
        Eigen::Matrix3d::Identity();  // constant: the carrier's ancestors have constant channels
    for (int i = 0; i < M; ++i) {
        pose(b, static_cast<double>(i) / M, channels.data());
        forwardKinematics(channels.data(), rotations, &positions, 0);
        if (i == 0 && carrierParent >= 0) parentAxes = rotations[carrierParent].toRotationMatrix();
        carrierPath[i] = positions[carrier];
        double lowest = 1e300;
        for (int p = 0; p < P; ++p) {
            Eigen::Vector3d world = positions[points[p]->joint];
            if (points[p]->endSite >= 0)
                world += rotations[points[p]->joint] * m.skeleton.endSites[points[p]->endSite].offset;
            for (int h = 0; h < 2; ++h) relative[2 * p + h][i] = world[horizontal[h]] - carrierPath[i][horizontal[h]];
            clearance[static_cast<std::size_t>(i) * P + p] = world[up] - points[p]->plantedHeight;
            lowest = std::min(lowest, clearance[static_cast<std::size_t>(i) * P + p]);
        }
        // The foot nearest the ground touches it.
        lift[i] = -lowest;
        for (int p = 0; p < P; ++p) clearance[static_cast<std::size_t>(i) * P + p] += lift[i];
    }
    // Velocities of the points relative to the carrier (per cycle), spectrally.
    std::vector<std::vector<double>> velocity(2 * P);
    for (int r = 0; r < 2 * P; ++r) {
        Spectrum spectrum = realFft(relative[r]);
        for (int k = 0; k < static_cast<int>(spectrum.size()); ++k)
            spectrum[k] *= (2 * k < M) ? cd(0.0, 2.0 * kPi * k) : cd(0.0);
        velocity[r] = inverseRealFft(spectrum, M);
    }
    // The data's stride, in world axes.
    Eigen::Vector3d strideLocal = Eigen::Vector3d::Zero();
    for (int c = 0; c < m.channelCount(); ++c)
        if (rootPositionAxis_[c] >= 0) strideLocal[rootPositionAxis_[c]] += b.displacement[c];
    const Eigen::Vector3d strideWorld = parentAxes * strideLocal;
    const Eigen::Vector2d stride(strideWorld[horizontal[0]], strideWorld[horizontal[1]]);
    // The carrier moves against the planted foot: each foot's lowest point, weighted by how near
    // the ground it is and how slowly it would move over the ground at the data's speed (a swing
    // foot skimming the floor is not planted); both feet share the double support. When neither
    // passes, the foot lowest in clearance plus forward speed relative to the carrier carries the
    // body (a stance foot moves backwards, a swing foot forwards: moving forwards at `slow` counts
    // as one band of clearance).
    const double band = kContactBand * g.legLength, slow = kPlantedSpeed * std::max(stride.norm(), 1e-12);
    std::array<std::vector<double>, 2> carrierVelocity;
    const Eigen::Vector2d footTravel =
        carrierVelocityFromFeet(clearance, velocity, sidePoints, stride, band, slow, carrierVelocity);
    // Following the feet, a cycle travels as far as the legs step (footTravel). Keeping the data's
    // stride instead: v -> alpha v + beta with alpha footTravel + beta = stride (the feet then slide
    // by alpha - 1 of their speed); either way only the periodic part alpha (v - footTravel) is new.
    const double alpha = !g.keepDataStride                  ? 1.0
                         : footTravel.squaredNorm() > 1e-24 ? stride.dot(footTravel) / footTravel.squaredNorm()
                                                            : 0.0;
    // World-space correction per sample: the new horizontal path (the integral of the periodic
    // part, trapezoids) minus the carrier's periodic horizontal motion, both centred; and the lift.
    Eigen::MatrixXd world = Eigen::MatrixXd::Zero(M, 3);
    for (int h = 0; h < 2; ++h) {
        const double travel = footTravel[h];
        std::vector<double> path(M, 0.0);
        for (int i = 1; i < M; ++i)
            path[i] = path[i - 1] + alpha * 0.5 * (carrierVelocity[h][i - 1] + carrierVelocity[h][i] - 2 * travel) / M;
        double mean = 0;
        for (int i = 0; i < M; ++i) {
            world(i, horizontal[h]) = path[i] - (carrierPath[i][horizontal[h]] - strideWorld[horizontal[h]] * i / M);
            mean += world(i, horizontal[h]) / M;
        }
        world.col(horizontal[h]).array() -= mean;
    }
    for (int i = 0; i < M; ++i) world(i, up) = lift[i];
    // Into the carrier's channel axes (rows: (parentAxes^T w)^T = w^T parentAxes).
    b.groundCorrection = world * parentAxes;
    if (!g.keepDataStride) {
        Eigen::Vector3d travel = strideWorld;
        travel[horizontal[0]] = footTravel[0];
        travel[horizontal[1]] = footTravel[1];
        const Eigen::Vector3d local = parentAxes.transpose() * travel;
        for (int a = 0; a < 3; ++a)
            if (carrierChannel_[a] >= 0) b.displacement[carrierChannel_[a]] = local[a];
    }
}

void Synthesizer::applyFootFlat(BlendedStyle& b) const {
    const SynthesisModel& m = model_;
    // Part of the foot lock: alone, the flat stance foot is no longer the lowest point where the
    // modelled knee lowers the swing toes (Bandai neutral slip 90th 5 -> 205 cm/s, demo happy 36
    // -> 570); the lock's swing clearance lifts them.
    if (!m.ground.available || !m.ground.lockFeet || (!keepFoot_[0] && !keepFoot_[1])) return;
    // The base pose (the blended mean cycles, no modelled flexions, the carrier at constant
    // speed): a foot is flat where its lowest point is within half the contact band of the
    // ground (the lower foot's) and moves over it at under half kFlatSpeed, free beyond
    // the band and the speed; smoothstep between, so the weight is continuous in the model.
    BlendedStyle base = b;
    base.dofCoefficients.resize(0, 0);
    const int M = kGroundSamples, up = m.ground.verticalAxis;
    const auto world = footPointsOverCycle(base);
    std::vector<std::array<double, 2>> clearance(M);
    for (int i = 0; i < M; ++i)
        for (int side = 0; side < 2; ++side) {
            clearance[i][side] = 1e300;
            for (std::size_t p = 0; p < world[i][side].size(); ++p)
                clearance[i][side] =
                    std::min(clearance[i][side], world[i][side][p][up] - m.ground.feet[side][p].plantedHeight);
        }
    Eigen::Vector3d stride = Eigen::Vector3d::Zero();
    for (int c = 0; c < m.channelCount(); ++c)
        if (rootPositionAxis_[c] >= 0) stride[rootPositionAxis_[c]] += b.displacement[c];
    stride[up] = 0;
    const double band = kContactBand * m.ground.legLength, slow = kFlatSpeed * std::max(stride.norm(), 1e-12) / M;
    const auto fade = [](double t) {  // 1 up to 0.5, 0 from 1
        const double u = std::clamp(2 * t - 1, 0.0, 1.0);
        return 1 - u * u * (3 - 2 * u);
    };
    // Extrapolated blends too: with the lock as it is now, a flat stance foot at 1.5 and 2 slips
    // less (of the Bandai model's 28 exaggerations 19 -> 23 meet every target; docs/synthesis.md).
    b.footFlat = Eigen::MatrixXd::Zero(M, 2);
    for (int i = 0; i < M; ++i) {
        const double ground = std::min(clearance[i][0], clearance[i][1]);
        for (int side = 0; side < 2; ++side) {
            double fastest = 0;  // of the foot's points over the ground to the next sample
            for (std::size_t p = 0; p < world[i][side].size(); ++p) {
                Eigen::Vector3d step = world[i + 1][side][p] - world[i][side][p];
                step[up] = 0;
                fastest = std::max(fastest, step.norm());
            }
            b.footFlat(i, side) = fade((clearance[i][side] - ground) / band) * fade(fastest / slow);
        }
    }
}

void Synthesizer::applyFootLock(BlendedStyle& b) const {
    const SynthesisModel& m = model_;
    if (!m.ground.available || !m.ground.lockFeet || !legs_[0].valid() || !legs_[1].valid()) return;
    const int M = kGroundSamples, up = m.ground.verticalAxis;
    Eigen::Vector3d stride;
    std::vector<double> poses, freeLegs;
    const auto world = footPointsOverCycle(b, &stride, &poses, &freeLegs);
    detail::FootSamples samples(M, true);
    std::array<int, 2> anklePoint{{-1, -1}};  // the ankle joint among the foot's points
    for (int side = 0; side < 2; ++side)
        for (std::size_t p = 0; p < m.ground.feet[side].size(); ++p)
            if (m.ground.feet[side][p].joint == legs_[side].ankle && m.ground.feet[side][p].endSite < 0)
                anklePoint[side] = static_cast<int>(p);
    for (int i = 0; i < M; ++i)
        for (int side = 0; side < 2; ++side) {
            double lowest = 1e300, lowestToe = 1e300;
            std::size_t pivot = 0;  // the foot's lowest point (the first of equal heights)
            samples.toe[i][side] = Eigen::Vector3d::Zero();
            for (std::size_t p = 0; p < world[i][side].size(); ++p) {
                const double height = world[i][side][p][up] - m.ground.feet[side][p].plantedHeight;
                if (height < lowest) {
                    lowest = height;
                    pivot = p;
                }
                if (anklePoint[side] >= 0 && static_cast<int>(p) != anklePoint[side] && height < lowestToe) {
                    lowestToe = height;
                    samples.toe[i][side] = world[i][side][p] - world[i][side][anklePoint[side]];
                }
            }
            samples.clearance[i][side] = lowest;
            samples.from[i][side] = world[i][side][pivot];
            samples.to[i][side] = world[i + 1][side][pivot];
            // A foot without toes among its points is never turned (its toes as low as its pivot).
            samples.toeClearance[i][side] = lowestToe < 1e300 ? lowestToe : lowest;
        }
    stride[up] = 0;
    b.footLock =
        detail::footLockTable(samples, up, kContactBand * m.ground.legLength,
                              kPlantedSpeed * std::max(stride.norm(), 1e-12) / M, kSwingClearance * m.ground.legLength);
    applyLockEffect(b, &poses, &freeLegs);
}

Eigen::MatrixXd Synthesizer::lockEffect(const BlendedStyle& style) const {
    return style.lockEffect.rows() > 0 ? style.lockEffect : Eigen::MatrixXd(0, lockChannels_.size());
}

void Synthesizer::applyLockEffect(BlendedStyle& b, std::vector<double>* poses,
                                  const std::vector<double>* freeLegs) const {
    if (b.footLock.rows() == 0 && b.footFlat.rows() == 0) return;
    const int M = kGroundSamples, C = static_cast<int>(lockChannels_.size()), channelCount = model_.channelCount();
    std::vector<double> sampled, free;
    if (!poses) {  // the flat stance foot without the lock: sample the poses here
        sampled.resize(static_cast<std::size_t>(M) * channelCount);
        free.resize(static_cast<std::size_t>(M) * C);
        for (int i = 0; i < M; ++i)
            pose(b, static_cast<double>(i) / M, sampled.data() + i * channelCount, free.data() + i * C);
        poses = &sampled;
        freeLegs = &free;
    }
    Eigen::MatrixXd effect(M, C);
    for (int i = 0; i < M; ++i) {
        double* channels = poses->data() + static_cast<std::size_t>(i) * channelCount;
        // The pose at i / M: the table's row i exactly (M is a power of 2).
        if (b.footLock.rows() > 0) lockFeet(b, static_cast<double>(i) / M, channels);
        for (int c = 0; c < C; ++c)
            effect(i, c) = std::remainder(channels[lockChannels_[c]] - (*freeLegs)[i * C + c], 360.0);
    }
    b.lockEffect = std::move(effect);
    b.footLock.resize(0, 6);
    b.footFlat.resize(0, 2);
}

void Synthesizer::shareLock(const Eigen::VectorXd& e, const Eigen::MatrixXd& effect) {
    if (e.size() != model_.styleCount() || !e.allFinite())
        throw std::invalid_argument("shareLock: " + std::to_string(e.size()) + " style values, the model has " +
                                    std::to_string(model_.styleCount()) + " styles");
    if (effect.cols() != static_cast<Eigen::Index>(lockChannels_.size()) || effect.rows() < 4 || !effect.allFinite())
        throw std::invalid_argument("shareLock: a lock effect of " + std::to_string(effect.rows()) + " x " +
                                    std::to_string(effect.cols()) + " values, expected 4 or more samples x " +
                                    std::to_string(lockChannels_.size()) + " leg channels");
    sharedStyle_ = e;
    sharedEffect_ = effect;
}

std::vector<std::array<std::vector<Eigen::Vector3d>, 2>> Synthesizer::footPointsOverCycle(
    const BlendedStyle& style, Eigen::Vector3d* carrierTravel, std::vector<double>* poses,
    std::vector<double>* freeLegs) const {
    const SynthesisModel& m = model_;
    const int M = kGroundSamples, joints = static_cast<int>(m.skeleton.joints.size());
    std::vector<double> channels(m.channelCount());
    std::vector<Eigen::Quaterniond> rotations(joints);
    std::vector<Eigen::Vector3d> positions(joints);
    std::vector<std::array<std::vector<Eigen::Vector3d>, 2>> world(M + 1);
    const std::size_t C = lockChannels_.size();
    std::vector<double> legs(C);
    if (poses) poses->reserve(static_cast<std::size_t>(M) * channels.size());
    if (freeLegs) freeLegs->reserve(static_cast<std::size_t>(M) * C);
    for (int i = 0; i <= M; ++i) {
        pose(style, static_cast<double>(i) / M, channels.data(), legs.data());
        if (poses && i < M) poses->insert(poses->end(), channels.begin(), channels.end());
        if (freeLegs && i < M) freeLegs->insert(freeLegs->end(), legs.begin(), legs.end());
        forwardKinematics(channels.data(), rotations, &positions, 0);
        if (carrierTravel && i == 0) *carrierTravel = -positions[m.translationJoint];
        if (carrierTravel && i == M) *carrierTravel += positions[m.translationJoint];
        for (int side = 0; side < 2; ++side)
            for (const FootPoint& point : m.ground.feet[side]) {
                Eigen::Vector3d at = positions[point.joint];
                if (point.endSite >= 0) at += rotations[point.joint] * m.skeleton.endSites[point.endSite].offset;
                world[i][side].push_back(at);
            }
    }
    return world;
}

void detail::periodicCatmullRom(const Eigen::MatrixXd& table, double phase, double* out) {
    const int M = static_cast<int>(table.rows());
    const double x = phase * M;
    const int i = std::min(static_cast<int>(x), M - 1);
    const double t = x - i;
    const int i0 = (i + M - 1) % M, i2 = (i + 1) % M, i3 = (i + 2) % M;
    const double w0 = t * ((2 - t) * t - 1) / 2, w1 = (t * t * (3 * t - 5) + 2) / 2, w2 = t * ((4 - 3 * t) * t + 1) / 2,
                 w3 = (t - 1) * t * t / 2;
    for (int c = 0; c < table.cols(); ++c)
        out[c] = w0 * table(i0, c) + w1 * table(i, c) + w2 * table(i2, c) + w3 * table(i3, c);
}

}  // namespace anechoic
