// Reconstructed walks of the compare view (reconstruction_motion.hpp) on demo-corpus trials:
// X^ = X gives the original cycle back; a known X^ is what the walk's flexions measure; only the
// modelled rotation channels change; bad requests are refused with the reason.
#include "bvh.hpp"
#include "demo_corpus.hpp"
#include "portable_math.hpp"
#include "reconstruction_motion.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>

using namespace anechoic;

namespace {

using portable::kPi;
using portable::wrap180;

const anechoic::testing::ParsedTrials& trials() {
    static const anechoic::testing::ParsedTrials t = anechoic::testing::demoTrials(1, 1);
    return t;
}

// Flexion of every DoF in every frame of `motion`, measured in the frames of the trial the walk was cut from.
Eigen::MatrixXd flexions(const Motion& motion, const Motion& source, const DatasetOptions& options) {
    const SkeletonTrack sourceTrack = sampleSkeleton(source, options.positionChannels);
    const AnatomicalFrames frames = anatomicalFrames(source, sourceTrack, findJointRoles(source));
    const SkeletonTrack track = sampleSkeleton(
        motion, sourceTrack.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    Eigen::MatrixXd out(options.dofs.size(), motion.frameCount);
    for (std::size_t d = 0; d < options.dofs.size(); ++d) {
        const AngleJoint joint = options.dofs[d].joint;
        const AngleJointFrames& f = frames.joints[static_cast<int>(joint)];
        for (int i = 0; i < motion.frameCount; ++i)
            out(d, i) =
                anglesBetweenFrames(joint, track.rotation(i, f.parentJoint).toRotationMatrix() * f.parentLocal,
                                    track.rotation(i, f.childJoint).toRotationMatrix() * f.childLocal, f.side)[0];
    }
    return out;
}

}  // namespace

TEST(ReconstructionMotion, IdentityReconstructionGivesTheOriginalCycle) {
    const DatasetOptions options;
    const TrialInput& trial = trials().inputs[2];
    const Eigen::MatrixXd X = reconstructCycle(trial, options, 0, {}).measured;
    const CycleReconstruction r = reconstructCycle(trial, options, 0, {X});
    ASSERT_EQ(r.reconstructions.size(), 1u);
    EXPECT_EQ(r.original.frameCount, r.endFrame - r.startFrame);
    EXPECT_GT(r.original.frameCount, 10);
    for (bool applied : r.applied) EXPECT_TRUE(applied);
    const Motion& walk = r.reconstructions[0];
    ASSERT_EQ(walk.frames.size(), r.original.frames.size());
    for (std::size_t i = 0; i < walk.frames.size(); ++i)
        ASSERT_NEAR(walk.frames[i], r.original.frames[i], 1e-6) << "value " << i;
    // The cycle is the trial's own frames, and its flexions are the ones the dataset measured.
    for (int i = 0; i < r.original.frameCount; ++i)
        for (int c = 0; c < walk.channelCount; ++c)
            ASSERT_EQ(r.original.frame(i)[c], trial.motion->frame(r.startFrame + i)[c]);
    const Eigen::MatrixXd measured = flexions(walk, *trial.motion, options),
                          original = flexions(r.original, *trial.motion, options);
    EXPECT_LT((measured - original).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ReconstructionMotion, WalkMeasuresTheReconstructedRows) {
    const DatasetOptions options;
    const TrialInput& trial = trials().inputs[1];
    const Eigen::MatrixXd X = reconstructCycle(trial, options, 0, {}).measured;
    // A known X^: X plus a different band-limited change for every DoF (up to 15 degrees).
    Eigen::MatrixXd Xhat = X;
    const int N = options.samples;
    for (int d = 0; d < Xhat.rows(); ++d)
        for (int k = 0; k < N; ++k)
            Xhat(d, k) +=
                (3.0 + d) * std::sin(2 * kPi * ((d % 3 + 1) * k / static_cast<double>(N) + 0.1 * d)) + 2.0 - 0.5 * d;
    const CycleReconstruction r = reconstructCycle(trial, options, 0, {Xhat});
    const Motion& walk = r.reconstructions[0];
    const int m = walk.frameCount;
    const Eigen::MatrixXd measured = flexions(walk, *trial.motion, options),
                          original = flexions(r.original, *trial.motion, options);
    double largestChange = 0;
    for (int d = 0; d < Xhat.rows(); ++d)
        for (int i = 0; i < m; ++i) {
            const double phase = static_cast<double>(i) / m;
            const double expected = (3.0 + d) * std::sin(2 * kPi * ((d % 3 + 1) * phase + 0.1 * d)) + 2.0 - 0.5 * d;
            ASSERT_NEAR(wrap180(measured(d, i) - original(d, i)), expected, 1e-6)
                << options.dofs[d].name() << " frame " << i;
            largestChange = std::max(largestChange, std::abs(expected));
        }
    EXPECT_GT(largestChange, 10.0);
    // Only the rotation channels of the joints carrying the modelled segments change.
    for (const Joint& joint : walk.joints)
        for (std::size_t c = 0; c < joint.channels.size(); ++c)
            if (!isRotation(joint.channels[c])) {
                for (int i = 0; i < m; ++i)
                    ASSERT_EQ(walk.frame(i)[joint.firstChannel + c], r.original.frame(i)[joint.firstChannel + c])
                        << joint.name;
            }
}

TEST(ReconstructionMotion, EveryCycleSelectionPicksTheSamplesCycle) {
    DatasetOptions options;
    options.selection = CycleSelection::Every;
    const TrialInput& trial = trials().inputs[0];
    const CycleReconstruction first = reconstructCycle(trial, options, 0, {});
    const CycleReconstruction second = reconstructCycle(trial, options, 1, {});
    EXPECT_NE(first.cycle, second.cycle);
    EXPECT_EQ(first.endFrame, second.startFrame);  // consecutive kept cycles of a steady walk
    options.selection = CycleSelection::Mean;
    const CycleReconstruction mean = reconstructCycle(trial, options, 0, {});
    EXPECT_GE(mean.cycle, 0);
    ASSERT_FALSE(mean.notes.empty());
    EXPECT_NE(mean.notes[0].find("mean cycle"), std::string::npos);
}

TEST(ReconstructionMotion, RefusesBadRequestsWithTheReason) {
    DatasetOptions options;
    const TrialInput& trial = trials().inputs[0];
    const auto message = [&](const DatasetOptions& o, int sample, const std::vector<Eigen::MatrixXd>& x) {
        try {
            reconstructCycle(trial, o, sample, x);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message(options, 1, {}).find("outside 0..0"), std::string::npos);
    EXPECT_NE(message(options, 0, {Eigen::MatrixXd::Zero(3, 100)}).find("expected 10 x 100"), std::string::npos);
    Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(10, 100);
    nan(4, 7) = std::nan("");
    EXPECT_NE(message(options, 0, {nan}).find("finite"), std::string::npos);
    DatasetOptions whole = options;
    whole.selection = CycleSelection::WholeClip;
    EXPECT_NE(message(whole, 0, {}).find("whole clips"), std::string::npos);
    TrialInput empty;
    empty.name = "empty.bvh";
    EXPECT_THROW(reconstructCycle(empty, options, 0, {}), std::invalid_argument);
}
