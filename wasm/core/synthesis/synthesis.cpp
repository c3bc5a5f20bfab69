#include "synthesis.hpp"

#include "bvh.hpp"
#include "detail/foot_lock.hpp"
#include "detail/rotation_blend.hpp"
#include "euler.hpp"
#include "flexion_setting.hpp"
#include "fourier.hpp"
#include "time_normalise.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace anechoic {
namespace {

using cd = std::complex<double>;
constexpr double kPi = 3.14159265358979323846;
// Exported walks are refused beyond this many frames (a typo in --cycles must not hang the tool).
constexpr double kMaxExportFrames = 1e6;

double wrap180(double degrees) { return degrees - 360.0 * std::round(degrees / 360.0); }
double wrapHalfPeriod(double samples, double period) { return samples - period * std::round(samples / period); }

// Re c_0 + 2 Re sum_{k=1}^{K} c_k z^k, with powers[k] = z^k.
double seriesValue(const cd* coefficients, int harmonics, const cd* powers) {
    double sum = 0;
    for (int k = 1; k <= harmonics; ++k) sum += (coefficients[k] * powers[k]).real();
    return coefficients[0].real() + 2.0 * sum;
}

bool sameLayout(const Motion& a, const Motion& b) {
    if (a.joints.size() != b.joints.size() || a.channelCount != b.channelCount) return false;
    for (std::size_t j = 0; j < a.joints.size(); ++j)
        if (a.joints[j].name != b.joints[j].name || a.joints[j].parent != b.joints[j].parent ||
            a.joints[j].channels != b.joints[j].channels)
            return false;
    return true;
}

// Same joints and channels, and end sites on the same joints.
bool sameSkeletonLayout(const Motion& a, const Motion& b) {
    if (!sameLayout(a, b) || a.endSites.size() != b.endSites.size()) return false;
    for (std::size_t e = 0; e < a.endSites.size(); ++e)
        if (a.endSites[e].parent != b.endSites[e].parent) return false;
    return true;
}

// Hip -> knee -> ankle, both sides, mean over frames: the body size that root translations scale with.
double legLength(const Motion& motion, const JointRoles& roles, bool positionsReplaceOffsets) {
    const SkeletonTrack track = sampleSkeleton(
        motion, positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    double sum = 0;
    for (int f = 0; f < track.frameCount; ++f)
        for (int side = 0; side < 2; ++side) {
            const auto p = [&](BodyRole r) { return track.position(f, roles[roleAt(static_cast<int>(r) + side)]); };
            sum += (p(BodyRole::KneeL) - p(BodyRole::HipL)).norm() + (p(BodyRole::AnkleL) - p(BodyRole::KneeL)).norm();
        }
    return track.frameCount > 0 ? sum / (2.0 * track.frameCount) : 0.0;
}

// The joint whose position channels carry the body: the root, or the first joint below a chain
// of single-child joints whose channels never change (a dummy root such as Bandai's joint_Root).
int carrierJoint(const Motion& motion) {
    int j = 0;
    for (;;) {
        const Joint& joint = motion.joints[j];
        bool constant = true;
        for (std::size_t c = 0; c < joint.channels.size() && constant; ++c)
            for (int f = 1; f < motion.frameCount && constant; ++f)
                constant = motion.frame(f)[joint.firstChannel + c] == motion.frame(0)[joint.firstChannel + c];
        bool hasPositions = false;
        for (ChannelType channel : joint.channels) hasPositions = hasPositions || !isRotation(channel);
        if (!constant) return hasPositions ? j : 0;
        int child = -1, children = 0;
        for (std::size_t k = j + 1; k < motion.joints.size(); ++k)
            if (motion.joints[k].parent == j) {
                ++children;
                child = static_cast<int>(k);
            }
        if (children != 1) return 0;
        j = child;
    }
}

double percentile(std::vector<double> values, double q) {
    std::sort(values.begin(), values.end());
    return values[static_cast<std::size_t>(q * (values.size() - 1))];
}

// Each foot's ankle, toe and their end sites, with the height each had when planted.
GroundContact groundContactOf(const Motion& motion, const SkeletonTrack& track, const JointRoles& roles, int vertical,
                              double leg) {
    GroundContact ground;
    ground.verticalAxis = vertical;
    ground.legLength = leg;
    if (!(leg > 0) || track.frameCount == 0) return ground;
    for (int side = 0; side < 2; ++side) {
        const int ankle = roles[roleAt(static_cast<int>(BodyRole::AnkleL) + side)];
        const int toe = roles[roleAt(static_cast<int>(BodyRole::ToeL) + side)];
        if (ankle < 0) return ground;
        std::vector<int> joints{ankle};
        if (toe >= 0) joints.push_back(toe);
        for (int joint : joints) {
            std::vector<FootPoint> points{FootPoint{joint, -1, 0.0}};
            for (std::size_t e = 0; e < motion.endSites.size(); ++e)
                if (motion.endSites[e].parent == joint) points.push_back(FootPoint{joint, static_cast<int>(e), 0.0});
            for (FootPoint& point : points) {
                std::vector<double> heights(track.frameCount);
                for (int f = 0; f < track.frameCount; ++f) {
                    Eigen::Vector3d p = track.position(f, joint);
                    if (point.endSite >= 0) p += track.rotation(f, joint) * motion.endSites[point.endSite].offset;
                    heights[f] = p[vertical];
                }
                point.plantedHeight = percentile(heights, 0.05);
                ground.feet[side].push_back(point);
            }
        }
    }
    ground.available = true;
    return ground;
}

}  // namespace

SynthesisModel buildSynthesisModel(const AnalysisResult& analysis, const std::vector<TrialInput>& trials,
                                   const SynthesisOptions& options) {
    const Dataset& data = analysis.dataset;
    if (!analysis.emotionFitted)
        throw std::invalid_argument("synthesis needs a fitted emotion model" +
                                    (analysis.emotionReason.empty() ? std::string() : ": " + analysis.emotionReason));
    if (data.selection == CycleSelection::WholeClip)
        throw std::invalid_argument("synthesis needs gait cycles: the analysis was run on whole clips (not periodic)");
    if (trials.size() != data.trials.size())
        throw std::invalid_argument("synthesis: " + std::to_string(trials.size()) +
                                    " trials given, the analysis was run on " + std::to_string(data.trials.size()));
    if (options.harmonics < 1) throw std::invalid_argument("synthesis: harmonics must be >= 1");
    const EmotionModel& emotion = analysis.emotion.model;
    const SourceSignals& sources = analysis.separation.sources;
    const int dofCount = static_cast<int>(data.dofs.size());
    if (emotion.dofs != dofCount || emotion.sources != sources.count())
        throw std::invalid_argument("synthesis: the emotion model's shape does not match the dataset and sources");

    int ref = options.referenceTrial;
    if (ref < 0) {
        for (std::size_t t = 0; t < data.trials.size() && ref < 0; ++t)
            if (data.trials[t].usable && data.trials[t].label.style == emotion.neutral && trials[t].motion)
                ref = static_cast<int>(t);
        if (ref < 0)
            throw std::invalid_argument("synthesis: no usable neutral ('" + emotion.neutral +
                                        "') trial for the reference skeleton");
    } else if (ref >= static_cast<int>(trials.size())) {
        throw std::invalid_argument("synthesis: reference trial " + std::to_string(ref) + " is outside 0.." +
                                    std::to_string(trials.size() - 1));
    } else if (!data.trials[ref].usable || !trials[ref].motion) {
        throw std::invalid_argument("synthesis: reference trial '" + data.trials[ref].name +
                                    "' is not usable: " + data.trials[ref].reason);
    }
    const Motion& reference = *trials[ref].motion;
    const TrialSummary& refSummary = data.trials[ref];

    SynthesisModel model;
    model.skeleton.joints = reference.joints;
    model.skeleton.endSites = reference.endSites;
    model.skeleton.channelCount = reference.channelCount;
    model.skeleton.frameTime = reference.frameTime;
    model.referenceTrial = refSummary.name;
    model.positionsReplaceOffsets = refSummary.positionsReplaceOffsets;
    model.translationJoint = carrierJoint(reference);
    model.neutral = emotion.neutral;
    model.styles = emotion.styles;
    model.sources = sources;
    // The lasso's own (shrunk) a_0 and C: the features quote the relaxed refit, but a slider
    // walk extrapolates (style x2, blends), and the unshrunk effects of styles with few trials
    // then leave the range where the feet can stay planted (Bandai angry x2 in test_synthesis).
    const bool penalised = emotion.penalisedEffects.size() == emotion.styleEffects.size();
    model.neutralWeights = penalised ? emotion.penalisedNeutralWeights : emotion.neutralWeights;
    model.styleEffects = penalised ? emotion.penalisedEffects : emotion.styleEffects;
    model.samples = data.samples;
    model.cycleSelection = cycleSelectionName(data.selection);
    model.vaf = analysis.separation.vaf;

    const SkeletonTrack track = sampleSkeleton(
        reference, model.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
    const AnatomicalFrames frames = anatomicalFrames(reference, track, refSummary.roles, refSummary.name);
    for (const DegreeOfFreedom& dof : data.dofs) {
        SynthesisDof s;
        s.dof = dof;
        s.frames = frames.joints[static_cast<int>(dof.joint)];
        EulerOrder order;
        std::array<int, 3> columns;
        if (dof.component != AngleComponent::Flexion) {
            model.notes.push_back(dof.name() +
                                  ": only flexions are set by the model; this DoF follows the mean cycles");
        } else if (!s.frames.available) {
            model.notes.push_back(dof.name() +
                                  ": the reference skeleton has no segment frames for it; it follows the mean cycles");
        } else if (!isStrictAncestor(reference.joints, s.frames.parentJoint, s.frames.childJoint)) {
            model.notes.push_back(
                dof.name() +
                ": its child segment's joint is not below the parent segment's; it follows the mean cycles");
        } else if (!eulerChannels(reference.joints[s.frames.childJoint], order, columns)) {
            model.notes.push_back(dof.name() + ": joint '" + reference.joints[s.frames.childJoint].name +
                                  "' has not three distinct rotation channels; it follows the mean cycles");
        } else {
            s.applied = true;
        }
        model.dofs.push_back(s);
    }

    // Styles: neutral first, then the sliders.
    std::vector<std::string> styleList{emotion.neutral};
    styleList.insert(styleList.end(), emotion.styles.begin(), emotion.styles.end());
    const int styleCount = static_cast<int>(styleList.size());
    const auto styleOf = [&](const std::string& label) {
        for (int s = 0; s < styleCount; ++s)
            if (styleList[s] == label) return s;
        return -1;
    };

    // Per style: DoF means over the style's samples, and delays that reproduce the style's mean
    // reconstructed cycle. Circular means of the samples' delays would not: where a DoF's delays
    // scatter between samples (near-sinusoidal sources trade delay for weight), mean weights with
    // mean delays miss the mean trajectory, so the delays are fitted to it (step (b) alone).
    const EmotionTrials& samples = analysis.emotionTrials;
    const int features = emotion.features();
    const double period = sources.period;
    const int n = sources.count();
    SeparationOptions rowFit;
    rowFit.positive = (analysis.separation.weights.array() >= 0).all();
    for (int s = 0; s < styleCount; ++s) {
        Eigen::MatrixXd meanCycle = Eigen::MatrixXd::Zero(dofCount, analysis.separation.reconstruction.cols());
        Eigen::VectorXd means = Eigen::VectorXd::Zero(dofCount);
        int count = 0;
        for (int r = 0; r < static_cast<int>(samples.styles.size()); ++r) {
            if (styleOf(samples.styles[r]) != s) continue;
            ++count;
            for (int d = 0; d < dofCount; ++d) {
                meanCycle.row(d) += analysis.separation.reconstruction.row(data.row(r, d));
                means[d] += data.rowMeans[data.row(r, d)];
            }
        }
        if (count == 0) throw std::invalid_argument("synthesis: style '" + styleList[s] + "' has no samples");
        const RowFit fit = fitRowsToSources(meanCycle / count, sources, rowFit);
        Eigen::VectorXd delays(features);
        for (int d = 0; d < dofCount; ++d)
            for (int j = 0; j < n; ++j) delays[d * n + j] = fit.delays(d, j);
        // Stored relative to neutral along the shorter way round, so a linear blend moves on the circle.
        if (s > 0)
            for (int p = 0; p < features; ++p)
                delays[p] = model.styleDelays[0][p] + wrapHalfPeriod(delays[p] - model.styleDelays[0][p], period);
        model.styleDelays.push_back(delays);
        model.styleDofMeans.push_back(means / count);
    }

    // Mean cycles of every channel, per style, over trials with the reference's layout.
    const int N = data.samples;
    model.harmonics = std::min(options.harmonics, N / 2 - 1);
    int vertical = 0;
    frames.body.up.cwiseAbs().maxCoeff(&vertical);
    const int channels = reference.channelCount;
    std::vector<int> rootAxis(channels, -1);
    std::vector<bool> rotation(channels, false);
    for (std::size_t j = 0; j < reference.joints.size(); ++j) {
        const Joint& joint = reference.joints[j];
        for (std::size_t c = 0; c < joint.channels.size(); ++c) {
            const int column = joint.firstChannel + static_cast<int>(c);
            rotation[column] = isRotation(joint.channels[c]);
            if (static_cast<int>(j) == model.translationJoint && !rotation[column])
                rootAxis[column] = channelAxis(joint.channels[c]);
        }
    }

    std::vector<Eigen::MatrixXd> cycleSum(styleCount, Eigen::MatrixXd::Zero(channels, N));
    std::vector<Eigen::VectorXd> displacementSum(styleCount, Eigen::VectorXd::Zero(channels));
    std::vector<double> durationSum(styleCount, 0.0);
    std::vector<int> cycleCount(styleCount, 0);
    std::vector<double> branch(channels, 0.0);
    std::vector<bool> branchSet(channels, false);
    std::vector<int> order{ref};
    for (int t = 0; t < static_cast<int>(trials.size()); ++t)
        if (t != ref) order.push_back(t);
    int skippedLayout = 0;
    const double referenceLeg = legLength(reference, refSummary.roles, refSummary.positionsReplaceOffsets);
    model.ground = groundContactOf(reference, track, refSummary.roles, vertical, referenceLeg);
    // Mean skeleton: offsets averaged over the trials of the reference's layout; translations and
    // foot heights follow the mean body's leg length (legs measured the same way on each trial).
    double bodyLeg = referenceLeg;
    std::vector<bool> meanPosition(channels,
                                   false);  // non-root position channels that hold offsets (they replace them)
    if (options.meanSkeleton) {
        std::vector<Eigen::Vector3d> jointSum(reference.joints.size(), Eigen::Vector3d::Zero());
        std::vector<Eigen::Vector3d> siteSum(reference.endSites.size(), Eigen::Vector3d::Zero());
        double legSum = 0;
        int count = 0;
        for (int t = 0; t < static_cast<int>(trials.size()); ++t) {
            if (!data.trials[t].usable || !trials[t].motion || !sameSkeletonLayout(*trials[t].motion, reference))
                continue;
            const Motion& motion = *trials[t].motion;
            for (std::size_t j = 0; j < motion.joints.size(); ++j) jointSum[j] += motion.joints[j].offset;
            for (std::size_t e = 0; e < motion.endSites.size(); ++e) siteSum[e] += motion.endSites[e].offset;
            legSum += legLength(motion, data.trials[t].roles, data.trials[t].positionsReplaceOffsets);
            ++count;
        }
        for (std::size_t j = 0; j < reference.joints.size(); ++j) model.skeleton.joints[j].offset = jointSum[j] / count;
        for (std::size_t e = 0; e < reference.endSites.size(); ++e)
            model.skeleton.endSites[e].offset = siteSum[e] / count;
        model.skeletonTrials = count;
        bodyLeg = legSum / count;
        const double scale = referenceLeg > 0 ? bodyLeg / referenceLeg : 1.0;
        for (auto& foot : model.ground.feet)
            for (FootPoint& point : foot) point.plantedHeight *= scale;
        model.ground.legLength = bodyLeg;
        if (model.positionsReplaceOffsets)
            for (std::size_t j = 0; j < reference.joints.size(); ++j)
                if (static_cast<int>(j) != model.translationJoint && reference.joints[j].parent >= 0)
                    for (std::size_t c = 0; c < reference.joints[j].channels.size(); ++c)
                        if (!isRotation(reference.joints[j].channels[c]))
                            meanPosition[reference.joints[j].firstChannel + c] = true;
    }
    for (int t : order) {
        const TrialSummary& summary = data.trials[t];
        if (!summary.usable || !trials[t].motion) continue;
        const Motion& motion = *trials[t].motion;
        const int s = styleOf(summary.label.style);
        if (s < 0) continue;
        if (!sameLayout(motion, reference)) {
            ++skippedLayout;
            continue;
        }
        const GaitAnalysis& gait = summary.gait;
        // Root translations (height, stride, sway) scale with body size: bring them to the reference body's.
        const double leg = legLength(motion, summary.roles, summary.positionsReplaceOffsets);
        const double scale = leg > 0 ? bodyLeg / leg : 1.0;
        for (int ci : gait.keptCycleIndices()) {
            const GaitCycle& cycle = gait.cycles[ci];
            const int m = cycle.endFrame - cycle.startFrame;
            if (m < 2) continue;
            std::vector<double> sequence(m + 1);
            for (int c = 0; c < channels; ++c) {
                for (int i = 0; i <= m; ++i) {
                    int frame = cycle.startFrame + i;
                    if (gait.loopPeriod > 0) frame %= gait.loopPeriod;
                    frame = std::min(frame, motion.frameCount - 1);
                    sequence[i] = motion.frame(frame)[c];
                    if (i > 0 && rotation[c])
                        sequence[i] -= 360.0 * std::round((sequence[i] - sequence[i - 1]) / 360.0);
                }
                if (rootAxis[c] >= 0) {
                    for (double& v : sequence) v *= scale;
                    displacementSum[s][c] += sequence[m] - sequence[0];
                    if (rootAxis[c] != vertical) {
                        const double start = sequence[0];
                        for (double& v : sequence) v -= start;
                    }
                }
                std::vector<double> y = normaliseCycle([&](int frame) { return sequence[frame - cycle.startFrame]; },
                                                       cycle.startFrame, cycle.endFrame, N, true);
                rotateCycle(y, cycle.alignPhase);
                double mean = 0;
                for (double v : y) mean += v / N;
                if (rotation[c]) {
                    if (!branchSet[c]) {
                        branch[c] = mean;
                        branchSet[c] = true;
                    }
                    const double shift = 360.0 * std::round((mean - branch[c]) / 360.0);
                    for (double& v : y) v -= shift;
                }
                for (int k = 0; k < N; ++k) cycleSum[s](c, k) += y[k];
            }
            durationSum[s] += cycle.duration;
            ++cycleCount[s];
        }
    }
    if (skippedLayout > 0)
        model.notes.push_back(std::to_string(skippedLayout) + " trial(s) with another skeleton layout than '" +
                              refSummary.name + "' are not in the mean cycles");
    for (int s = 0; s < styleCount; ++s) {
        if (cycleCount[s] == 0)
            throw std::invalid_argument("synthesis: style '" + styleList[s] +
                                        "' has no gait cycle from a trial with the joints and channels of '" +
                                        refSummary.name + "'");
        Eigen::MatrixXcd coefficients(channels, model.harmonics + 1);
        for (int c = 0; c < channels; ++c) {
            std::vector<double> row(N);
            for (int k = 0; k < N; ++k) row[k] = cycleSum[s](c, k) / cycleCount[s];
            const Spectrum spectrum = realFft(row);
            for (int k = 0; k <= model.harmonics; ++k) coefficients(c, k) = spectrum[k] / static_cast<double>(N);
            coefficients(c, 0) = coefficients(c, 0).real();
        }
        // Position channels that replace offsets hold the mean skeleton's offsets, in every style.
        for (const Joint& joint : model.skeleton.joints)
            for (std::size_t c = 0; c < joint.channels.size(); ++c)
                if (meanPosition[joint.firstChannel + c]) {
                    coefficients.row(joint.firstChannel + c).setZero();
                    coefficients(joint.firstChannel + c, 0) = joint.offset[channelAxis(joint.channels[c])];
                }
        model.channelCycles.push_back(coefficients);
        model.channelDisplacement.push_back(displacementSum[s] / cycleCount[s]);
        model.cycleSeconds.push_back(durationSum[s] / cycleCount[s]);
        model.cyclesAveraged.push_back(cycleCount[s]);
    }

    // Calibration of the reference frames against the data's per-trial frames (see the header).
    model.flexionCalibration.assign(styleCount, Eigen::MatrixXcd::Zero(dofCount, model.harmonics + 1));
    SynthesisModel baseOnly = model;
    for (SynthesisDof& dof : baseOnly.dofs) dof.applied = false;
    const Synthesizer base(std::move(baseOnly));
    for (int s = 0; s < styleCount; ++s) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(model.styleCount());
        if (s > 0) e[s - 1] = 1.0;
        const BlendedStyle blended = base.blend(e);
        Motion cycle = model.skeleton;
        cycle.frameCount = N;
        cycle.frames.assign(static_cast<std::size_t>(N) * channels, 0.0);
        for (int k = 0; k < N; ++k) base.pose(blended, static_cast<double>(k) / N, cycle.frame(k));
        const SkeletonTrack poses = sampleSkeleton(
            cycle, model.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset);
        Eigen::MatrixXd measured = Eigen::MatrixXd::Zero(dofCount, N);
        int count = 0;
        for (int r = 0; r < static_cast<int>(samples.styles.size()); ++r) {
            if (styleOf(samples.styles[r]) != s) continue;
            ++count;
            for (int d = 0; d < dofCount; ++d) measured.row(d) += data.X.row(data.row(r, d));
        }
        measured /= count;
        for (int d = 0; d < dofCount; ++d) {
            const SynthesisDof& dof = model.dofs[d];
            if (!dof.applied) continue;
            std::vector<double> offset(N);
            for (int k = 0; k < N; ++k) {
                const AngleJointFrames& f = dof.frames;
                const double flexion = anglesBetweenFrames(
                    dof.dof.joint, poses.rotation(k, f.parentJoint).toRotationMatrix() * f.parentLocal,
                    poses.rotation(k, f.childJoint).toRotationMatrix() * f.childLocal, f.side)[0];
                offset[k] = wrap180(flexion - measured(d, k));
            }
            const Spectrum spectrum = realFft(offset);
            for (int k = 0; k <= model.harmonics; ++k)
                model.flexionCalibration[s](d, k) = spectrum[k] / static_cast<double>(N);
            model.flexionCalibration[s](d, 0) = model.flexionCalibration[s](d, 0).real();
        }
    }
    return model;
}

Synthesizer::Synthesizer(SynthesisModel model) : model_(std::move(model)) {
    const SynthesisModel& m = model_;
    const int styles = m.styleCount() + 1;
    const int features = static_cast<int>(m.dofs.size()) * m.sources.count();
    if (static_cast<int>(m.channelCycles.size()) != styles ||
        static_cast<int>(m.channelDisplacement.size()) != styles || static_cast<int>(m.styleDelays.size()) != styles ||
        static_cast<int>(m.styleDofMeans.size()) != styles || static_cast<int>(m.cycleSeconds.size()) != styles ||
        static_cast<int>(m.flexionCalibration.size()) != styles || m.neutralWeights.size() != features ||
        m.styleEffects.rows() != features || m.styleEffects.cols() != m.styleCount())
        throw std::invalid_argument("synthesis model: per-style tables do not match the styles, DoFs and sources");
    for (int s = 0; s < styles; ++s)
        if (m.channelCycles[s].rows() != m.channelCount() || m.channelCycles[s].cols() != m.harmonics + 1 ||
            m.channelDisplacement[s].size() != m.channelCount() || m.styleDelays[s].size() != features ||
            m.styleDofMeans[s].size() != static_cast<int>(m.dofs.size()) || !(m.cycleSeconds[s] > 0) ||
            m.flexionCalibration[s].rows() != static_cast<int>(m.dofs.size()) ||
            m.flexionCalibration[s].cols() != m.harmonics + 1)
            throw std::invalid_argument("synthesis model: the tables of style " + std::to_string(s) +
                                        " have the wrong size");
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
            legs_[side] = detail::legChainOf(m.skeleton.joints, m.ground.feet[side][0].joint);
}

BlendedStyle Synthesizer::blend(const Eigen::VectorXd& e) const {
    const SynthesisModel& m = model_;
    if (e.size() != m.styleCount())
        throw std::invalid_argument("synthesis: " + std::to_string(e.size()) + " style values given, the model has " +
                                    std::to_string(m.styleCount()) + " styles");
    if (!e.allFinite()) throw std::invalid_argument("synthesis: style values must be finite numbers");
    const auto mix = [&](const auto& tables) {
        auto out = tables[0];
        for (int k = 0; k < m.styleCount(); ++k) out += e[k] * (tables[k + 1] - tables[0]);
        return out;
    };
    BlendedStyle b;
    b.styleValues = e;
    b.channelCoefficients = mix(m.channelCycles);
    detail::blendRotationChannels(m, e, b.channelCoefficients);
    b.displacement = mix(m.channelDisplacement);
    b.delays = mix(m.styleDelays);
    b.weights = m.neutralWeights + m.styleEffects * e;
    b.cycleSeconds = m.cycleSeconds[0];
    for (int k = 0; k < m.styleCount(); ++k) b.cycleSeconds += e[k] * (m.cycleSeconds[k + 1] - m.cycleSeconds[0]);
    if (!(b.cycleSeconds > 0))
        throw std::invalid_argument("synthesis: these style values give a cycle duration of " +
                                    std::to_string(b.cycleSeconds) + " s (the blend is extrapolated too far)");
    const Eigen::VectorXd means = mix(m.styleDofMeans);
    const int dofs = static_cast<int>(m.dofs.size()), n = m.sources.count(), K = m.sources.bandLimit();
    const double period = m.sources.period;
    b.flexionCalibration = mix(m.flexionCalibration);
    // Each style's modelled trajectories (its weights a_0 + C e_k and fitted delays), blended
    // linearly. Blending the delays instead mixed the phases of sources that trade delay for
    // weight between styles, and the legs of blends stepped as little as a quarter stride.
    const auto trajectories = [&](const Eigen::VectorXd& weights, const Eigen::VectorXd& delays) {
        Eigen::MatrixXcd out = Eigen::MatrixXcd::Zero(dofs, K + 1);
        for (int d = 0; d < dofs; ++d)
            for (int j = 0; j < n; ++j) {
                const int p = d * n + j;
                const cd step = std::polar(1.0, -2.0 * kPi * delays[p] / period);
                cd ramp = step;
                for (int k = 1; k <= K; ++k) {
                    out(d, k) += weights[p] / period * m.sources.coefficients(j, k) * ramp;
                    ramp *= step;
                }
            }
        return out;
    };
    const Eigen::MatrixXcd neutral = trajectories(m.neutralWeights, m.styleDelays[0]);
    b.dofCoefficients = neutral;
    for (int k = 0; k < m.styleCount(); ++k)
        if (e[k] != 0)
            b.dofCoefficients +=
                e[k] * (trajectories(m.neutralWeights + m.styleEffects.col(k), m.styleDelays[k + 1]) - neutral);
    b.dofCoefficients.col(0) = means.cast<cd>();
    // Row-major access in pose(): transpose once so each row's coefficients are contiguous.
    b.channelCoefficients.transposeInPlace();
    b.dofCoefficients.transposeInPlace();
    b.flexionCalibration.transposeInPlace();
    b.groundCorrection = Eigen::MatrixXd::Zero(0, 3);
    applyGroundContact(b);
    applyFootLock(b);
    return b;
}

namespace {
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
    if (!dofOrder_.empty()) setFlexions(b, powers.data(), channels);
    if (b.footLock.rows() > 0) lockFeet(b, phase, channels);
}

void Synthesizer::setFlexions(const BlendedStyle& b, const cd* powers, double* channels) const {
    const SynthesisModel& m = model_;
    const int H = m.harmonics;
    const int K = static_cast<int>(b.dofCoefficients.rows()) - 1;
    // Local rotations once (the trigonometry); after a joint is turned only products are redone.
    thread_local std::vector<Eigen::Quaterniond> locals, rotations;
    jointRotations(m.skeleton.joints, channels, locals, rotations);
    for (int d : dofOrder_) {
        const SynthesisDof& dof = m.dofs[d];
        const double target = seriesValue(b.dofCoefficients.col(d).data(), K, powers) +
                              seriesValue(b.flexionCalibration.col(d).data(), H, powers);
        setFlexion(m.skeleton.joints, dof.dof.joint, dof.frames, target, channels, locals, rotations);
    }
}

void Synthesizer::lockFeet(const BlendedStyle& b, double phase, double* channels) const {
    double offsets[6];
    detail::periodicCatmullRom(b.footLock, phase, offsets);
    thread_local std::vector<Eigen::Quaterniond> rotations;
    thread_local std::vector<Eigen::Vector3d> positions;
    rotations.resize(model_.skeleton.joints.size());
    positions.resize(model_.skeleton.joints.size());
    forwardKinematics(channels, rotations, &positions, 0);
    // The legs are separate chains: moving one leaves the other's joints where they were.
    for (int side = 0; side < 2; ++side)
        detail::moveAnkle(model_.skeleton.joints, legs_[side], Eigen::Vector3d(offsets + 3 * side), channels, rotations,
                          positions);
}

double Synthesizer::cycleSeconds(const Eigen::VectorXd& e) const { return blend(e).cycleSeconds; }

Eigen::Vector3d Synthesizer::stride(const Eigen::VectorXd& e) const {
    const BlendedStyle b = blend(e);
    Eigen::Vector3d out = Eigen::Vector3d::Zero();
    for (int c = 0; c < model_.channelCount(); ++c)
        if (rootPositionAxis_[c] >= 0) out[rootPositionAxis_[c]] += b.displacement[c];
    return out;
}

std::vector<double> Synthesizer::pointPositions(const Eigen::VectorXd& e, int framesPerCycle) const {
    if (framesPerCycle < 1 || framesPerCycle > 100000)
        throw std::invalid_argument("synthesis: frames per cycle must be 1..100000 (got " +
                                    std::to_string(framesPerCycle) + ")");
    const BlendedStyle b = blend(e);
    const SynthesisModel& m = model_;
    const int joints = static_cast<int>(m.skeleton.joints.size());
    std::vector<double> channels(m.channelCount());
    std::vector<Eigen::Quaterniond> rotations(joints);
    std::vector<Eigen::Vector3d> positions(joints);
    std::vector<double> out;
    out.reserve(static_cast<std::size_t>(framesPerCycle) * m.pointCount() * 3);
    for (int f = 0; f < framesPerCycle; ++f) {
        pose(b, static_cast<double>(f) / framesPerCycle, channels.data());
        forwardKinematics(channels.data(), rotations, &positions, 0);
        for (const Eigen::Vector3d& p : positions) out.insert(out.end(), {p.x(), p.y(), p.z()});
        for (const EndSite& site : m.skeleton.endSites) {
            const Eigen::Vector3d p = positions[site.parent] + rotations[site.parent] * site.offset;
            out.insert(out.end(), {p.x(), p.y(), p.z()});
        }
    }
    return out;
}

Motion Synthesizer::motion(const Eigen::VectorXd& e, double cycles, double fps) const {
    if (!(cycles > 0) || !(fps > 0) || !std::isfinite(cycles) || !std::isfinite(fps))
        throw std::invalid_argument("synthesis: cycles and fps must be positive numbers");
    const BlendedStyle b = blend(e);
    const double frames = std::floor(cycles * b.cycleSeconds * fps + 1e-9) + 1;
    if (frames > kMaxExportFrames)
        throw std::invalid_argument("synthesis: " + std::to_string(static_cast<long long>(frames)) +
                                    " frames asked for; at most " +
                                    std::to_string(static_cast<long long>(kMaxExportFrames)) + " are written");
    Motion out = model_.skeleton;
    out.frameTime = 1.0 / fps;
    out.frameCount = static_cast<int>(frames);
    out.frames.assign(static_cast<std::size_t>(out.frameCount) * out.channelCount, 0.0);
    for (int f = 0; f < out.frameCount; ++f) pose(b, f * out.frameTime / b.cycleSeconds, out.frame(f));
    // Position channels that replace OFFSET: the offsets take their (constant) values, so that
    // readers that add channels to offsets and readers that detect the convention agree on it.
    if (model_.positionsReplaceOffsets)
        for (Joint& joint : out.joints)
            if (joint.parent >= 0)
                for (std::size_t c = 0; c < joint.channels.size(); ++c)
                    if (!isRotation(joint.channels[c]))
                        joint.offset[channelAxis(joint.channels[c])] = out.frame(0)[joint.firstChannel + c];
    return out;
}

std::string synthesisBvh(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, double cycles,
                         double fps) {
    return writeBvh(synthesizer.motion(styleValues, cycles, fps));
}

std::string synthesisPointsCsv(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, double cycles,
                               double fps) {
    const Motion motion = synthesizer.motion(styleValues, cycles, fps);
    const SkeletonTrack track =
        sampleSkeleton(motion, synthesizer.model().positionsReplaceOffsets ? PositionChannels::ReplaceOffset
                                                                           : PositionChannels::AddToOffset);
    const std::vector<double> points = jointAndEndSitePositions(track, motion);
    std::ostringstream out;
    out << std::setprecision(9) << "frame,time";
    for (const Joint& joint : motion.joints)
        out << ',' << joint.name << "_x," << joint.name << "_y," << joint.name << "_z";
    for (const EndSite& site : motion.endSites) {
        const std::string name = motion.joints[site.parent].name + "_end";
        out << ',' << name << "_x," << name << "_y," << name << "_z";
    }
    out << '\n';
    const std::size_t perFrame = (motion.joints.size() + motion.endSites.size()) * 3;
    for (int f = 0; f < motion.frameCount; ++f) {
        out << f << ',' << f * motion.frameTime;
        for (std::size_t i = 0; i < perFrame; ++i) out << ',' << points[f * perFrame + i];
        out << '\n';
    }
    return out.str();
}

Eigen::VectorXd styleValuesFrom(const SynthesisModel& model,
                                const std::vector<std::pair<std::string, double>>& values) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(model.styleCount());
    for (const auto& [name, value] : values) {
        int index = -1;
        for (int k = 0; k < model.styleCount(); ++k)
            if (model.styles[k] == name) index = k;
        if (index < 0) {
            std::string known;
            for (const std::string& s : model.styles) known += (known.empty() ? "" : ", ") + s;
            throw std::invalid_argument("unknown style '" + name + "' (the model's styles: " + known + "; neutral '" +
                                        model.neutral + "' is all zeros)");
        }
        e[index] = value;
    }
    return e;
}

}  // namespace anechoic
