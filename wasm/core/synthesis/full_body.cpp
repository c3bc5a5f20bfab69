// The full-body anechoic model (detail/full_body.hpp, issue #15 item 2): X from every joint's
// rotation vector relative to its mean pose, the anechoic fit, an emotion model on its weights,
// and each style's rotation cycles from the model.
#include "detail/full_body.hpp"

#include "euler.hpp"
#include "flexion_setting.hpp"
#include "fourier.hpp"
#include "portable_math.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <stdexcept>

namespace anechoic::detail {
namespace {

constexpr double kDegree = portable::kDegree;

struct ModelledJoint {
    int joint = -1;
    EulerOrder order{{0, 1, 2}};
    std::array<int, 3> columns{{-1, -1, -1}};
};

// Joints with three distinct rotation channels that move in some sample (a dummy root's constant
// channels are no DoF).
std::vector<ModelledJoint> modelledJoints(const Motion& skeleton, const std::vector<int>& used,
                                          const std::vector<Eigen::MatrixXd>& cycles) {
    std::vector<ModelledJoint> out;
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
        ModelledJoint m;
        m.joint = static_cast<int>(j);
        if (!eulerChannels(skeleton.joints[j], m.order, m.columns)) continue;
        bool moves = false;
        for (int s : used)
            for (int c : m.columns) moves = moves || (cycles[s].row(c).array() != cycles[used[0]](c, 0)).any();
        if (moves) out.push_back(m);
    }
    return out;
}

Eigen::Quaterniond rotationAt(const ModelledJoint& m, const Eigen::MatrixXd& cycle, int k) {
    return eulerToQuaternion(m.order,
                             Eigen::Vector3d(cycle(m.columns[0], k), cycle(m.columns[1], k), cycle(m.columns[2], k)));
}

// log(q), degrees: the rotation vector (the shorter way round).
Eigen::Vector3d logDegrees(Eigen::Quaterniond q) {
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    const double s = q.vec().norm();
    if (s < 1e-12) return 2.0 * q.vec() / kDegree;
    return q.vec() * (2.0 * std::atan2(s, q.w()) / s / kDegree);
}

Eigen::Quaterniond expDegrees(const Eigen::Vector3d& v) {
    const double angle = v.norm() * kDegree;
    if (angle < 1e-12) return Eigen::Quaterniond::Identity();
    return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v.normalized()));
}

// The chordal mean of every sample's rotations of joint m (signs aligned to the first).
Eigen::Quaterniond meanRotation(const ModelledJoint& m, const std::vector<int>& used,
                                const std::vector<Eigen::MatrixXd>& cycles) {
    Eigen::Vector4d sum = Eigen::Vector4d::Zero();
    Eigen::Vector4d first = Eigen::Vector4d::Zero();
    for (int s : used)
        for (Eigen::Index k = 0; k < cycles[s].cols(); ++k) {
            Eigen::Vector4d q = rotationAt(m, cycles[s], static_cast<int>(k)).coeffs();
            if (first.isZero()) first = q;
            if (q.dot(first) < 0) q = -q;
            sum += q;
        }
    Eigen::Quaterniond mean;
    mean.coeffs() = sum.normalized();
    return mean;
}

// Rows sample-major (row = sample * dofs + dof), the rotation vectors relative to the mean pose.
Eigen::MatrixXd fullBodyX(const std::vector<ModelledJoint>& joints, const std::vector<Eigen::Quaterniond>& means,
                          const std::vector<int>& used, const std::vector<Eigen::MatrixXd>& cycles, int N) {
    const int dofs = 3 * static_cast<int>(joints.size());
    Eigen::MatrixXd X(static_cast<Eigen::Index>(used.size()) * dofs, N);
    for (std::size_t u = 0; u < used.size(); ++u)
        for (std::size_t j = 0; j < joints.size(); ++j)
            for (int k = 0; k < N; ++k) {
                const Eigen::Vector3d v = logDegrees(means[j].conjugate() * rotationAt(joints[j], cycles[used[u]], k));
                for (int a = 0; a < 3; ++a) X(static_cast<Eigen::Index>(u) * dofs + 3 * j + a, k) = v[a];
            }
    return X;
}

// Each style's modelled trajectory (dofs x N): weights and delays fitted together to the style's
// mean reconstructed cycle, the style's DoF means. (The emotion model's a_0 + C e_style with those
// delays missed the mean cycle, as in the flexion model: build_model.cpp's styleDelays.)
Eigen::MatrixXd styleTrajectory(const SeparationResult& fit, const std::vector<int>& rows, int dofs, int N,
                                bool positive) {
    Eigen::MatrixXd meanCycle = Eigen::MatrixXd::Zero(dofs, N);
    Eigen::VectorXd means = Eigen::VectorXd::Zero(dofs);
    for (int r : rows) {
        meanCycle += fit.reconstruction.middleRows(static_cast<Eigen::Index>(r) * dofs, dofs);
        means += fit.rowMeans.segment(static_cast<Eigen::Index>(r) * dofs, dofs);
    }
    meanCycle /= static_cast<double>(rows.size());
    means /= static_cast<double>(rows.size());
    SeparationOptions rowFit;
    rowFit.positive = positive;
    const RowFit style = fitRowsToSources(meanCycle, fit.sources, rowFit);
    return reconstructRows(fit.sources, style.weights, style.delays, means, N);
}

// The trajectory as Euler angles in each modelled joint's channel order (nearest the style's mean
// cycle at each phase, so the branch is the data's), refitted to the model's harmonics.
void writeRotationCycles(StyleTables& tables, const std::vector<ModelledJoint>& joints,
                         const std::vector<Eigen::Quaterniond>& means, const Eigen::MatrixXd& trajectory,
                         int harmonics) {
    const int N = static_cast<int>(trajectory.cols());
    for (std::size_t j = 0; j < joints.size(); ++j) {
        std::array<std::vector<double>, 3> angles;
        for (auto& a : angles) a.resize(N);
        for (int k = 0; k < N; ++k) {
            Eigen::Vector3d near;
            const std::complex<double> z = std::polar(1.0, 2.0 * portable::kPi * k / N);
            for (int a = 0; a < 3; ++a) {
                std::complex<double> power = z, sum = 0;
                for (int h = 1; h <= harmonics; ++h, power *= z)
                    sum += tables.channelCycles(joints[j].columns[a], h) * power;
                near[a] = tables.channelCycles(joints[j].columns[a], 0).real() + 2.0 * sum.real();
            }
            const Eigen::Quaterniond q = means[j] * expDegrees(trajectory.block<3, 1>(3 * j, k));
            const Eigen::Vector3d e = quaternionToEuler(q.normalized(), joints[j].order, near);
            for (int a = 0; a < 3; ++a) angles[a][k] = e[a];
        }
        for (int a = 0; a < 3; ++a) {
            const Spectrum spectrum = realFft(angles[a]);
            for (int h = 0; h <= harmonics; ++h)
                tables.channelCycles(joints[j].columns[a], h) = spectrum[h] / double(N);
            tables.channelCycles(joints[j].columns[a], 0) = tables.channelCycles(joints[j].columns[a], 0).real();
        }
    }
}

}  // namespace

void fitFullBody(SynthesisModel& model, const FullBodyInputs& in, const SynthesisOptions& options) {
    std::vector<int> used;
    for (std::size_t s = 0; s < in.sampleCycles.size(); ++s)
        if (in.sampleCycles[s].size() > 0) used.push_back(static_cast<int>(s));
    const std::vector<ModelledJoint> joints = modelledJoints(model.skeleton, used, in.sampleCycles);
    if (joints.empty() || used.empty()) {
        model.notes.push_back(
            "full-body model: no joint with three rotation channels or no sample; rotations "
            "follow the mean cycles");
        return;
    }
    const int N = static_cast<int>(in.sampleCycles[used[0]].cols()), dofs = 3 * static_cast<int>(joints.size());
    std::vector<Eigen::Quaterniond> means;
    for (const ModelledJoint& m : joints) means.push_back(meanRotation(m, used, in.sampleCycles));
    const Eigen::MatrixXd X = fullBodyX(joints, means, used, in.sampleCycles, N);

    SeparationOptions fitOptions;
    fitOptions.sources = in.sources;
    fitOptions.positive = in.positive;
    fitOptions.restarts = options.fullBodyRestarts;
    fitOptions.maxIterations = options.fullBodyIterations;
    fitOptions.seed = options.fullBodySeed;
    fitOptions.threads = options.fullBodyThreads;
    const SeparationResult fit = separate(X, fitOptions);

    FullBodySummary& summary = model.fullBody;
    summary = FullBodySummary{};
    summary.sources = fit.sources.count();
    summary.samples = static_cast<int>(used.size());
    std::vector<int> dofLabel(X.rows());
    for (Eigen::Index r = 0; r < X.rows(); ++r) dofLabel[r] = static_cast<int>(r % dofs);
    summary.vafPerDof = vafByLabel(X, fit.reconstruction, dofLabel);
    summary.vaf = fit.vaf;
    for (const ModelledJoint& m : joints)
        for (const char* axis : {".rx", ".ry", ".rz"})
            summary.dofs.push_back(model.skeleton.joints[m.joint].name + axis);

    EmotionTrials trials;
    trials.dofs = dofs;
    trials.sources = summary.sources;
    trials.neutral = in.labels.neutral;
    trials.weights.resize(static_cast<Eigen::Index>(used.size()), dofs * summary.sources);
    for (std::size_t u = 0; u < used.size(); ++u) {
        for (int d = 0; d < dofs; ++d)
            for (int j = 0; j < summary.sources; ++j)
                trials.weights(u, d * summary.sources + j) = fit.weights(u * dofs + d, j);
        trials.styles.push_back(in.labels.styles[used[u]]);
        if (!in.labels.actors.empty()) trials.actors.push_back(in.labels.actors[used[u]]);
        if (!in.labels.folds.empty()) trials.folds.push_back(in.labels.folds[used[u]]);
    }
    EmotionModelOptions emotionOptions;
    emotionOptions.actorOffsets = in.actorOffsets;
    const EmotionModel emotion = fitEmotionModel(trials, emotionOptions).model;
    summary.gamma = emotion.gamma;

    for (int s = 0; s <= model.styleCount(); ++s) {
        const std::string& name = s == 0 ? model.neutral : model.styles[s - 1];
        std::vector<int> rows;
        for (std::size_t u = 0; u < used.size(); ++u)
            if (trials.styles[u] == name) rows.push_back(static_cast<int>(u));
        if (rows.empty() || (s > 0 && emotion.styleIndex(name) < 0))
            throw std::invalid_argument("full-body model: style '" + name + "' has no sample");
        const Eigen::MatrixXd trajectory = styleTrajectory(fit, rows, dofs, N, in.positive);
        writeRotationCycles(model.perStyle[s], joints, means, trajectory, model.harmonics);
    }
    summary.fitted = true;
}

}  // namespace anechoic::detail
