#include "reconstruction_motion.hpp"

#include "anatomy.hpp"
#include "diagnostics.hpp"
#include "flexion_setting.hpp"
#include "fourier.hpp"
#include "portable_math.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

namespace anechoic {
namespace {

using portable::kPi;

// The trigonometric interpolant of one period of N samples (exact at the samples; the Nyquist
// bin of an even N enters once, as a cosine, so the interpolant stays real).
class PeriodicInterpolant {
public:
    explicit PeriodicInterpolant(const std::vector<double>& samples)
        : n_(static_cast<int>(samples.size())), spectrum_(realFft(samples)) {}
    double operator()(double phase) const {
        double sum = spectrum_[0].real();
        const int top = (n_ - 1) / 2;
        for (int k = 1; k <= top; ++k) sum += 2.0 * (spectrum_[k] * std::polar(1.0, 2.0 * kPi * k * phase)).real();
        if (n_ % 2 == 0) sum += spectrum_[n_ / 2].real() * std::cos(kPi * n_ * phase);
        return sum / n_;
    }

private:
    int n_;
    Spectrum spectrum_;
};

// The kept cycle whose middle is nearest the clip's middle (the dataset's "middle" rule).
int middleCycle(const GaitAnalysis& gait, int frameCount) {
    const std::vector<int> kept = gait.keptCycleIndices();
    const double middle = 0.5 * (frameCount - 1);
    const auto distance = [&](int c) {
        return std::abs(0.5 * (gait.cycles[c].startFrame + gait.cycles[c].endFrame) - middle);
    };
    return *std::min_element(kept.begin(), kept.end(), [&](int a, int b) { return distance(a) < distance(b); });
}

void checkReconstructions(const std::vector<Eigen::MatrixXd>& reconstructions, int dofCount, int samples) {
    for (std::size_t i = 0; i < reconstructions.size(); ++i)
        if (reconstructions[i].rows() != dofCount || reconstructions[i].cols() != samples ||
            !reconstructions[i].allFinite())
            throw std::invalid_argument("reconstruction " + std::to_string(i) + ": expected " +
                                        std::to_string(dofCount) + " x " + std::to_string(samples) +
                                        " finite values, got " + std::to_string(reconstructions[i].rows()) + " x " +
                                        std::to_string(reconstructions[i].cols()));
}

// Frame i of the cycle in the clip (a looping clip's frames run past its end).
struct CycleFrames {
    const GaitCycle& cycle;
    int loop = 0;
    int frameCount = 0;
    int frames() const { return cycle.endFrame - cycle.startFrame; }
    int source(int i) const {
        int frame = cycle.startFrame + i;
        if (loop > 0) frame %= loop;
        return std::min(frame, frameCount - 1);
    }
};

// The DoFs the walk sets (out.applied; a note for each other one), parents first so a DoF set
// earlier is never moved by a later one.
std::vector<int> flexionsToSet(const Motion& motion, const DatasetOptions& options, const AnatomicalFrames& frames,
                               CycleReconstruction& out) {
    const int dofCount = static_cast<int>(options.dofs.size());
    std::vector<int> setOrder;
    out.applied.assign(dofCount, false);
    for (int d = 0; d < dofCount; ++d) {
        const DegreeOfFreedom& dof = options.dofs[d];
        const AngleJointFrames& f = frames.joints[static_cast<int>(dof.joint)];
        EulerOrder order;
        std::array<int, 3> columns;
        if (dof.component != AngleComponent::Flexion)
            out.notes.push_back(dof.name() + ": only flexions are set on the walk; it keeps its measured value");
        else if (!f.available || !isStrictAncestor(motion.joints, f.parentJoint, f.childJoint))
            out.notes.push_back(
                dof.name() + ": its segments are not carried by a joint and its ancestor; it keeps its measured value");
        else if (!eulerChannels(motion.joints[f.childJoint], order, columns))
            out.notes.push_back(dof.name() + ": joint '" + motion.joints[f.childJoint].name +
                                "' has not three distinct rotation channels; it keeps its measured value");
        else {
            out.applied[d] = true;
            setOrder.push_back(d);
        }
    }
    std::stable_sort(setOrder.begin(), setOrder.end(), [&](int a, int b) {
        return frames.joints[static_cast<int>(options.dofs[a].joint)].childJoint <
               frames.joints[static_cast<int>(options.dofs[b].joint)].childJoint;
    });
    return setOrder;
}

// The original cycle with each DoF of setOrder set to its measured flexion + (X^ - X)(phase).
Motion reconstructedWalk(const CycleReconstruction& out, const Eigen::MatrixXd& reconstruction,
                         const DatasetOptions& options, const CycleFrames& cut, const AnatomicalFrames& frames,
                         const JointAngles& angles, const std::vector<int>& setOrder) {
    std::vector<PeriodicInterpolant> difference;
    for (int d = 0; d < static_cast<int>(options.dofs.size()); ++d) {
        std::vector<double> row(options.samples);
        for (int k = 0; k < options.samples; ++k) row[k] = reconstruction(d, k) - out.measured(d, k);
        difference.emplace_back(row);
    }
    std::vector<Eigen::Quaterniond> locals, rotations;
    Motion walk = out.original;
    const int m = cut.frames();
    for (int i = 0; i < m; ++i) {
        double* channels = walk.frame(i);
        jointRotations(walk.joints, channels, locals, rotations);
        // The samples start at a right-foot contact; frame i of a left-foot cycle is alignPhase later.
        double phase = static_cast<double>(i) / m - cut.cycle.alignPhase;
        if (phase < 0) phase += 1;
        for (int d : setOrder) {
            const DegreeOfFreedom& dof = options.dofs[d];
            const double target = angles.at(cut.source(i), dof.joint, AngleComponent::Flexion) + difference[d](phase);
            setFlexion(walk.joints, dof.joint, frames.joints[static_cast<int>(dof.joint)], target, channels, locals,
                       rotations);
        }
    }
    return walk;
}

}  // namespace

CycleReconstruction reconstructCycle(const TrialInput& trial, const DatasetOptions& options, int sampleOfTrial,
                                     const std::vector<Eigen::MatrixXd>& reconstructions) {
    if (!trial.motion) throw std::invalid_argument("reconstruction: trial '" + trial.name + "' has no motion");
    if (options.selection == CycleSelection::WholeClip)
        throw std::invalid_argument("reconstruction: the analysis was run on whole clips; a walk needs gait cycles");
    const Motion& motion = *trial.motion;
    TrialSummary summary;
    summary.name = trial.name;
    const JointRoles roles = trial.roles ? *trial.roles : findJointRoles(motion);
    std::vector<int> cycleOfSample;
    std::vector<Eigen::MatrixXd> samples;
    try {
        samples = normalisedSamples(motion, roles, options, summary, &cycleOfSample);
    } catch (const InputError& error) {
        summary.reason = error.diagnostic().message;
    }
    if (!summary.usable)
        throw std::invalid_argument("reconstruction: trial '" + trial.name + "' is not usable: " + summary.reason);
    const int sampleCount = static_cast<int>(samples.size());
    if (sampleOfTrial < 0 || sampleOfTrial >= sampleCount)
        throw std::invalid_argument("reconstruction: sample " + std::to_string(sampleOfTrial) + " of trial '" +
                                    trial.name + "' is outside 0.." + std::to_string(sampleCount - 1));
    checkReconstructions(reconstructions, static_cast<int>(options.dofs.size()), options.samples);

    CycleReconstruction out;
    out.measured = samples[sampleOfTrial];
    out.cycle = cycleOfSample[sampleOfTrial];
    if (out.cycle < 0) {
        out.cycle = middleCycle(summary.gait, motion.frameCount);
        out.notes.push_back(
            "the analysis used the mean cycle: the walk shown is the cycle nearest the clip's middle, with the mean "
            "cycle's reconstruction error");
    }
    const GaitCycle& cycle = summary.gait.cycles[out.cycle];
    out.startFrame = cycle.startFrame;
    out.endFrame = cycle.endFrame;
    out.positionsReplaceOffsets = summary.positionsReplaceOffsets;
    const CycleFrames cut{cycle, summary.gait.loopPeriod, motion.frameCount};
    const int m = cut.frames();

    out.original.joints = motion.joints;
    out.original.endSites = motion.endSites;
    out.original.channelCount = motion.channelCount;
    out.original.frameTime = motion.frameTime;
    out.original.frameCount = m;
    out.original.frames.resize(static_cast<std::size_t>(m) * motion.channelCount);
    for (int i = 0; i < m; ++i) std::copy_n(motion.frame(cut.source(i)), motion.channelCount, out.original.frame(i));

    // The flexions as the dataset measured them, in the trial's own segment frames.
    const SkeletonTrack track = sampleSkeleton(
        motion, summary.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    const AnatomicalFrames segments = anatomicalFrames(motion, track, roles, trial.name);
    const JointAngles angles = computeJointAngles(motion, track, roles, trial.name);
    const std::vector<int> setOrder = flexionsToSet(motion, options, segments, out);
    for (const Eigen::MatrixXd& reconstruction : reconstructions)
        out.reconstructions.push_back(reconstructedWalk(out, reconstruction, options, cut, segments, angles, setOrder));
    return out;
}

}  // namespace anechoic
