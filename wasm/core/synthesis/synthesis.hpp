// Whole-body synthesis of emotional walking from a fitted analysis (Omlor & Giese 2007, Eq. 8-9).
//
// For a slider vector e (one value per non-neutral style, any real: blends and exaggerations),
// every per-style quantity Q of the model is Q(e) = Q_neutral + sum_k e_k (Q_k - Q_neutral):
//   - the modelled DoFs (flexions of the analysis): each style's trajectory
//     f_d(φ) = mean_d + sum_j a_dj s_j(φP - τ_dj), with the style's weights a and delays τ fitted
//     together to its mean reconstructed cycle and s_j the learned sources (closed-form Fourier
//     series), blended linearly (model files without per-style weights: a = a_0 + C e_k);
//   - every BVH channel of the reference skeleton: a style's mean gait cycle (rotation channels
//     unwrapped before averaging), held as a Fourier series in the phase φ in [0, 1) (0 = right-foot
//     contact, as the gait stage cuts cycles);
//   - position channels of the joint that carries the body (the root, or the first joint below
//     roots whose channels never change, like Bandai's dummy joint_Root): per-cycle displacement
//     (the stride) plus a periodic residual;
//   - the cycle duration.
// Ground contact, per blend: the carrier's height is set so that the foot nearest the ground
// touches it at the height its points had when planted in the reference trial, and its
// horizontal path follows the planted foot (root velocity = - the stance foot's velocity
// relative to the root, weighted across double support), so a cycle travels the stride the
// legs make (or, with ground.keepDataStride, rescaled to the data's stride). The blend samples one cycle to tabulate
// the correction; a pose interpolates it (a few additions), so it stays closed-form and cheap. A pose at phase φ: the
// base pose from the blended channel cycles, then for each modelled flexion the carrying joint is turned about the
// parent segment's flexion axis (anatomy.hpp's frames of the reference trial) by f_d(φ) + calibration_d(φ) - (flexion
// of the base pose), and the new local rotation is written back in that joint's own channel order (euler.hpp). Cost: a
// few microseconds.
#pragma once

#include "analysis.hpp"
#include "anatomy.hpp"
#include "dataset.hpp"
#include "emotion_model.hpp"
#include "motion.hpp"
#include "separation.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

namespace anechoic {

// A modelled DoF as synthesis applies it.
struct SynthesisDof {
    DegreeOfFreedom dof;
    AngleJointFrames frames;  // of the reference trial
    bool applied = false;     // false: the DoF keeps its base-pose value (reason in the model's notes)
};

// A point of a foot that can touch the ground: a joint or one of its end sites.
struct FootPoint {
    int joint = -1;
    int endSite = -1;  // index into the skeleton's end sites; -1 = the joint itself
    double plantedHeight =
        0;  // its height along the vertical axis when planted (5th percentile over the reference trial)
};

struct GroundContact {
    bool available = false;                      // false: the carrier travels at constant speed (feet not known)
    int verticalAxis = 1;                        // the file axis that points up
    double legLength = 0;                        // hip -> knee -> ankle of the reference trial, file units
    std::array<std::vector<FootPoint>, 2> feet;  // left, right: ankle, toe and their end sites
    // false (default): a cycle travels as far as the synthesised legs step, so the planted foot
    // stays put. true: it travels the data's mean stride, and the feet slide by the difference
    // (the sparse emotion model's legs need not step exactly the style's recorded stride).
    bool keepDataStride = false;
    // true (default): stance feet are locked where they were planted by a two-bone leg IK (and
    // swing feet clear the ground), a stance foot keeps the base pose's (the mean cycles') world
    // orientation, flat, against the modelled hip and knee (BlendedStyle::footFlat), at the price of
    // hip and knee flexions moving off the model's values (one-hot walks keep VAF >= 0.96, issue
    // #15). false: free feet (CLI --free-feet). A run-time option, not in the model file. A share
    // link carries the lock's effect on its walk (Synthesizer::lockEffect, shareLock): the lock's
    // stance decisions are thresholds of the model and move under the link's lossy packing.
    bool lockFeet = true;
};

// Hip, knee and ankle joints of one leg, each with three distinct rotation channels and the parent
// of the next; valid() false when the skeleton's leg is not such a chain (no foot lock then).
struct LegChain {
    int hip = -1, knee = -1, ankle = -1;
    // The knee's flexion axis in the hip joint's local frame (the model's knee-flexion DoF frames),
    // when known: the lock then bends the knee about it only, as a hinge. Zero: about the plane of
    // thigh and shank, which on a nearly straight leg also twists the knee.
    Eigen::Vector3d hingeInHip = Eigen::Vector3d::Zero();
    // With a hinge: the knee-flexion DoF (index into the model's dofs) and the straightest knee the
    // lock may make (degrees of that DoF; the lowest of the styles' trajectories): reaching for a
    // planted foot, the lock otherwise bent Bandai's knees backwards by up to 27°.
    int kneeDof = -1;
    AngleJoint kneeAngle = AngleJoint::KneeL;
    AngleJointFrames kneeFrames;
    double straightest = -360;
    bool valid() const { return ankle >= 0; }
};

// What the model holds for one style (neutral or a slider's); every table blends linearly in e.
struct StyleTables {
    Eigen::VectorXd delays;  // features (dof * sources + source), in samples of sources.period
    // features: the weights fitted together with `delays` to the style's mean reconstructed cycle,
    // which the style's trajectories use. Empty in model files written before them: a_0 + C e_k
    // then (the regression's mean weights, which paired with these delays missed the mean cycle:
    // the 195-walk demo's neutral knee swung to 77° against the recordings' 64°).
    Eigen::VectorXd weights;
    Eigen::VectorXd dofMeans;  // dofs
    // channelCount x (harmonics + 1) complex Fourier coefficients c_k of the style's mean cycle of
    // every channel: value = Re c_0 + 2 Re sum_k c_k e^{2 pi i k φ}.
    Eigen::MatrixXcd channelCycles;
    Eigen::VectorXd channelDisplacement;  // per channel, per cycle (0 except the carrier's positions)
    double cycleSeconds = 0;              // mean cycle duration (s)
    int cyclesAveraged = 0;               // gait cycles in the means
    // The recorded cycles' spread (lowest, highest over the style's kept cycles): the carrier's
    // horizontal travel per cycle (file units, scaled to the model's body like the mean stride) and
    // its speed (units/s). {0, 0} in model files written before it (the mean stands for both).
    std::array<double, 2> strideRange{{0, 0}}, speedRange{{0, 0}};
    // dofs x (harmonics + 1) Fourier coefficients of (flexion of the style's base pose in the
    // reference trial's segment frames) - (the style's mean measured flexion cycle). The dataset
    // measures each trial in its own frames (the pelvis' up is that trial's mean posture), so the
    // same angle differs between the two by a style-dependent offset; adding it to the model's
    // value makes the synthesised walk, measured like the data, show the model's flexion.
    Eigen::MatrixXcd flexionCalibration;
};

// The full-body anechoic model (issue #15, item 2): rows of X are the three components of every
// joint's rotation vector (degrees) relative to its mean pose, for every joint with three distinct
// rotation channels, from the same heading-free cycles as the mean channel cycles; fitted with the
// analysis's number of sources and sign constraint, with an emotion model of its own on its
// weights (Eq. 8-9; its gamma is reported). Each style's rotation channel cycles are then the
// model's trajectory for that style (weights and delays fitted to its mean reconstructed cycle).
struct FullBodySummary {
    bool fitted = false;
    int sources = 0;
    int samples = 0;                // rows = samples x dofs
    std::vector<std::string> dofs;  // "<joint>.rx", "<joint>.ry", "<joint>.rz"
    std::vector<double> vafPerDof;  // of the separation's reconstruction, per DoF over the samples
    double vaf = 0;                 // over all rows
    double gamma = 0;               // of its emotion model
};

struct SynthesisModel {
    // Reference skeleton: joints, offsets, channel layout, end sites of one trial (no frames).
    Motion skeleton;
    std::string referenceTrial;
    // 0: the skeleton is the reference trial's; n > 0: its bone offsets (joints and end sites)
    // are the mean over n trials with the reference's joints and channels.
    int skeletonTrials = 0;
    bool positionsReplaceOffsets = false;  // how non-root position channels combine with OFFSET
    int translationJoint = 0;              // the joint whose position channels carry the body (see above)
    GroundContact ground;
    std::string neutral;
    std::vector<std::string> styles;  // non-neutral: one slider each, the order of e
    std::vector<SynthesisDof> dofs;
    SourceSignals sources;
    Eigen::VectorXd neutralWeights;  // a_0, features = dofs * sources (feature = dof * sources + source)
    Eigen::MatrixXd styleEffects;    // C, features x styles
    // One entry per style: neutral first, then `styles` (the order of e).
    std::vector<StyleTables> perStyle;
    int harmonics = 0;
    // Preprocessing the model was fitted with (for the model file and the report).
    int samples = 0;
    std::string cycleSelection;
    double vaf = 0;
    FullBodySummary fullBody;
    // The recorded range of motion, joints x 6: the lowest (columns 0-2) and the highest (3-5)
    // component of each joint's rotation vector (degrees) about its reference rotation
    // (detail/joint_range.hpp) over the frames of every kept gait cycle of every style that went
    // into the mean cycles; zero rows for the joints not checked (the carrier, those above it, and
    // joints without rotation channels). The plausibility report's range; empty in model files
    // written before it (the styles' mean cycles, which span less, stand for it).
    Eigen::MatrixXd jointRange;
    std::vector<std::string> notes;

    int styleCount() const { return static_cast<int>(styles.size()); }
    int channelCount() const { return skeleton.channelCount; }
    // The point count of pointPositions: joints, then end sites.
    int pointCount() const { return static_cast<int>(skeleton.joints.size() + skeleton.endSites.size()); }
};

struct SynthesisOptions {
    int referenceTrial = -1;  // index into the trials; -1 = the first usable neutral trial
    int harmonics = 20;       // of the channel mean cycles (capped below samples / 2)
    // The skeleton of the walk: the reference trial's, or bone offsets averaged over every usable
    // trial with its joint names, hierarchy and channels (root translations and foot heights then
    // scale to the mean body's leg length).
    bool meanSkeleton = false;
    // The full-body model (FullBodySummary) drives every joint's rotation; false: the rotations
    // follow each style's mean cycles (only the modelled flexions follow the analysis's model).
    // Off by default (CLI: --full-body): the extra fit costs seconds of CPU per model, and on the
    // Bandai walks its foot rotations make the stance feet slip more at the 90th percentile
    // (docs/synthesis.md).
    bool fullBody = false;
    // Its fit (sources and positive come from the analysis).
    int fullBodyRestarts = 1;
    int fullBodyIterations = 100;
    std::uint64_t fullBodySeed = 1;
    int fullBodyThreads = 1;  // native only; the result is identical for any value
};

// Throws std::invalid_argument when the analysis has no emotion model, was fitted on whole clips
// (not periodic), `trials` is not the list it was run on, the reference trial is unusable, or a
// style has no trial with the reference skeleton's joints and channel layout.
SynthesisModel buildSynthesisModel(const AnalysisResult& analysis, const std::vector<TrialInput>& trials,
                                   const SynthesisOptions& options = {});

// The plausibility report's range of motion, fixed by the model (detail/joint_range.hpp): per
// joint whether it is checked, its reference rotation (its mean pose) and the range of its rotation
// vector about it (joints x 6: lowest x, y, z, highest x, y, z; degrees).
struct RangeOfMotion {
    std::vector<bool> checked;
    std::vector<Eigen::Quaterniond> reference;
    Eigen::MatrixXd range;
    bool recorded = false;  // the model's jointRange; false: the styles' mean cycles' (older files)
};

// Everything that depends on e, blended once; poses at any phase are then cheap.
struct BlendedStyle {
    Eigen::VectorXd styleValues;
    // Column c = the Fourier coefficients of channel c (harmonics + 1 rows, contiguous).
    Eigen::MatrixXcd channelCoefficients;
    Eigen::VectorXd displacement;  // per channel, per cycle
    // Ground contact: added to the carrier's position channel of axis a (column a), at phases
    // i / rows (rows = 0 when the model has no ground contact), interpolated periodically.
    Eigen::MatrixXd groundCorrection;
    // Stance feet locked (detail/foot_lock.hpp): per sample (phases i / rows), the world offsets of
    // the left then the right ankle, then the world turns of the left then the right foot (12
    // columns, footLockTable); rows = 0 without ground contact or leg chains.
    Eigen::MatrixXd footLock;
    // Per sample (phases i / rows), left and right: how far (0..1) the foot keeps its base pose's
    // world orientation against the modelled hip and knee (1 in stance, 0 in swing; ground_contact.cpp).
    Eigen::MatrixXd footFlat;
    // What footFlat and footLock change, per sample (phases i / rows), in each of
    // Synthesizer::lockChannels() (degrees): a blend computes them at the samples, keeps this and
    // drops them, so a pose adds the interpolated change to its free legs. Interpolating the leg IK's
    // input instead (the offsets) made a near-straight knee snap between samples (6.4 cm within
    // 1/512 of the demo's neutral cycle). Another model's (shareLock) may stand in for it.
    Eigen::MatrixXd lockEffect;
    // Column d = coefficients of DoF d's modelled trajectory (bandLimit + 1 rows, mean in row 0).
    Eigen::MatrixXcd dofCoefficients;
    Eigen::MatrixXcd flexionCalibration;  // column d: DoF d's calibration (harmonics + 1 rows)
    Eigen::VectorXd weights;              // the styles' weights blended (older model files: a_0 + C e)
    Eigen::VectorXd delays;               // features
    double cycleSeconds = 0;
};

class Synthesizer {
public:
    explicit Synthesizer(SynthesisModel model);
    const SynthesisModel& model() const { return model_; }

    // Throws std::invalid_argument when e has the wrong length or is not finite.
    BlendedStyle blend(const Eigen::VectorXd& styleValues) const;

    // The rotation channels of each leg's hip, knee and ankle (left, then right): what the foot lock
    // and the flat stance foot change.
    const std::vector<int>& lockChannels() const { return lockChannels_; }
    // What the plausibility report checks the joints against (computed once per model).
    const RangeOfMotion& rangeOfMotion() const { return rangeOfMotion_; }
    // What the flat stance foot and the foot lock change in `style`'s poses (its lockEffect: per
    // sample, phases i / kGroundSamples, the change of each of lockChannels(), degrees); 0 rows
    // without a lock.
    Eigen::MatrixXd lockEffect(const BlendedStyle& style) const;
    // From now on blend(e) for exactly these style values uses `effect` (another model's
    // lockEffect for them, e.g. a share link's sender's, on the same skeleton) as its own: the
    // lock's stance decisions are thresholds, so a slightly different model (the link's lossy
    // packing) can plant a foot one sample later, which the leg IK turns into centimetres; the
    // effect adds to the free legs linearly. Throws std::invalid_argument for a table of the
    // wrong shape or values that are not finite.
    void shareLock(const Eigen::VectorXd& styleValues, const Eigen::MatrixXd& effect);

    // Channel values of the frame at `cycles` cycles from the start (any real >= 0; the
    // fractional part is the phase): writes channelCount values.
    void pose(const BlendedStyle& style, double cycles, double* channels) const;
    // The modelled value of DoF d at phase φ (degrees), as the data measure it.
    double dofValue(const BlendedStyle& style, int dof, double phase) const;
    // The flexion the pose gets in the reference trial's segment frames: dofValue + calibration.
    double flexionTarget(const BlendedStyle& style, int dof, double phase) const;

    // One cycle, framesPerCycle frames at phases k / framesPerCycle: frames x pointCount x 3
    // (joints then end sites), the root travelling one stride over the cycle.
    std::vector<double> pointPositions(const Eigen::VectorXd& styleValues, int framesPerCycle) const;
    // `cycles` cycles at `fps` on the reference skeleton (frames cover [0, cycles x duration]);
    // both within synthesisLimits(), else std::invalid_argument naming the range.
    Motion motion(const Eigen::VectorXd& styleValues, double cycles, double fps) const;
    double cycleSeconds(const Eigen::VectorXd& styleValues) const;
    // Displacement of the carrier per cycle, in its channels' axes (x, y, z): with ground contact
    // the stride the legs make (unless ground.keepDataStride), else the data's mean stride.
    Eigen::Vector3d stride(const Eigen::VectorXd& styleValues) const;

private:
    void forwardKinematics(const double* channels, std::vector<Eigen::Quaterniond>& rotations,
                           std::vector<Eigen::Vector3d>* positions, int fromJoint) const;
    void applyGroundContact(BlendedStyle& style) const;
    void applyFootLock(BlendedStyle& style) const;
    // freeLegs (optional): receives lockChannels() before the flat stance foot and the lock.
    void setFlexions(const BlendedStyle& style, double phase, const std::complex<double>* powers, double* channels,
                     double* freeLegs) const;
    void pose(const BlendedStyle& style, double cycles, double* channels, double* freeLegs) const;
    // footFlat and footLock sampled into lockEffect (at the kGroundSamples phases), then dropped;
    // `poses`, `freeLegs`: footPointsOverCycle's of the style without the lock, if at hand.
    void applyLockEffect(BlendedStyle& style, std::vector<double>* poses = nullptr,
                         const std::vector<double>* freeLegs = nullptr) const;
    void applyFootFlat(BlendedStyle& style) const;
    // Each foot's points (ground.feet) in world space over one cycle of `style`, at phases i / M for
    // i = 0..M (M = kGroundSamples; M is the next cycle's start, one stride on); `carrierTravel`, if
    // given, gets the carrier's displacement from sample 0 to M.
    // `poses` (optional): the channels of samples 0..M-1 (row-major); `freeLegs`: their
    // lockChannels() before the flat stance foot.
    std::vector<std::array<std::vector<Eigen::Vector3d>, 2>> footPointsOverCycle(
        const BlendedStyle& style, Eigen::Vector3d* carrierTravel = nullptr, std::vector<double>* poses = nullptr,
        std::vector<double>* freeLegs = nullptr) const;
    void lockFeet(const BlendedStyle& style, double phase, double* channels) const;
    // Style `style`'s (0 = neutral) modelled trajectories: dofs x (bandLimit + 1) coefficients, its
    // DoF means in column 0.
    Eigen::MatrixXcd styleTrajectories(int style) const;
    Eigen::Vector3d translationOf(int joint, const double* channels) const;

    SynthesisModel model_;
    std::vector<int> rootPositionAxis_;                // per channel: the carrier's position axis 0..2, or -1
    std::array<int, 3> carrierChannel_{{-1, -1, -1}};  // per axis: the carrier's position channel, or -1
    std::vector<int> dofOrder_;                        // applied DoFs by child joint (parents first)
    std::array<LegChain, 2> legs_;                     // hip, knee, ankle of the left and right leg
    std::array<bool, 2> keepFoot_{{false, false}};     // the foot keeps its base-pose orientation (setFlexions)
    std::vector<int> lockChannels_;
    RangeOfMotion rangeOfMotion_;
    Eigen::VectorXd sharedStyle_;  // shareLock's style values (size 0: none) and effect
    Eigen::MatrixXd sharedEffect_;
};

// The ranges of a saved synthesised walk, the one copy that the CLI's parser and the page's inputs
// (through the limits() binding) read; Synthesizer::motion refuses others. 50 cycles are about a
// minute of walking; 10 fps still gives about ten frames a cycle; 240 fps is the fastest common
// motion-capture rate.
struct SynthesisLimits {
    double minCycles = 1, maxCycles = 50, defaultCycles = 4;
    double minFps = 10, maxFps = 240, defaultFps = 60;
};
constexpr SynthesisLimits synthesisLimits() { return {}; }

// BVH text of a synthesised walk (writeBvh), readable by readBvh and three.js BVHLoader.
std::string synthesisBvh(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, double cycles, double fps);
// CSV of 3-D joint and end-site positions per frame: header "frame,time,<point>_x,<point>_y,<point>_z,...".
std::string synthesisPointsCsv(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, double cycles,
                               double fps);

// The slider vector from "style=value" pairs (unlisted styles 0); throws naming an unknown style.
Eigen::VectorXd styleValuesFrom(const SynthesisModel& model, const std::vector<std::pair<std::string, double>>& values);

}  // namespace anechoic
