// The full-body anechoic model of synthesis (issue #15, item 2; detail/full_body.hpp) on a small
// demo corpus (2 actors x 5 styles x 1 take): it models three rotation-vector components of every
// joint that moves, fits them well, each one-hot style's rotations follow that style's recorded
// mean cycles, and the model file keeps its summary and gives identical poses.
#include "analysis.hpp"
#include "euler.hpp"
#include "flexion_setting.hpp"
#include "model_file.hpp"
#include "synthesis.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace anechoic;

namespace {

const anechoic::testing::ParsedTrials& corpus() {
    static const anechoic::testing::ParsedTrials c = anechoic::testing::demoTrials(2, 1);
    return c;
}

const AnalysisResult& analysis() {
    static const AnalysisResult r = analyse(corpus().inputs, anechoic::testing::quickAnalysisOptions());
    return r;
}

const SynthesisModel& model(bool fullBody) {
    static const SynthesisModel withModel = [] {
        SynthesisOptions o;
        o.fullBody = true;
        return buildSynthesisModel(analysis(), corpus().inputs, o);
    }();
    static const SynthesisModel meanCycles = buildSynthesisModel(analysis(), corpus().inputs);
    return fullBody ? withModel : meanCycles;
}

// A style's rotation of joint j at phase k / N from its channel cycles.
Eigen::Quaterniond rotationOf(const SynthesisModel& m, int style, int joint, double phase) {
    EulerOrder order;
    std::array<int, 3> columns;
    eulerChannels(m.skeleton.joints[joint], order, columns);
    Eigen::Vector3d angles;
    const int K = m.harmonics;
    for (int a = 0; a < 3; ++a) {
        const Eigen::MatrixXcd& c = m.perStyle[style].channelCycles;
        std::complex<double> sum = 0;
        for (int h = 1; h <= K; ++h) sum += c(columns[a], h) * std::polar(1.0, 2.0 * M_PI * h * phase);
        angles[a] = c(columns[a], 0).real() + 2.0 * sum.real();
    }
    return eulerToQuaternion(order, angles);
}

}  // namespace

TEST(FullBody, ModelsEveryMovingJointsRotationAndFitsIt) {
    const SynthesisModel& m = model(true);
    ASSERT_TRUE(m.fullBody.fitted);
    EXPECT_FALSE(model(false).fullBody.fitted);
    int moving = 0;
    for (const Joint& joint : m.skeleton.joints) {
        EulerOrder order;
        std::array<int, 3> columns;
        moving += eulerChannels(joint, order, columns);
    }
    // The demo skeleton: every joint has three rotation channels, and every one moves.
    EXPECT_EQ(static_cast<int>(m.fullBody.dofs.size()), 3 * moving);
    EXPECT_EQ(m.fullBody.dofs.size(), m.fullBody.vafPerDof.size());
    EXPECT_EQ(m.fullBody.dofs[0], m.skeleton.joints[0].name + ".rx");
    EXPECT_EQ(m.fullBody.samples, analysis().dataset.sampleCount());
    EXPECT_EQ(m.fullBody.sources, 3);
    EXPECT_GT(m.fullBody.vaf, 0.95);
    for (std::size_t d = 0; d < m.fullBody.dofs.size(); ++d) {
        EXPECT_TRUE(std::isfinite(m.fullBody.vafPerDof[d])) << m.fullBody.dofs[d];
        EXPECT_LE(m.fullBody.vafPerDof[d], 1.0) << m.fullBody.dofs[d];
    }
}

TEST(FullBody, OneHotRotationsFollowTheStylesMeanCycles) {
    const SynthesisModel& full = model(true);
    const SynthesisModel& mean = model(false);
    // Per style, a VAF of the rotations: 1 - sum of squared angles between the model's and the
    // recorded mean cycle's rotation of every joint over 50 phases / sum of squared angles of the
    // mean cycle's rotations from their own (chordal) average.
    for (int s = 0; s <= full.styleCount(); ++s) {
        double error = 0, motion = 0;
        for (std::size_t j = 0; j < full.skeleton.joints.size(); ++j) {
            std::vector<Eigen::Quaterniond> recorded;
            Eigen::Vector4d sum = Eigen::Vector4d::Zero();
            for (int k = 0; k < 50; ++k) {
                recorded.push_back(rotationOf(mean, s, static_cast<int>(j), k / 50.0));
                const Eigen::Vector4d q = recorded.back().coeffs();
                sum += q.dot(recorded[0].coeffs()) < 0 ? Eigen::Vector4d(-q) : q;
            }
            Eigen::Quaterniond average;
            average.coeffs() = sum.normalized();
            for (int k = 0; k < 50; ++k) {
                error += std::pow(rotationOf(full, s, static_cast<int>(j), k / 50.0).angularDistance(recorded[k]), 2);
                motion += std::pow(recorded[k].angularDistance(average), 2);
            }
        }
        std::cout << "[ full body ] " << (s == 0 ? full.neutral : full.styles[s - 1])
                  << ": rotation VAF against the mean cycles " << 1.0 - error / motion << "\n";
        EXPECT_GT(1.0 - error / motion, 0.96)  // 0.967-0.985 (0.958-0.980 with a_0 + C e_style)
            << (s == 0 ? full.neutral : full.styles[s - 1]) << ": " << 1.0 - error / motion;
    }
}

TEST(FullBody, ModelFileKeepsTheSummaryAndThePoses) {
    const SynthesisModel& m = model(true);
    const SynthesisModel back = synthesisModelFromJson(synthesisModelToJson(m));
    ASSERT_TRUE(back.fullBody.fitted);
    EXPECT_EQ(back.fullBody.dofs, m.fullBody.dofs);
    EXPECT_EQ(back.fullBody.vafPerDof, m.fullBody.vafPerDof);
    EXPECT_EQ(back.fullBody.vaf, m.fullBody.vaf);
    EXPECT_EQ(back.fullBody.samples, m.fullBody.samples);
    const Synthesizer a(m), b(back);
    Eigen::VectorXd e = Eigen::VectorXd::Zero(m.styleCount());
    e[0] = 0.5;
    e[1] = 0.5;
    std::vector<double> pa(m.channelCount()), pb(m.channelCount());
    a.pose(a.blend(e), 1.3, pa.data());
    b.pose(b.blend(e), 1.3, pb.data());
    EXPECT_EQ(pa, pb);
    // A file without it loads as a mean-cycle model.
    EXPECT_FALSE(synthesisModelFromJson(synthesisModelToJson(model(false))).fullBody.fitted);
}
