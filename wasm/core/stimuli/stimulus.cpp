#include "stimulus.hpp"

#include "bvh.hpp"
#include "joint_roles.hpp"
#include "portable_math.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace anechoic {
namespace {

using portable::kDegree;
using portable::PortableRandom;
using Grid3 = std::array<std::int64_t, 3>;

// Independent random streams of one stimulus seed.
enum Stream : std::uint64_t { kSpatial = 1, kPhase = 2, kLifetime = 3, kNoise = 4 };

std::int64_t toGrid(double v, double step) { return static_cast<std::int64_t>(std::nearbyint(v / step)); }

// The walker's joints, body-relative (the travel of the carrier removed) in the walker's frame.
class WalkerSampler {
public:
    WalkerSampler(const Synthesizer& synthesizer, const StimulusSpec& spec, double startCycles)
        : synth_(synthesizer), frame_(synthesizer.model().skeleton), c0_(startCycles) {
        std::vector<std::pair<std::string, double>> values(spec.style.begin(), spec.style.end());
        style_ = synth_.blend(styleValuesFrom(synth_.model(), values));
        frame_.frameCount = 1;
        frame_.frames.assign(frame_.channelCount, 0.0);
        positions_.resize(frame_.joints.size());
        rotations_.resize(frame_.joints.size());
        const int up = synth_.model().ground.verticalAxis;
        up_ = (up >= 0 && up < 3) ? up : 1;
        // Forward: the horizontal travel of one cycle (the axis after `up` when it does not travel).
        const Eigen::Vector3d start = rawJoint(c0_, synth_.model().translationJoint);
        travel_ = rawJoint(c0_ + 1, synth_.model().translationJoint) - start;
        Eigen::Vector3d forward = travel_;
        forward[up_] = 0;
        const double norm = std::sqrt(forward.dot(forward));
        if (norm > 1e-9 * (1 + std::sqrt(travel_.dot(travel_)))) {
            forward /= norm;
        } else {
            forward.setZero();
            forward[(up_ + 2) % 3] = 1;
        }
        Eigen::Vector3d upVector = Eigen::Vector3d::Zero();
        upVector[up_] = 1;
        basis_.row(0) = cross(upVector, forward).transpose();
        basis_.row(1) = upVector.transpose();
        basis_.row(2) = forward.transpose();
        forwardTravel_ = basis_.row(2).dot(travel_);
    }

    double cycleSeconds() const { return style_.cycleSeconds; }
    // Travel along z (walker frame, grid steps) from the start to `cycles`.
    std::int64_t travelAt(double cycles) const { return toGrid(forwardTravel_ * (cycles - c0_), kPositionGrid); }

    // Joint positions at `cycles`, rounded to the grid: the one step whose last bits may differ
    // between builds (libm trig in the synthesis); everything after is exact arithmetic.
    void sample(double cycles, const std::vector<int>& joints, std::vector<Grid3>& out) {
        poseAt(cycles);
        const Eigen::Vector3d shift = travel_ * (cycles - c0_);
        out.resize(joints.size());
        for (std::size_t i = 0; i < joints.size(); ++i) {
            const Eigen::Vector3d p = positions_[joints[i]] - shift;
            for (int a = 0; a < 3; ++a) {
                const double v = basis_(a, 0) * p[0] + basis_(a, 1) * p[1] + basis_(a, 2) * p[2];
                out[i][a] = toGrid(v, kPositionGrid);
            }
        }
    }

private:
    static Eigen::Vector3d cross(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
        return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    }
    void poseAt(double cycles) {
        synth_.pose(style_, cycles, frame_.frames.data());
        forwardKinematics(frame_, 0, synth_.model().positionsReplaceOffsets, positions_.data(), rotations_.data());
    }
    Eigen::Vector3d rawJoint(double cycles, int joint) {
        poseAt(cycles);
        return positions_[joint];
    }

    const Synthesizer& synth_;
    BlendedStyle style_;
    Motion frame_;
    std::vector<Eigen::Vector3d> positions_;
    std::vector<Eigen::Quaterniond> rotations_;
    double c0_;
    int up_ = 1;
    Eigen::Vector3d travel_;
    Eigen::Matrix3d basis_;  // rows: walker x (left), y (up), z (forward) in file axes
    double forwardTravel_ = 0;
};

std::vector<BodyRole> roleList(std::initializer_list<BodyRole> roles) { return roles; }

const std::vector<BodyRole>& johanssonRoles() {
    using R = BodyRole;
    static const std::vector<BodyRole> roles =
        roleList({R::Head, R::ShoulderL, R::ShoulderR, R::ElbowL, R::ElbowR, R::WristL, R::WristR, R::HipL, R::HipR,
                  R::KneeL, R::KneeR, R::AnkleL, R::AnkleR});
    return roles;
}

const std::vector<BodyRole>& trojeRoles() {
    using R = BodyRole;
    static const std::vector<BodyRole> roles =
        roleList({R::Head, R::Neck, R::ShoulderL, R::ShoulderR, R::ElbowL, R::ElbowR, R::WristL, R::WristR, R::Pelvis,
                  R::HipL, R::HipR, R::KneeL, R::KneeR, R::AnkleL, R::AnkleR});
    return roles;
}

// The limb segments limited-lifetime dots are placed on (Beintema & Lappe 2002: the limbs of the
// stick figure), kept when both ends are dots of the set.
const std::vector<std::pair<BodyRole, BodyRole>>& limbSegments() {
    using R = BodyRole;
    static const std::vector<std::pair<BodyRole, BodyRole>> segments = {
        {R::ShoulderL, R::ElbowL}, {R::ElbowL, R::WristL}, {R::ShoulderR, R::ElbowR}, {R::ElbowR, R::WristR},
        {R::HipL, R::KneeL},       {R::KneeL, R::AnkleL},  {R::HipR, R::KneeR},       {R::KneeR, R::AnkleR}};
    return segments;
}

struct Camera {
    double right[3], up[3], back[3];
    double facingCos, facingSin;
    bool perspective = false;
    double scale = 0;     // orthographic: px per grid step; perspective: focal length in px
    double distance = 0;  // perspective: camera to walker centre, grid steps
    double cx = 0, cy = 0;
};

double pixelsFor(double value, SizeUnit unit, const StimulusSpec& s) {
    if (unit == SizeUnit::Pixels) return value;
    const double half = 0.5 * value * kDegree;
    return 2 * s.viewingDistanceCm * portable::portableSin(half) / portable::portableCos(half) * s.pixelsPerCm;
}

Camera makeCamera(const StimulusSpec& s, std::int64_t heightSteps, double heightPx) {
    Camera c;
    const double a = s.azimuthDeg * kDegree, e = s.elevationDeg * kDegree, f = s.facingDeg * kDegree;
    const double ca = portable::portableCos(a), sa = portable::portableSin(a);
    const double ce = portable::portableCos(e), se = portable::portableSin(e);
    const double b[3] = {sa * ce, se, ca * ce}, r[3] = {ca, 0, -sa};
    for (int i = 0; i < 3; ++i) {
        c.back[i] = b[i];
        c.right[i] = r[i];
    }
    c.up[0] = b[1] * r[2] - b[2] * r[1];
    c.up[1] = b[2] * r[0] - b[0] * r[2];
    c.up[2] = b[0] * r[1] - b[1] * r[0];
    c.facingCos = portable::portableCos(f);
    c.facingSin = portable::portableSin(f);
    c.cx = 0.5 * s.width;
    c.cy = 0.5 * s.height;
    const double height = static_cast<double>(std::max<std::int64_t>(heightSteps, 1));
    c.perspective = s.projection == Projection::Perspective;
    if (!c.perspective) {
        c.scale = heightPx / height;
    } else {
        const double half = 0.5 * s.fieldOfViewDeg * kDegree;
        c.scale = 0.5 * s.height * portable::portableCos(half) / portable::portableSin(half);
        c.distance = c.scale * height / heightPx;
    }
    return c;
}

void project(const Camera& c, const std::int64_t* p, std::int64_t* out) {
    const double x = static_cast<double>(p[0]), y = static_cast<double>(p[1]), z = static_cast<double>(p[2]);
    // The walker turned by the facing direction about the vertical, then seen by the camera.
    const double w[3] = {c.facingCos * x + c.facingSin * z, y, -c.facingSin * x + c.facingCos * z};
    const double xc = c.right[0] * w[0] + c.right[1] * w[1] + c.right[2] * w[2];
    const double yc = c.up[0] * w[0] + c.up[1] * w[1] + c.up[2] * w[2];
    double sx = c.scale * xc, sy = c.scale * yc;
    if (c.perspective) {
        const double depth = c.distance - (c.back[0] * w[0] + c.back[1] * w[1] + c.back[2] * w[2]);
        if (!(depth > 1e-6 * c.distance))
            throw std::invalid_argument(
                "perspective: a dot is at or behind the camera; lower walkerHeight or widen fieldOfViewDeg");
        sx /= depth;
        sy /= depth;
    }
    out[0] = toGrid(c.cx + sx, kScreenGrid);
    out[1] = toGrid(c.cy - sy, kScreenGrid);
}

std::string fixed(std::int64_t v, int decimals) {
    std::string digits = std::to_string(v < 0 ? -v : v);
    if (static_cast<int>(digits.size()) <= decimals)
        digits.insert(0, static_cast<std::size_t>(decimals + 1) - digits.size(), '0');
    digits.insert(digits.size() - decimals, ".");
    return v < 0 ? "-" + digits : digits;
}

}  // namespace

std::vector<int> stimulusDotJoints(const SynthesisModel& model, const StimulusSpec& spec,
                                   std::vector<std::string>& labels) {
    const Motion& skeleton = model.skeleton;
    labels.clear();
    std::vector<int> joints;
    if (spec.dotSet == DotSet::AllJoints) {
        // Every joint with a place of its own: not at its parent's position, not a dummy above the carrier.
        std::vector<bool> aboveCarrier(skeleton.joints.size(), false);
        for (int j = skeleton.joints[model.translationJoint].parent; j >= 0; j = skeleton.joints[j].parent)
            aboveCarrier[j] = true;
        for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
            const Joint& joint = skeleton.joints[j];
            if (aboveCarrier[j] || (joint.parent >= 0 && joint.offset.isZero(0.0))) continue;
            joints.push_back(static_cast<int>(j));
            labels.push_back(joint.name);
        }
        return joints;
    }
    std::vector<BodyRole> roles;
    if (spec.dotSet == DotSet::Johansson13) roles = johanssonRoles();
    if (spec.dotSet == DotSet::Troje15) roles = trojeRoles();
    for (const std::string& name : spec.customDots) {
        BodyRole role;
        if (!roleFromName(name, role)) throw std::invalid_argument("customDots: '" + name + "' is not a role name");
        if (std::find(roles.begin(), roles.end(), role) != roles.end())
            throw std::invalid_argument("customDots: '" + name + "' is listed twice");
        roles.push_back(role);
    }
    const JointRoles found = findJointRoles(skeleton);
    const std::string missing = missingRolesMessage(found, skeleton, roles);
    if (!missing.empty()) throw std::invalid_argument(std::string(dotSetName(spec.dotSet)) + " dots: " + missing);
    for (BodyRole role : roles) {
        joints.push_back(found[role]);
        labels.push_back(roleName(role));
    }
    return joints;
}

namespace {

struct Timing {
    int frames = 0;
    double c0 = 0, speed = 1, fps = 1, cycleSeconds = 1;
    double cyclesAt(int k) const { return c0 + speed * (static_cast<double>(k) / fps) / cycleSeconds; }
};

// Walker joints at every frame's time shifted by `phase` cycles, centred: frames x joints.
std::vector<Grid3> trajectory(WalkerSampler& walker, const Timing& t, const std::vector<int>& joints, double phase,
                              const Grid3& centre) {
    std::vector<Grid3> out, one;
    out.reserve(static_cast<std::size_t>(t.frames) * joints.size());
    for (int k = 0; k < t.frames; ++k) {
        walker.sample(t.cyclesAt(k) + phase, joints, one);
        for (Grid3& p : one) {
            for (int a = 0; a < 3; ++a) p[a] -= centre[a];
            out.push_back(p);
        }
    }
    return out;
}

// Limited-lifetime dots in columns first.. of st (already listed in st.dots): each lives
// lifetimeFrames frames at a random place on a random limb segment, then is reborn elsewhere.
void fillLifetimeDots(Stimulus& st, const StimulusSpec& spec, const std::vector<Grid3>& walker,
                      const std::vector<std::string>& walkerLabels, std::size_t first) {
    std::vector<std::pair<int, int>> ends;
    for (const auto& [a, b] : limbSegments()) {
        const auto ia = std::find(walkerLabels.begin(), walkerLabels.end(), roleName(a));
        const auto ib = std::find(walkerLabels.begin(), walkerLabels.end(), roleName(b));
        if (ia == walkerLabels.end() || ib == walkerLabels.end()) continue;
        ends.emplace_back(static_cast<int>(ia - walkerLabels.begin()), static_cast<int>(ib - walkerLabels.begin()));
        st.segmentLabels.push_back(std::string(roleName(a)) + "-" + roleName(b));
    }
    if (ends.empty())
        throw std::invalid_argument("lifetimeDots: the dot set has no limb segment (shoulder-elbow, ...)");
    const std::size_t W = walkerLabels.size(), N = static_cast<std::size_t>(spec.lifetimeDots), D = st.dots.size();
    const int L = spec.lifetimeFrames;
    PortableRandom random(portable::mixSeed(spec.seed, kLifetime));
    // Ages start staggered so that rebirths are spread over the frames, not simultaneous.
    std::vector<int> age(N), segment(N, 0), life(N, 0);
    std::vector<double> along(N, 0);
    for (std::size_t i = 0; i < N; ++i) age[i] = std::min(L - 1, static_cast<int>(random.uniform() * L));
    const double segments = static_cast<double>(ends.size());
    for (int k = 0; k < st.frameCount; ++k) {
        for (std::size_t i = 0; i < N; ++i) {
            if (k == 0 || (k + age[i]) % L == 0) {
                if (k > 0) ++life[i];
                segment[i] = std::min(static_cast<int>(ends.size()) - 1, static_cast<int>(random.uniform() * segments));
                along[i] = random.uniform();
            }
            const Grid3& a = walker[k * W + ends[segment[i]].first];
            const Grid3& b = walker[k * W + ends[segment[i]].second];
            const std::size_t cell = static_cast<std::size_t>(k) * D + first + i;
            for (int c = 0; c < 3; ++c)
                st.position[cell * 3 + c] =
                    a[c] + static_cast<std::int64_t>(std::nearbyint(along[i] * static_cast<double>(b[c] - a[c])));
            st.life[cell] = life[i];
            st.segment[cell] = segment[i];
            st.along[cell] = along[i];
        }
    }
}

}  // namespace

namespace {

// A trajectory moved by a whole number of grid steps so that its mean lands on `target`.
Grid3 offsetTo(const std::vector<Grid3>& traj, std::size_t stride, std::size_t column, int frames,
               const double target[3]) {
    Grid3 sum = {0, 0, 0};
    for (int k = 0; k < frames; ++k)
        for (int a = 0; a < 3; ++a) sum[a] += traj[k * stride + column][a];
    Grid3 offset;
    for (int a = 0; a < 3; ++a)
        offset[a] = static_cast<std::int64_t>(std::nearbyint(target[a] - static_cast<double>(sum[a]) / frames));
    return offset;
}

void writeColumn(Stimulus& st, std::size_t dot, const std::vector<Grid3>& traj, std::size_t stride, std::size_t column,
                 const Grid3& offset) {
    const std::size_t D = st.dots.size();
    for (int k = 0; k < st.frameCount; ++k)
        for (int a = 0; a < 3; ++a)
            st.position[(static_cast<std::size_t>(k) * D + dot) * 3 + a] = traj[k * stride + column][a] + offset[a];
}

// The mannequin: every joint below the carrier (a dummy root above it would not move with the
// body), sampled like the dots and centred on the same box, so a dot's joint is at the dot.
void fillBody(Stimulus& st, const SynthesisModel& model, WalkerSampler& walker, const Timing& t,
              const std::vector<int>& dotJoints, const Grid3& centre) {
    const Motion& skeleton = model.skeleton;
    std::vector<bool> aboveCarrier(skeleton.joints.size(), false);
    for (int j = skeleton.joints[model.translationJoint].parent; j >= 0; j = skeleton.joints[j].parent)
        aboveCarrier[j] = true;
    std::vector<int> joints, indexOf(skeleton.joints.size(), -1);
    StimulusBody& body = st.body;
    for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
        if (aboveCarrier[j]) continue;
        indexOf[j] = static_cast<int>(joints.size());
        joints.push_back(static_cast<int>(j));
        body.jointNames.push_back(skeleton.joints[j].name);
        const int parent = skeleton.joints[j].parent;
        body.parents.push_back(parent >= 0 ? indexOf[parent] : -1);
    }
    for (int j : dotJoints) body.dotJoint.push_back(indexOf[j]);
    const std::vector<Grid3> traj = trajectory(walker, t, joints, 0, centre);
    body.position.reserve(traj.size() * 3);
    for (const Grid3& p : traj) body.position.insert(body.position.end(), p.begin(), p.end());
}

}  // namespace

Stimulus computeStimulus(const Synthesizer& synthesizer, const StimulusSpec& spec, const StimulusLimits& limits) {
    validateSpec(spec, limits);
    std::vector<std::string> labels;
    const std::vector<int> joints = stimulusDotJoints(synthesizer.model(), spec, labels);
    WalkerSampler walker(synthesizer, spec, spec.startPhase);
    Timing t{0, spec.startPhase, spec.speed, spec.fps, walker.cycleSeconds()};
    if (!(t.cycleSeconds > 0)) throw std::invalid_argument("the model's walk has no cycle duration");
    const double seconds =
        spec.durationUnit == DurationUnit::Cycles ? spec.duration * t.cycleSeconds / spec.speed : spec.duration;
    const double frames = std::max(1.0, std::nearbyint(seconds * spec.fps));
    if (frames > limits.maxFramesPerStimulus)
        throw std::invalid_argument("duration x fps = " + std::to_string(static_cast<long long>(frames)) +
                                    " frames, more than " + std::to_string(limits.maxFramesPerStimulus));
    t.frames = static_cast<int>(frames);
    Stimulus st;
    st.frameCount = t.frames;
    st.fps = spec.fps;
    st.cycleSeconds = t.cycleSeconds;
    st.durationSeconds = frames / spec.fps;
    st.walkerHeightPx = pixelsFor(spec.walkerHeight, spec.walkerHeightUnit, spec);
    st.dotSizePx = pixelsFor(spec.dotSize, spec.dotSizeUnit, spec);

    const std::size_t W = joints.size();
    std::vector<Grid3> base = trajectory(walker, t, joints, 0, {0, 0, 0});
    Grid3 low = base[0], high = base[0], centre;
    for (const Grid3& p : base)
        for (int a = 0; a < 3; ++a) low[a] = std::min(low[a], p[a]), high[a] = std::max(high[a], p[a]);
    for (int a = 0; a < 3; ++a) {
        centre[a] = (low[a] + high[a]) / 2;
        st.boxMin[a] = low[a] - centre[a];
        st.boxMax[a] = high[a] - centre[a];
    }
    for (Grid3& p : base)
        for (int a = 0; a < 3; ++a) p[a] -= centre[a];

    // The dots, with every random choice drawn in a fixed order from its own stream.
    PortableRandom phaseRandom(portable::mixSeed(spec.seed, kPhase));
    PortableRandom spatialRandom(portable::mixSeed(spec.seed, kSpatial));
    PortableRandom noiseRandom(portable::mixSeed(spec.seed, kNoise));
    const bool lifetime = spec.lifetimeDots > 0;
    if (!lifetime)
        for (std::size_t d = 0; d < W; ++d)
            st.dots.push_back(
                {DotKind::Walker, labels[d], static_cast<int>(d), spec.phaseScramble ? phaseRandom.uniform() : 0.0});
    else
        for (int i = 0; i < spec.lifetimeDots; ++i) st.dots.push_back({DotKind::Lifetime, "lifetime", -1, 0.0});
    const std::size_t firstNoise = st.dots.size();
    std::vector<std::array<double, 3>> anchors;
    for (int j = 0; j < spec.noiseDots; ++j) {
        const int source = std::min(static_cast<int>(W) - 1, static_cast<int>(noiseRandom.uniform() * W));
        const double phase = spec.noisePhase ? noiseRandom.uniform() : 0.0;
        std::array<double, 3> anchor;
        for (int a = 0; a < 3; ++a) {
            const double mid = 0.5 * static_cast<double>(st.boxMin[a] + st.boxMax[a]);
            const double half = 0.5 * static_cast<double>(st.boxMax[a] - st.boxMin[a]) * spec.noiseRegion[a];
            anchor[a] = mid + noiseRandom.uniform(-1.0, 1.0) * half;
        }
        anchors.push_back(anchor);
        st.dots.push_back({DotKind::Noise, "noise:" + labels[source], source, phase});
    }
    const std::size_t D = st.dots.size();
    if (D > static_cast<std::size_t>(limits.maxDots)) throw std::invalid_argument("more dots than maxDots");
    const std::size_t cells = static_cast<std::size_t>(t.frames) * D;
    st.position.assign(cells * 3, 0);
    st.life.assign(cells, 0);
    st.segment.assign(cells, -1);
    st.along.assign(cells, 0.0);

    for (std::size_t d = 0; d < D; ++d) {
        const StimulusDot& dot = st.dots[d];
        if (dot.kind == DotKind::Lifetime) continue;
        std::vector<Grid3> shifted;
        const bool own = dot.phase != 0.0;
        if (own) shifted = trajectory(walker, t, {joints[dot.source]}, dot.phase, centre);
        const std::vector<Grid3>& traj = own ? shifted : base;
        const std::size_t stride = own ? 1 : W, column = own ? 0 : static_cast<std::size_t>(dot.source);
        Grid3 offset = {0, 0, 0};
        if (dot.kind == DotKind::Walker && spec.spatialScramble) {
            double target[3];
            for (int a = 0; a < 3; ++a)
                target[a] = spatialRandom.uniform(static_cast<double>(st.boxMin[a]), static_cast<double>(st.boxMax[a]));
            offset = offsetTo(traj, stride, column, t.frames, target);
        } else if (dot.kind == DotKind::Noise) {
            offset = offsetTo(traj, stride, column, t.frames, anchors[d - firstNoise].data());
        }
        writeColumn(st, d, traj, stride, column, offset);
    }
    if (lifetime) fillLifetimeDots(st, spec, base, labels, 0);

    if (spec.display == StimulusDisplay::Mannequin) fillBody(st, synthesizer.model(), walker, t, joints, centre);

    const double middle = 0.5 * (t.cyclesAt(0) + t.cyclesAt(t.frames - 1));
    const std::size_t B = st.body.jointNames.size();
    for (int k = 0; k < t.frames; ++k) {
        const std::int64_t travel = spec.translating ? walker.travelAt(t.cyclesAt(k)) - walker.travelAt(middle) : 0;
        // The same travel, mirroring and inversion for the dots and the body.
        auto place = [&](std::int64_t* p, bool travels) {
            if (travels) p[2] += travel;
            if (spec.mirrored) p[0] = -p[0];
            if (spec.inverted) p[1] = -p[1];
        };
        for (std::size_t d = 0; d < D; ++d)  // noise dots stay in their region
            place(&st.position[(static_cast<std::size_t>(k) * D + d) * 3], st.dots[d].kind != DotKind::Noise);
        for (std::size_t j = 0; j < B; ++j) place(&st.body.position[(static_cast<std::size_t>(k) * B + j) * 3], true);
    }
    const Camera camera = makeCamera(spec, st.boxMax[1] - st.boxMin[1], st.walkerHeightPx);
    st.screen.assign(cells * 2, 0);
    for (std::size_t cell = 0; cell < cells; ++cell) project(camera, &st.position[cell * 3], &st.screen[cell * 2]);
    return st;
}

StimulusView stimulusView(const Stimulus& st, const StimulusSpec& spec) {
    const Camera c = makeCamera(spec, st.boxMax[1] - st.boxMin[1], st.walkerHeightPx);
    // How far each point is in front of the walker's centre, towards the camera (grid steps).
    const std::vector<std::int64_t>& points = st.body.position.empty() ? st.position : st.body.position;
    double nearest = -INFINITY, farthest = INFINITY;
    for (std::size_t i = 0; i + 2 < points.size(); i += 3) {
        const double x = static_cast<double>(points[i]), y = static_cast<double>(points[i + 1]);
        const double z = static_cast<double>(points[i + 2]);
        const double w[3] = {c.facingCos * x + c.facingSin * z, y, -c.facingSin * x + c.facingCos * z};
        const double towards = c.back[0] * w[0] + c.back[1] * w[1] + c.back[2] * w[2];
        nearest = std::max(nearest, towards);
        farthest = std::min(farthest, towards);
    }
    if (!(nearest >= farthest)) nearest = farthest = 0;
    // The body reaches past its joints by its radii (under a tenth of its height).
    const double margin = 0.25 * static_cast<double>(std::max<std::int64_t>(st.boxMax[1] - st.boxMin[1], 1));
    // Orthographic: any distance in front of the nearest point gives the same image.
    const double distance = c.perspective ? c.distance : nearest + 2 * margin;
    double nearPlane = distance - nearest - margin, farPlane = distance - farthest + margin;
    if (c.perspective) nearPlane = std::max(nearPlane, 0.25 * (distance - nearest));
    StimulusView v{};
    const double facing[3][3] = {{c.facingCos, 0, c.facingSin}, {0, 1, 0}, {-c.facingSin, 0, c.facingCos}};
    const double* rows[3] = {c.right, c.up, c.back};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            v.view[j * 4 + i] = rows[i][0] * facing[0][j] + rows[i][1] * facing[1][j] + rows[i][2] * facing[2][j];
    v.view[14] = -distance * kPositionGrid;
    v.view[15] = 1;
    v.nearPlane = nearPlane * kPositionGrid;
    v.farPlane = farPlane * kPositionGrid;
    const double n = v.nearPlane, f = v.farPlane;
    // Pixels per file unit (orthographic) or the focal length in px (perspective).
    const double scale = c.perspective ? c.scale : c.scale / kPositionGrid;
    v.projection[0] = 2 * scale / spec.width;
    v.projection[5] = 2 * scale / spec.height;
    if (c.perspective) {
        v.projection[10] = -(f + n) / (f - n);
        v.projection[11] = -1;
        v.projection[14] = -2 * f * n / (f - n);
    } else {
        v.projection[10] = -2 / (f - n);
        v.projection[14] = -(f + n) / (f - n);
        v.projection[15] = 1;
    }
    return v;
}

std::string stimulusCsv(const Stimulus& st, const std::string& id, const StimulusSpec& spec) {
    static const char* const kinds[] = {"walker", "lifetime", "noise"};
    std::string out = "# anechoic-lab stimulus " + id + ": " + std::to_string(st.frameCount) + " frames at " +
                      fixed(toGrid(st.fps, 1e-6), 6) +
                      " fps; x,y,z: walker frame (x left, y up, z forward) in file units;" +
                      " screen_x,screen_y: px from the top-left of " + std::to_string(spec.width) + "x" +
                      std::to_string(spec.height) + "\n" + "frame,time_s,dot,kind,label,life,x,y,z,screen_x,screen_y\n";
    const std::size_t D = st.dots.size();
    out.reserve(out.size() + static_cast<std::size_t>(st.frameCount) * D * 72);
    for (int k = 0; k < st.frameCount; ++k) {
        const std::string time = std::to_string(k) + "," + fixed(toGrid(static_cast<double>(k) / st.fps, 1e-9), 9);
        for (std::size_t d = 0; d < D; ++d) {
            const std::size_t cell = static_cast<std::size_t>(k) * D + d;
            const StimulusDot& dot = st.dots[d];
            out += time;
            out += ',' + std::to_string(d) + ',' + kinds[static_cast<int>(dot.kind)] + ',';
            out += dot.kind == DotKind::Lifetime ? st.segmentLabels[st.segment[cell]] : dot.label;
            out += ',' + std::to_string(st.life[cell]);
            for (int a = 0; a < 3; ++a) out += ',' + fixed(st.position[cell * 3 + a], 4);
            for (int a = 0; a < 2; ++a) out += ',' + fixed(st.screen[cell * 2 + a], 4);
            out += '\n';
        }
    }
    return out;
}

std::string stimulusBvh(const Synthesizer& synthesizer, const StimulusSpec& spec, const Stimulus& st) {
    std::vector<std::pair<std::string, double>> values(spec.style.begin(), spec.style.end());
    const BlendedStyle style = synthesizer.blend(styleValuesFrom(synthesizer.model(), values));
    Motion motion = synthesizer.model().skeleton;
    motion.frameCount = st.frameCount;
    motion.frameTime = 1.0 / st.fps;
    motion.frames.assign(static_cast<std::size_t>(st.frameCount) * motion.channelCount, 0.0);
    for (int k = 0; k < st.frameCount; ++k)
        synthesizer.pose(style, spec.startPhase + spec.speed * (k / st.fps) / st.cycleSeconds, motion.frame(k));
    return writeBvh(motion);
}

}  // namespace anechoic
