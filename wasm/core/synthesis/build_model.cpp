// buildSynthesisModel (synthesis.hpp) as the steps it runs, in order: the reference trial, the
// applied DoFs, per-style delays, the mean skeleton, the mean channel cycles and the flexion
// calibration. Each step fills its part of the model.
#include "synthesis.hpp"

#include "detail/full_body.hpp"
#include "detail/heading.hpp"
#include "detail/joint_range.hpp"
#include "euler.hpp"
#include "flexion_setting.hpp"
#include "fourier.hpp"
#include "portable_math.hpp"
#include "time_normalise.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace anechoic {
namespace {

// The foot points' planted height: this percentile of their heights over the reference trial.
constexpr double kPlantedPercentile = 0.05;
// A cycle whose carrier travels less than this (leg lengths) takes its heading from the hip line.
constexpr double kMinHeadingTravel = 0.25;

double wrapHalfPeriod(double samples, double period) { return samples - period * std::round(samples / period); }

PositionChannels positionChannels(bool positionsReplaceOffsets) {
    return positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset;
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
double legLength(const SkeletonTrack& track, const JointRoles& roles) {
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
                point.plantedHeight = percentile(heights, kPlantedPercentile);
                ground.feet[side].push_back(point);
            }
        }
    }
    ground.available = true;
    return ground;
}

// Fourier coefficients 0..harmonics of one period of samples (c_0 real).
void seriesOf(const std::vector<double>& samples, int harmonics, Eigen::MatrixXcd& out, Eigen::Index row) {
    const Spectrum spectrum = realFft(samples);
    const double n = static_cast<double>(samples.size());
    for (int k = 0; k <= harmonics; ++k) out(row, k) = spectrum[k] / n;
    out(row, 0) = out(row, 0).real();
}

// What every step reads: the analysis, its trials, the reference trial and the styles.
struct BuildInputs {
    const AnalysisResult& analysis;
    const std::vector<TrialInput>& trials;
    int ref;
    std::vector<std::string> styles;  // neutral first, then the sliders

    const Dataset& data() const { return analysis.dataset; }
    const EmotionModel& emotion() const { return analysis.emotion.model; }
    const Motion& reference() const { return *trials[ref].motion; }
    const TrialSummary& referenceSummary() const { return analysis.dataset.trials[ref]; }
    int styleCount() const { return static_cast<int>(styles.size()); }
    int styleOf(const std::string& label) const {
        for (int s = 0; s < styleCount(); ++s)
            if (styles[s] == label) return s;
        return -1;
    }
    // The emotion samples (rows of the weights) of style s.
    std::vector<int> samplesOf(int s) const {
        std::vector<int> rows;
        const std::vector<std::string>& labels = analysis.emotionTrials.styles;
        for (int r = 0; r < static_cast<int>(labels.size()); ++r)
            if (styleOf(labels[r]) == s) rows.push_back(r);
        return rows;
    }
};

void checkAnalysis(const AnalysisResult& analysis, const std::vector<TrialInput>& trials,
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
    if (emotion.dofs != static_cast<int>(data.dofs.size()) || emotion.sources != analysis.separation.sources.count())
        throw std::invalid_argument("synthesis: the emotion model's shape does not match the dataset and sources");
}

// Step 1: the trial whose skeleton the model walks on (requested, or the first usable neutral one).
int referenceTrial(const Dataset& data, const std::string& neutral, const std::vector<TrialInput>& trials,
                   int requested) {
    if (requested < 0) {
        for (std::size_t t = 0; t < data.trials.size(); ++t)
            if (data.trials[t].usable && data.trials[t].label.style == neutral && trials[t].motion)
                return static_cast<int>(t);
        throw std::invalid_argument("synthesis: no usable neutral ('" + neutral +
                                    "') trial for the reference skeleton");
    }
    if (requested >= static_cast<int>(trials.size()))
        throw std::invalid_argument("synthesis: reference trial " + std::to_string(requested) + " is outside 0.." +
                                    std::to_string(trials.size() - 1));
    if (!data.trials[requested].usable || !trials[requested].motion)
        throw std::invalid_argument("synthesis: reference trial '" + data.trials[requested].name +
                                    "' is not usable: " + data.trials[requested].reason);
    return requested;
}

// The reference skeleton (no frames), the styles, the sources and the emotion model's a_0 and C.
SynthesisModel modelOfReference(const BuildInputs& in) {
    const Motion& reference = in.reference();
    const EmotionModel& emotion = in.emotion();
    SynthesisModel model;
    model.skeleton.joints = reference.joints;
    model.skeleton.endSites = reference.endSites;
    model.skeleton.channelCount = reference.channelCount;
    model.skeleton.frameTime = reference.frameTime;
    model.referenceTrial = in.referenceSummary().name;
    model.positionsReplaceOffsets = in.referenceSummary().positionsReplaceOffsets;
    model.translationJoint = carrierJoint(reference);
    model.neutral = emotion.neutral;
    model.styles = emotion.styles;
    model.sources = in.analysis.separation.sources;
    // The lasso's own (shrunk) a_0 and C: the features quote the relaxed refit, but a slider
    // walk extrapolates (style x2, blends), and the unshrunk effects of styles with few trials
    // then leave the range where the feet can stay planted (Bandai angry x2 in test_synthesis).
    const bool penalised = emotion.penalisedEffects.size() == emotion.styleEffects.size();
    model.neutralWeights = penalised ? emotion.penalisedNeutralWeights : emotion.neutralWeights;
    model.styleEffects = penalised ? emotion.penalisedEffects : emotion.styleEffects;
    model.samples = in.data().samples;
    model.cycleSelection = cycleSelectionName(in.data().selection);
    model.vaf = in.analysis.separation.vaf;
    model.perStyle.resize(in.styleCount());
    return model;
}

// Step 2: which modelled DoFs a pose sets (flexions with segment frames on a joint with three
// rotation channels below its parent segment's joint); the others follow the mean cycles.
void appliedDofs(SynthesisModel& model, const BuildInputs& in, const AnatomicalFrames& frames) {
    const Motion& reference = in.reference();
    for (const DegreeOfFreedom& dof : in.data().dofs) {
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
}

// Step 3, per style: DoF means over the style's samples, and weights and delays that reproduce the
// style's mean reconstructed cycle. Circular means of the samples' delays would not: where a DoF's
// delays scatter between samples (near-sinusoidal sources trade delay for weight), mean weights
// with mean delays miss the mean trajectory. Nor do the regression's mean weights (a_0 + C e_k)
// with the fitted delays: their dephased parts no longer cancel (the 195-walk demo's neutral knee
// swung to 77° against the recordings' 64°, sad's 87°; Bandai's neutral legs stepped 1.09 m
// against 1.37), so both are fitted to the mean cycle (step (b) alone).
void styleDelays(SynthesisModel& model, const BuildInputs& in) {
    const Dataset& data = in.data();
    const SeparationResult& separation = in.analysis.separation;
    const SourceSignals& sources = separation.sources;
    const int dofCount = static_cast<int>(data.dofs.size());
    const int features = in.emotion().features();
    const int n = sources.count();
    SeparationOptions rowFit;
    rowFit.positive = (separation.weights.array() >= 0).all();
    for (int s = 0; s < in.styleCount(); ++s) {
        Eigen::MatrixXd meanCycle = Eigen::MatrixXd::Zero(dofCount, separation.reconstruction.cols());
        Eigen::VectorXd means = Eigen::VectorXd::Zero(dofCount);
        const std::vector<int> rows = in.samplesOf(s);
        for (int r : rows)
            for (int d = 0; d < dofCount; ++d) {
                meanCycle.row(d) += separation.reconstruction.row(data.row(r, d));
                means[d] += data.rowMeans[data.row(r, d)];
            }
        const int count = static_cast<int>(rows.size());
        if (count == 0) throw std::invalid_argument("synthesis: style '" + in.styles[s] + "' has no samples");
        const RowFit fit = fitRowsToSources(meanCycle / count, sources, rowFit);
        Eigen::VectorXd delays(features), weights(features);
        for (int d = 0; d < dofCount; ++d)
            for (int j = 0; j < n; ++j) {
                delays[d * n + j] = fit.delays(d, j);
                weights[d * n + j] = fit.weights(d, j);
            }
        // Stored relative to neutral along the shorter way round, so a linear blend moves on the circle.
        if (s > 0) {
            const Eigen::VectorXd& neutral = model.perStyle[0].delays;
            for (int p = 0; p < features; ++p)
                delays[p] = neutral[p] + wrapHalfPeriod(delays[p] - neutral[p], sources.period);
        }
        model.perStyle[s].delays = delays;
        model.perStyle[s].weights = weights;
        model.perStyle[s].dofMeans = means / count;
    }
}

// The body the root translations are scaled to, and the non-carrier position channels that hold
// the mean skeleton's offsets (they replace OFFSET, so their cycles become those offsets).
struct Body {
    double legLength = 0;
    std::vector<bool> offsetChannels;
};

// Position channels that replace OFFSET below the carrier: they hold the skeleton's bone offsets
// in every style (bone lengths belong to the body, not to the style; averaging them per style
// over actors of different sizes would change the bones between styles).
std::vector<bool> offsetChannels(const SynthesisModel& model) {
    const Motion& skeleton = model.skeleton;
    std::vector<bool> out(skeleton.channelCount, false);
    if (!model.positionsReplaceOffsets) return out;
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j)
        if (static_cast<int>(j) != model.translationJoint && skeleton.joints[j].parent >= 0)
            for (std::size_t c = 0; c < skeleton.joints[j].channels.size(); ++c)
                if (!isRotation(skeleton.joints[j].channels[c])) out[skeleton.joints[j].firstChannel + c] = true;
    return out;
}

// Step 4 (SynthesisOptions::meanSkeleton): offsets averaged over the trials of the reference's
// layout; translations and foot heights follow the mean body's leg length (legs measured the same
// way on each trial).
Body meanSkeleton(SynthesisModel& model, const BuildInputs& in, double referenceLeg) {
    const Motion& reference = in.reference();
    const Dataset& data = in.data();
    std::vector<Eigen::Vector3d> jointSum(reference.joints.size(), Eigen::Vector3d::Zero());
    std::vector<Eigen::Vector3d> siteSum(reference.endSites.size(), Eigen::Vector3d::Zero());
    double legSum = 0;
    int count = 0;
    for (int t = 0; t < static_cast<int>(in.trials.size()); ++t) {
        if (!data.trials[t].usable || !in.trials[t].motion || !sameSkeletonLayout(*in.trials[t].motion, reference))
            continue;
        const Motion& motion = *in.trials[t].motion;
        for (std::size_t j = 0; j < motion.joints.size(); ++j) jointSum[j] += motion.joints[j].offset;
        for (std::size_t e = 0; e < motion.endSites.size(); ++e) siteSum[e] += motion.endSites[e].offset;
        legSum += legLength(sampleSkeleton(motion, positionChannels(data.trials[t].positionsReplaceOffsets)),
                            data.trials[t].roles);
        ++count;
    }
    for (std::size_t j = 0; j < reference.joints.size(); ++j) model.skeleton.joints[j].offset = jointSum[j] / count;
    for (std::size_t e = 0; e < reference.endSites.size(); ++e) model.skeleton.endSites[e].offset = siteSum[e] / count;
    model.skeletonTrials = count;
    Body body{legSum / count, std::vector<bool>(reference.channelCount, false)};
    const double scale = referenceLeg > 0 ? body.legLength / referenceLeg : 1.0;
    for (auto& foot : model.ground.feet)
        for (FootPoint& point : foot) point.plantedHeight *= scale;
    model.ground.legLength = body.legLength;
    body.offsetChannels = offsetChannels(model);
    return body;
}

// How each channel of the reference layout is averaged.
struct ChannelKinds {
    std::vector<bool> rotation;    // unwrapped, and brought to one branch across cycles
    std::vector<int> carrierAxis;  // the carrier's position channels: their axis, else -1
    int vertical = 1;
};

ChannelKinds channelKinds(const Motion& reference, int carrier, int vertical) {
    ChannelKinds kinds{std::vector<bool>(reference.channelCount, false), std::vector<int>(reference.channelCount, -1),
                       vertical};
    for (std::size_t j = 0; j < reference.joints.size(); ++j) {
        const Joint& joint = reference.joints[j];
        for (std::size_t c = 0; c < joint.channels.size(); ++c) {
            const int column = joint.firstChannel + static_cast<int>(c);
            kinds.rotation[column] = isRotation(joint.channels[c]);
            if (static_cast<int>(j) == carrier && !kinds.rotation[column])
                kinds.carrierAxis[column] = channelAxis(joint.channels[c]);
        }
    }
    return kinds;
}

// Sums over one style's gait cycles.
struct CycleSums {
    Eigen::MatrixXd cycles;  // channels x samples
    Eigen::VectorXd displacement;
    double seconds = 0;
    int count = 0;
    std::vector<double> strides, speeds;  // per cycle: horizontal carrier travel, and over the duration
};

// The frames of one gait cycle (rows start..end, frame i = i % loopPeriod in a looping clip) with
// the carrier turned so that the cycle heads along `heading` (detail/heading.hpp): channel-major
// copy, frames x channels.
struct TrialFrames {
    const Motion& motion;
    const TrialSummary& summary;
    SkeletonTrack track;
    detail::CarrierTurn turn;
    double leg = 0;
};

Eigen::MatrixXd turnedCycle(const TrialFrames& trial, const GaitCycle& cycle, double heading,
                            const Eigen::Vector3d& hint) {
    const Motion& motion = trial.motion;
    const GaitAnalysis& gait = trial.summary.gait;
    const int m = cycle.endFrame - cycle.startFrame;
    Eigen::MatrixXd rows(motion.channelCount, m + 1);
    for (int i = 0; i <= m; ++i) {
        int frame = cycle.startFrame + i;
        if (gait.loopPeriod > 0) frame %= gait.loopPeriod;
        frame = std::min(frame, motion.frameCount - 1);
        std::copy(motion.frame(frame), motion.frame(frame) + motion.channelCount, rows.col(i).data());
    }
    const double own = detail::cycleHeading(trial.turn, trial.track, trial.summary.roles, cycle.startFrame,
                                            cycle.endFrame, gait.loopPeriod, kMinHeadingTravel * trial.leg);
    Eigen::Vector3d previous = hint;
    for (int i = 0; i <= m; ++i) {
        detail::turnFrame(trial.turn, heading - own, rows.col(i).data(), previous);
        previous = detail::carrierAngles(trial.turn, rows.col(i).data());
    }
    return rows;
}

// One channel of one (turned) gait cycle, unwrapped and time-normalised to `samples` values; the
// carrier's positions and position channels that add to OFFSET scaled by `scale` (to the model's
// body), the carrier's end - start added to `displacement`, and its horizontal ones started at 0.
std::vector<double> channelCycle(const Eigen::MatrixXd& rows, const GaitCycle& cycle, int c, const ChannelKinds& kinds,
                                 double scale, int samples, double& displacement) {
    const int m = cycle.endFrame - cycle.startFrame;
    std::vector<double> sequence(m + 1);
    for (int i = 0; i <= m; ++i) {
        sequence[i] = rows(c, i);
        if (i > 0 && kinds.rotation[c]) sequence[i] -= 360.0 * std::round((sequence[i] - sequence[i - 1]) / 360.0);
    }
    if (!kinds.rotation[c])
        for (double& v : sequence) v *= scale;
    if (kinds.carrierAxis[c] >= 0) {
        displacement += sequence[m] - sequence[0];
        if (kinds.carrierAxis[c] != kinds.vertical) {
            const double start = sequence[0];
            for (double& v : sequence) v -= start;
        }
    }
    std::vector<double> y = normaliseCycle([&](int frame) { return sequence[frame - cycle.startFrame]; },
                                           cycle.startFrame, cycle.endFrame, samples, true);
    rotateCycle(y, cycle.alignPhase);
    return y;
}

// The heading every cycle is turned to (the circular mean of the reference trial's cycle
// headings) and the reference carrier's angles at its first kept cycle (the Euler branch).
struct CommonHeading {
    double radians = 0;
    Eigen::Vector3d angles = Eigen::Vector3d::Zero();
};

CommonHeading referenceHeading(const TrialFrames& reference) {
    const GaitAnalysis& gait = reference.summary.gait;
    double c = 0, s = 0;
    CommonHeading out;
    bool first = true;
    for (int ci : gait.keptCycleIndices()) {
        const GaitCycle& cycle = gait.cycles[ci];
        const double h =
            detail::cycleHeading(reference.turn, reference.track, reference.summary.roles, cycle.startFrame,
                                 cycle.endFrame, gait.loopPeriod, kMinHeadingTravel * reference.leg);
        c += std::cos(h);
        s += std::sin(h);
        if (first) out.angles = detail::carrierAngles(reference.turn, reference.motion.frame(cycle.startFrame));
        first = false;
    }
    out.radians = std::atan2(s, c);
    return out;
}

TrialFrames trialFrames(const Motion& motion, const TrialSummary& summary, int carrier, int vertical) {
    TrialFrames trial{
        motion, summary, sampleSkeleton(motion, positionChannels(summary.positionsReplaceOffsets)), {}, 0};
    trial.turn = detail::carrierTurnOf(motion, trial.track, carrier, vertical);
    trial.leg = legLength(trial.track, summary.roles);
    return trial;
}

// Adds one trial's kept cycles, heading-free and scaled to the model's body, to its style's sums.
// Each kept cycle's channels (channels x samples) are also written to `cycles` at its cycle index.
void addTrialCycles(CycleSums& sums, const TrialFrames& trial, const CommonHeading& heading, const ChannelKinds& kinds,
                    const Body& body, int samples, std::vector<double>& branch, std::vector<bool>& branchSet,
                    std::vector<Eigen::MatrixXd>& cycles) {
    const int N = samples, channels = trial.motion.channelCount;
    // Root translations (height, stride, sway) scale with body size: bring them to the model's body.
    const double scale = trial.leg > 0 ? body.legLength / trial.leg : 1.0;
    for (int ci : trial.summary.gait.keptCycleIndices()) {
        const GaitCycle& cycle = trial.summary.gait.cycles[ci];
        if (cycle.endFrame - cycle.startFrame < 2) continue;
        const Eigen::MatrixXd rows = turnedCycle(trial, cycle, heading.radians, heading.angles);
        Eigen::MatrixXd& kept = cycles[ci];
        kept.resize(channels, N);
        for (int c = 0; c < channels; ++c) {
            std::vector<double> y = channelCycle(rows, cycle, c, kinds, scale, N, sums.displacement[c]);
            if (kinds.rotation[c]) {
                double mean = 0;
                for (double v : y) mean += v / N;
                if (!branchSet[c]) {
                    branch[c] = mean;
                    branchSet[c] = true;
                }
                const double shift = 360.0 * std::round((mean - branch[c]) / 360.0);
                for (double& v : y) v -= shift;
            }
            for (int k = 0; k < N; ++k) kept(c, k) = y[k];
        }
        Eigen::Vector3d travel = Eigen::Vector3d::Zero();
        for (int c = 0; c < channels; ++c)
            if (kinds.carrierAxis[c] >= 0 && kinds.carrierAxis[c] != kinds.vertical)
                travel[kinds.carrierAxis[c]] = scale * (rows(c, rows.cols() - 1) - rows(c, 0));
        sums.strides.push_back(travel.norm());
        sums.speeds.push_back(travel.norm() / cycle.duration);
        sums.cycles += kept;
        sums.seconds += cycle.duration;
        ++sums.count;
    }
}

// Step 5: the mean cycle of every channel per style, over the kept gait cycles of the trials with
// the reference's layout (the reference first: its rotation means fix each channel's branch),
// each cycle turned to the reference's heading and scaled to the model's body (issue #15, item 6:
// walks in opposite directions and on different bodies average to a walk).
// Returns each dataset sample's cycle of every channel as averaged here (channels x samples; the
// mean of the trial's kept cycles for a mean-cycle sample; empty for a trial left out), and the
// trials averaged in `averaged`.
std::vector<Eigen::MatrixXd> meanChannelCycles(SynthesisModel& model, const BuildInputs& in, const ChannelKinds& kinds,
                                               const Body& body, std::vector<detail::RecordedTrial>& averaged) {
    const Dataset& data = in.data();
    const int N = data.samples, channels = in.reference().channelCount;
    std::vector<CycleSums> sums(
        in.styleCount(),
        CycleSums{Eigen::MatrixXd::Zero(channels, N), Eigen::VectorXd::Zero(channels), 0.0, 0, {}, {}});
    std::vector<double> branch(channels, 0.0);
    std::vector<bool> branchSet(channels, false);
    std::vector<int> order{in.ref};
    for (int t = 0; t < static_cast<int>(in.trials.size()); ++t)
        if (t != in.ref) order.push_back(t);
    std::vector<Eigen::MatrixXd> sampleCycles(data.sampleCount());
    const CommonHeading heading =
        referenceHeading(trialFrames(in.reference(), in.referenceSummary(), model.translationJoint, kinds.vertical));
    int skippedLayout = 0;
    for (int t : order) {
        const TrialSummary& summary = data.trials[t];
        if (!summary.usable || !in.trials[t].motion) continue;
        const int s = in.styleOf(summary.label.style);
        if (s < 0) continue;
        if (!sameLayout(*in.trials[t].motion, in.reference())) {
            ++skippedLayout;
            continue;
        }
        averaged.push_back({in.trials[t].motion, &summary.gait});
        std::vector<Eigen::MatrixXd> cycles(summary.gait.cycles.size());
        addTrialCycles(sums[s], trialFrames(*in.trials[t].motion, summary, model.translationJoint, kinds.vertical),
                       heading, kinds, body, N, branch, branchSet, cycles);
        for (int sample = summary.firstSample; sample < summary.firstSample + summary.sampleCount; ++sample) {
            const int cycle = data.rows[data.row(sample, 0)].cycle;
            if (cycle >= 0) {
                sampleCycles[sample] = cycles[cycle];
                continue;
            }
            Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(channels, N);
            int count = 0;
            for (int ci : summary.gait.keptCycleIndices())
                if (cycles[ci].size() > 0) {
                    mean += cycles[ci];
                    ++count;
                }
            if (count > 0) sampleCycles[sample] = mean / count;
        }
    }
    if (skippedLayout > 0)
        model.notes.push_back(std::to_string(skippedLayout) + " trial(s) with another skeleton layout than '" +
                              in.referenceSummary().name + "' are not in the mean cycles");
    for (int s = 0; s < in.styleCount(); ++s) {
        const CycleSums& sum = sums[s];
        if (sum.count == 0)
            throw std::invalid_argument("synthesis: style '" + in.styles[s] +
                                        "' has no gait cycle from a trial with the joints and channels of '" +
                                        in.referenceSummary().name + "'");
        StyleTables& tables = model.perStyle[s];
        tables.channelCycles.resize(channels, model.harmonics + 1);
        for (int c = 0; c < channels; ++c) {
            std::vector<double> row(N);
            for (int k = 0; k < N; ++k) row[k] = sum.cycles(c, k) / sum.count;
            seriesOf(row, model.harmonics, tables.channelCycles, c);
        }
        // Position channels that replace offsets hold the model skeleton's offsets, in every style.
        for (const Joint& joint : model.skeleton.joints)
            for (std::size_t c = 0; c < joint.channels.size(); ++c)
                if (body.offsetChannels[joint.firstChannel + c]) {
                    tables.channelCycles.row(joint.firstChannel + c).setZero();
                    tables.channelCycles(joint.firstChannel + c, 0) = joint.offset[channelAxis(joint.channels[c])];
                }
        tables.channelDisplacement = sum.displacement / sum.count;
        tables.cycleSeconds = sum.seconds / sum.count;
        tables.cyclesAveraged = sum.count;
        const auto range = [](const std::vector<double>& v) {
            const auto [low, high] = std::minmax_element(v.begin(), v.end());
            return std::array<double, 2>{{*low, *high}};
        };
        tables.strideRange = range(sum.strides);
        tables.speedRange = range(sum.speeds);
    }
    return sampleCycles;
}

// Step 6: calibration of the reference frames against the data's per-trial frames (see
// StyleTables::flexionCalibration): each one-hot style's base pose (no flexion set) measured in the
// reference's segment frames, minus the style's mean measured flexion cycle.
void flexionCalibration(SynthesisModel& model, const BuildInputs& in) {
    const Dataset& data = in.data();
    const int N = data.samples, dofCount = static_cast<int>(model.dofs.size());
    for (StyleTables& tables : model.perStyle)
        tables.flexionCalibration = Eigen::MatrixXcd::Zero(dofCount, model.harmonics + 1);
    SynthesisModel baseOnly = model;
    for (SynthesisDof& dof : baseOnly.dofs) dof.applied = false;
    baseOnly.ground.lockFeet = false;  // the mean cycles as they are: the lock would move hip and knee
    const Synthesizer base(std::move(baseOnly));
    for (int s = 0; s < in.styleCount(); ++s) {
        Eigen::VectorXd e = Eigen::VectorXd::Zero(model.styleCount());
        if (s > 0) e[s - 1] = 1.0;
        const BlendedStyle blended = base.blend(e);
        Motion cycle = model.skeleton;
        cycle.frameCount = N;
        cycle.frames.assign(static_cast<std::size_t>(N) * cycle.channelCount, 0.0);
        for (int k = 0; k < N; ++k) base.pose(blended, static_cast<double>(k) / N, cycle.frame(k));
        const SkeletonTrack poses = sampleSkeleton(cycle, positionChannels(model.positionsReplaceOffsets));
        Eigen::MatrixXd measured = Eigen::MatrixXd::Zero(dofCount, N);
        const std::vector<int> rows = in.samplesOf(s);
        for (int r : rows)
            for (int d = 0; d < dofCount; ++d) measured.row(d) += data.X.row(data.row(r, d));
        measured /= static_cast<int>(rows.size());
        for (int d = 0; d < dofCount; ++d) {
            const SynthesisDof& dof = model.dofs[d];
            if (!dof.applied) continue;
            std::vector<double> offset(N);
            for (int k = 0; k < N; ++k) {
                const AngleJointFrames& f = dof.frames;
                const double flexion = anglesBetweenFrames(
                    dof.dof.joint, poses.rotation(k, f.parentJoint).toRotationMatrix() * f.parentLocal,
                    poses.rotation(k, f.childJoint).toRotationMatrix() * f.childLocal, f.side)[0];
                offset[k] = portable::wrap180(flexion - measured(d, k));
            }
            seriesOf(offset, model.harmonics, model.perStyle[s].flexionCalibration, d);
        }
    }
}

}  // namespace

SynthesisModel buildSynthesisModel(const AnalysisResult& analysis, const std::vector<TrialInput>& trials,
                                   const SynthesisOptions& options) {
    checkAnalysis(analysis, trials, options);
    const EmotionModel& emotion = analysis.emotion.model;
    BuildInputs in{analysis,
                   trials,
                   referenceTrial(analysis.dataset, emotion.neutral, trials, options.referenceTrial),
                   {emotion.neutral}};
    in.styles.insert(in.styles.end(), emotion.styles.begin(), emotion.styles.end());
    const Motion& reference = in.reference();
    const TrialSummary& summary = in.referenceSummary();

    SynthesisModel model = modelOfReference(in);
    const SkeletonTrack track = sampleSkeleton(reference, positionChannels(model.positionsReplaceOffsets));
    const AnatomicalFrames frames = anatomicalFrames(reference, track, summary.roles, summary.name);
    appliedDofs(model, in, frames);
    styleDelays(model, in);

    model.harmonics = std::min(options.harmonics, analysis.dataset.samples / 2 - 1);
    int vertical = 0;
    frames.body.up.cwiseAbs().maxCoeff(&vertical);
    const double referenceLeg = legLength(track, summary.roles);
    model.ground = groundContactOf(reference, track, summary.roles, vertical, referenceLeg);
    const Body body =
        options.meanSkeleton ? meanSkeleton(model, in, referenceLeg) : Body{referenceLeg, offsetChannels(model)};
    std::vector<detail::RecordedTrial> averaged;  // the trials in the mean cycles
    const std::vector<Eigen::MatrixXd> sampleCycles =
        meanChannelCycles(model, in, channelKinds(reference, model.translationJoint, vertical), body, averaged);
    if (options.fullBody)
        detail::fitFullBody(model,
                            {sampleCycles, analysis.emotionTrials, !emotion.actors.empty(),
                             analysis.separation.sources.count(), (analysis.separation.weights.array() >= 0).all()},
                            options);
    // After the full-body fit, which may rewrite the mean cycles the range is widened to.
    model.jointRange = detail::recordedJointRange(model, averaged);
    flexionCalibration(model, in);
    return model;
}

}  // namespace anechoic
