// The plausibility report of a synthesised walk (plausibility.hpp).
#include "plausibility.hpp"

#include "detail/joint_range.hpp"

#include "anatomy.hpp"
#include "gait_cycles.hpp"
#include "joint_roles.hpp"
#include "portable_math.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace anechoic {
namespace {

constexpr double kStanceBandMetres = 0.03;
constexpr double kQuietSeconds = 0.08;  // swings shorter than this are the foot bouncing in the band
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// sorted[floor(q (n - 1))], as walk-measure.mjs takes percentiles.
double percentile(std::vector<double> values, double q) {
    if (values.empty()) return kNaN;
    std::sort(values.begin(), values.end());
    return values[static_cast<std::size_t>(std::floor(q * (values.size() - 1)))];
}

double horizontal(const Eigen::Vector3d& v, int up) {
    Eigen::Vector3d h = v;
    h[up] = 0;
    return h.norm();
}

// Per frame, the height of each foot's lowest point, and which point it is.
struct Lowest {
    std::array<std::vector<double>, 2> height;
    std::array<std::vector<int>, 2> point;
};
Lowest lowestPoints(const FootTracks& feet, int up) {
    Lowest out;
    for (int s = 0; s < 2; ++s) {
        out.height[s].assign(feet.frames, std::numeric_limits<double>::infinity());
        out.point[s].assign(feet.frames, 0);
        for (std::size_t i = 0; i < feet.points[s].size(); ++i)
            for (int f = 0; f < feet.frames; ++f)
                if (feet.points[s][i][f][up] < out.height[s][f]) {
                    out.height[s][f] = feet.points[s][i][f][up];
                    out.point[s][f] = static_cast<int>(i);
                }
    }
    return out;
}

// Runs of true at least `quiet` long; shorter runs of either value join their neighbours.
std::vector<std::pair<int, int>> runs(std::vector<char> on, int quiet) {
    const int n = static_cast<int>(on.size());
    for (char value : {0, 1})  // close short gaps, then drop short runs
        for (int f = 0; f < n;) {
            int g = f;
            while (g < n && on[g] == on[f]) ++g;
            if (on[f] == value && g - f < quiet && f > 0 && g < n) std::fill(on.begin() + f, on.begin() + g, !value);
            f = g;
        }
    std::vector<std::pair<int, int>> out;
    for (int f = 0; f < n;) {
        int g = f;
        while (g < n && on[g] == on[f]) ++g;
        if (on[f] && g - f >= quiet) out.emplace_back(f, g - 1);
        f = g;
    }
    return out;
}

}  // namespace

GroundContactMeasure measureGroundContact(const FootTracks& feet, int up, double metresPerUnit) {
    if (up < 0 || up > 2 || !(metresPerUnit > 0) || !(feet.frameTime > 0))
        throw std::invalid_argument("plausibility: the vertical axis, the unit and the frame time must be valid");
    for (const auto& side : feet.points)
        if (side.empty()) throw std::invalid_argument("plausibility: a foot has no points");
    GroundContactMeasure m;
    m.frames = feet.frames;
    if (feet.frames < 3) throw std::invalid_argument("plausibility: a walk of fewer than 3 frames");
    const Lowest low = lowestPoints(feet, up);
    std::vector<double> heights(feet.frames);
    for (int f = 0; f < feet.frames; ++f) heights[f] = std::min(low.height[0][f], low.height[1][f]);
    const double ground = percentile(heights, 0.05);
    const double band = kStanceBandMetres / metresPerUnit;
    std::array<std::vector<char>, 2> on{{std::vector<char>(feet.frames), std::vector<char>(feet.frames)}};
    std::vector<double> slips;
    for (int f = 0; f < feet.frames; ++f) {
        m.penetration = std::max(m.penetration, (ground - heights[f]) * metresPerUnit);
        for (int s = 0; s < 2; ++s)
            if (low.height[s][f] - ground <= band) {
                on[s][f] = 1;
                ++m.stanceFrames[s];
            }
        const int s = low.height[0][f] <= low.height[1][f] ? 0 : 1;
        if (!on[s][f] || f == 0 || f == feet.frames - 1) continue;
        double slowest = std::numeric_limits<double>::infinity();
        for (const std::vector<Eigen::Vector3d>& track : feet.points[s]) {
            if (track[f][up] - ground > band) continue;
            slowest = std::min(slowest, horizontal(track[f + 1] - track[f - 1], up) / (2 * feet.frameTime));
        }
        slips.push_back(slowest * metresPerUnit);
    }
    m.slipMedian = percentile(slips, 0.5);
    m.slip90 = percentile(slips, 0.9);
    m.balance = static_cast<double>(std::min(m.stanceFrames[0], m.stanceFrames[1])) /
                std::max({1, m.stanceFrames[0], m.stanceFrames[1]});
    return m;
}

StepMeasure measureSteps(const FootTracks& feet, int up, double metresPerUnit, double walkingSpeed) {
    if (feet.frames < 3 || !(feet.frameTime > 0) || !(metresPerUnit > 0))
        throw std::invalid_argument("plausibility: steps need 3 frames or more, a frame time and a unit");
    const Lowest low = lowestPoints(feet, up);
    std::vector<double> heights(feet.frames);
    for (int f = 0; f < feet.frames; ++f) heights[f] = std::min(low.height[0][f], low.height[1][f]);
    const double ground = percentile(heights, 0.05);
    const double slow = std::max(0.25 * walkingSpeed, 0.05) / metresPerUnit;
    const int quiet = std::max(1, static_cast<int>(std::round(kQuietSeconds / feet.frameTime)));
    StepMeasure out;
    for (int s = 0; s < 2; ++s) {
        std::vector<char> planted(feet.frames, 0);
        for (int f = 0; f < feet.frames; ++f) {
            const int a = std::max(0, f - 1), b = std::min(feet.frames - 1, f + 1);
            for (const std::vector<Eigen::Vector3d>& track : feet.points[s])
                if (horizontal(track[b] - track[a], up) / ((b - a) * feet.frameTime) < slow) planted[f] = 1;
        }
        for (const auto& [first, last] : runs(planted, quiet)) {
            Footprint print{first, last, Eigen::Vector3d::Zero()};
            for (int f = first; f <= last; ++f)
                for (const std::vector<Eigen::Vector3d>& track : feet.points[s]) print.centre += track[f];
            print.centre /= static_cast<double>((last - first + 1) * feet.points[s].size());
            if (!out.footprints[s].empty()) {
                double peak = -std::numeric_limits<double>::infinity();
                for (int f = out.footprints[s].back().last + 1; f < first; ++f)
                    peak = std::max(peak, low.height[s][f] - ground);
                out.swingPeaks[s].push_back(peak);
            }
            out.footprints[s].push_back(print);
        }
    }
    return out;
}

FootTracks footTracksOf(const Motion& walk, const std::array<std::vector<FootPoint>, 2>& feet,
                        PositionChannels convention) {
    return footTracksOf(sampleSkeleton(walk, convention), walk, feet);
}

FootTracks footTracksOf(const SkeletonTrack& track, const Motion& walk,
                        const std::array<std::vector<FootPoint>, 2>& feet) {
    FootTracks out;
    out.frames = track.frameCount;
    out.frameTime = walk.frameTime;
    for (int s = 0; s < 2; ++s)
        for (const FootPoint& p : feet[s]) {
            std::vector<Eigen::Vector3d> positions(track.frameCount);
            for (int f = 0; f < track.frameCount; ++f) {
                positions[f] = track.position(f, p.joint);
                if (p.endSite >= 0) positions[f] += track.rotation(f, p.joint) * walk.endSites[p.endSite].offset;
            }
            out.points[s].push_back(std::move(positions));
        }
    return out;
}

std::array<std::vector<FootPoint>, 2> footPointsOf(const Motion& walk) {
    const JointRoles roles = findJointRoles(walk);
    std::array<std::vector<FootPoint>, 2> feet;
    for (int side = 0; side < 2; ++side) {
        for (BodyRole role : {side ? BodyRole::AnkleR : BodyRole::AnkleL, side ? BodyRole::ToeR : BodyRole::ToeL}) {
            if (!roles.has(role)) continue;
            feet[side].push_back({roles[role], -1, 0});
            for (std::size_t e = 0; e < walk.endSites.size(); ++e)
                if (walk.endSites[e].parent == roles[role]) feet[side].push_back({roles[role], static_cast<int>(e), 0});
        }
        if (feet[side].empty())
            throw std::invalid_argument(std::string("plausibility: no ") + (side ? "right" : "left") +
                                        " ankle or toe joint found");
    }
    return feet;
}

const char* gradeName(Grade grade) {
    switch (grade) {
        case Grade::Green:
            return "green";
        case Grade::Amber:
            return "amber";
        default:
            return "red";
    }
}

namespace {

std::string format(const char* pattern, double a, double b = 0, double c = 0, double d = 0) {
    char text[256];
    std::snprintf(text, sizeof text, pattern, a, b, c, d);
    return text;
}

Grade atMost(double value, double green, double amber) {
    if (!(value == value)) return Grade::Red;
    return value <= green ? Grade::Green : value <= amber ? Grade::Amber : Grade::Red;
}
Grade atLeast(double value, double green, double amber) {
    if (!(value == value)) return Grade::Red;
    return value >= green ? Grade::Green : value >= amber ? Grade::Amber : Grade::Red;
}
Grade worse(Grade a, Grade b) { return static_cast<int>(a) >= static_cast<int>(b) ? a : b; }
double ratio(double a, double b) { return std::max(a, b) > 0 ? std::min(a, b) / std::max(a, b) : kNaN; }

// The walk and what it is measured against.
struct WalkUnderTest {
    FootTracks feet;
    std::vector<const double*> frames;  // channel values per frame
    double speed = 0;                   // the carrier's horizontal speed, m/s
};

// Per style (neutral first): the recorded cycles' stride (m) and speed (m/s), lowest and highest;
// for a model file without them, the mean stride from the carrier's per-cycle displacement.
struct DataRange {
    double strideLow, strideHigh, speedLow, speedHigh;
};
std::vector<DataRange> dataRanges(const SynthesisModel& m, double metresPerUnit) {
    const Joint& carrier = m.skeleton.joints[m.translationJoint];
    std::vector<DataRange> out;
    for (const StyleTables& t : m.perStyle) {
        if (t.strideRange[1] > 0 && t.speedRange[1] > 0) {
            out.push_back({t.strideRange[0] * metresPerUnit, t.strideRange[1] * metresPerUnit,
                           t.speedRange[0] * metresPerUnit, t.speedRange[1] * metresPerUnit});
            continue;
        }
        Eigen::Vector3d d = Eigen::Vector3d::Zero();
        for (std::size_t c = 0; c < carrier.channels.size(); ++c)
            if (!isRotation(carrier.channels[c]))
                d[channelAxis(carrier.channels[c])] = t.channelDisplacement[carrier.firstChannel + c];
        const double stride = horizontal(d, m.ground.verticalAxis) * metresPerUnit;
        out.push_back({stride, stride, stride / t.cycleSeconds, stride / t.cycleSeconds});
    }
    return out;
}

// Styles (0 = neutral) whose blend weight is at least 0.25, else the heaviest one.
std::vector<int> nearestStyles(const Eigen::VectorXd& e) {
    std::vector<double> w{1.0 - e.sum()};
    for (int k = 0; k < e.size(); ++k) w.push_back(e[k]);
    std::vector<int> out;
    for (std::size_t s = 0; s < w.size(); ++s)
        if (w[s] >= 0.25) out.push_back(static_cast<int>(s));
    if (out.empty()) out.push_back(static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin()));
    return out;
}

// Joints whose rotation leaves the recorded range by more than 10% of its span (at least 1 degree)
// in a component of its rotation vector about the joint's reference (detail/joint_range.hpp).
std::vector<RangeExcursion> rangeExcursions(const SynthesisModel& m, const RangeOfMotion& motion,
                                            const std::vector<const double*>& frames) {
    const std::vector<bool>& checked = motion.checked;
    const std::vector<Eigen::Quaterniond>& reference = motion.reference;
    const Eigen::MatrixXd& range = motion.range;
    std::vector<RangeExcursion> out;
    for (std::size_t j = 0; j < m.skeleton.joints.size(); ++j) {
        if (!checked[j]) continue;
        const Joint& joint = m.skeleton.joints[j];
        std::array<double, 3> furthest{{0, 0, 0}}, value{{0, 0, 0}};
        for (const double* frame : frames) {
            const Eigen::Vector3d v = detail::rotationAboutReference(joint, reference[j], frame);
            for (int a = 0; a < 3; ++a) {
                const double outside = std::max(v[a] - range(j, 3 + a), range(j, a) - v[a]);
                if (outside > furthest[a]) {
                    furthest[a] = outside;
                    value[a] = v[a];
                }
            }
        }
        for (int a = 0; a < 3; ++a) {
            const double low = range(j, a), high = range(j, 3 + a), span = high - low;
            if (furthest[a] <= std::max(0.1 * span, 1.0)) continue;
            out.push_back(
                {joint.name, std::string(1, "xyz"[a]), value[a], low, high, furthest[a] / std::max(span, 1.0)});
        }
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.beyond > b.beyond; });
    return out;
}

void contactChecks(PlausibilityReport& r) {
    const GroundContactMeasure& c = r.contact;
    const double cm = 100;
    r.checks.push_back({"slip", worse(atMost(c.slipMedian, 0.03, 0.06), atMost(c.slip90, 0.30, 0.60)),
                        format("stance feet slip %.1f cm/s median, %.0f cm/s at the 90th percentile (%.2f / %.2f "
                               "leg lengths/s; green up to 3 and 30 cm/s)",
                               cm * c.slipMedian, cm * c.slip90, c.slipMedian / r.legLength, c.slip90 / r.legLength)});
    r.checks.push_back({"penetration", atMost(c.penetration, 0.01, 0.02),
                        format("feet go at most %.1f cm below the ground (green up to 1 cm)", cm * c.penetration)});
    const double lowest = r.swingPeak;
    if (std::isinf(lowest))
        r.checks.push_back({"clearance", Grade::Red, "no complete swing of either foot"});
    else
        r.checks.push_back({"clearance", atLeast(lowest / r.legLength, 0.03, 0.015),
                            format("every swing lifts the foot at least %.1f cm (%.3f leg lengths; green from 0.03)",
                                   cm * lowest, lowest / r.legLength)});
    r.checks.push_back({"stance symmetry", atLeast(c.balance, 0.8, 0.6),
                        format("left and right feet in stance %.0f and %.0f frames (balance %.2f; green from 0.8)",
                               c.stanceFrames[0], c.stanceFrames[1], c.balance)});
    const double steps = ratio(r.stepLength[0], r.stepLength[1]);
    if (!(steps == steps))
        r.checks.push_back({"step symmetry", Grade::Red, "fewer than one step of each foot"});
    else
        r.checks.push_back({"step symmetry", atLeast(steps, 0.8, 0.6),
                            format("left and right steps %.0f and %.0f cm (ratio %.2f; green from 0.8)",
                                   cm * r.stepLength[0], cm * r.stepLength[1], steps)});
}

Grade withinRange(double value, double low, double high) {
    if (!(value == value)) return Grade::Red;
    if (value >= low / 1.1 && value <= high * 1.1) return Grade::Green;
    if (value >= low / 1.25 && value <= high * 1.25) return Grade::Amber;
    return Grade::Red;
}

void dataChecks(PlausibilityReport& r) {
    std::string styles;
    for (const std::string& s : r.nearestStyles) styles += (styles.empty() ? "" : ", ") + s;
    const std::string of = " of the recorded " + styles + " cycles";
    r.checks.push_back({"stride", withinRange(r.stride, r.dataStrideLow, r.dataStrideHigh),
                        format("stride %.2f m against %.2f-%.2f m", r.stride, r.dataStrideLow, r.dataStrideHigh) + of});
    r.checks.push_back({"speed", withinRange(r.speed, r.dataSpeedLow, r.dataSpeedHigh),
                        format("speed %.2f m/s against %.2f-%.2f m/s", r.speed, r.dataSpeedLow, r.dataSpeedHigh) + of});
    // Model files written before SynthesisModel::jointRange have only the styles' mean cycles.
    const std::string range = r.rangeOfRecordings ? "the recorded range" : "the range of the styles' mean cycles";
    if (r.outsideRange.empty()) {
        r.checks.push_back({"range", Grade::Green, "every joint within " + range + " (+10%)"});
        return;
    }
    const RangeExcursion& w = r.outsideRange.front();
    std::string reason = std::to_string(r.outsideRange.size()) + " joint rotation" +
                         (r.outsideRange.size() > 1 ? "s" : "") + " outside " + range + " (+10%); most: " + w.joint +
                         format(" turns %.0f deg about ", w.value) + w.axis +
                         format(" from its mean pose, against %.0f..%.0f deg (%.0f%% of the span beyond)", w.low,
                                w.high, 100 * w.beyond);
    reason += r.extrapolating ? " - the sliders extrapolate beyond the data" : " with every weight within [0, 1]";
    // Leaving the data is allowed (issue #15, item 4): told, not called implausible.
    r.checks.push_back({"range", Grade::Amber, reason});
}

PlausibilityReport report(const Synthesizer& synthesizer, const Eigen::VectorXd& e, const WalkUnderTest& walk) {
    const SynthesisModel& m = synthesizer.model();
    PlausibilityReport r;
    if (!m.ground.available)
        throw std::invalid_argument(
            "plausibility: the model has no ground contact (its feet were not found), so its walks cannot be measured");
    r.metresPerUnit = inferUnitScale(m.ground.legLength);
    r.legLength = m.ground.legLength * r.metresPerUnit;
    const int up = m.ground.verticalAxis;
    r.contact = measureGroundContact(walk.feet, up, r.metresPerUnit);
    r.speed = walk.speed;
    r.steps = measureSteps(walk.feet, up, r.metresPerUnit, walk.speed);
    std::vector<double> strides;
    r.swingPeak = std::numeric_limits<double>::infinity();
    for (int s = 0; s < 2; ++s) {
        const std::vector<Footprint>& prints = r.steps.footprints[s];
        for (std::size_t i = 1; i < prints.size(); ++i)
            strides.push_back(horizontal(prints[i].centre - prints[i - 1].centre, up) * r.metresPerUnit);
        for (double peak : r.steps.swingPeaks[s]) r.swingPeak = std::min(r.swingPeak, peak * r.metresPerUnit);
        std::vector<double> steps;
        const std::vector<Footprint>& other = r.steps.footprints[1 - s];
        for (const Footprint& print : prints) {
            const auto before =
                std::find_if(other.rbegin(), other.rend(), [&](const Footprint& o) { return o.first < print.first; });
            if (before != other.rend())
                steps.push_back(horizontal(print.centre - before->centre, up) * r.metresPerUnit);
        }
        r.stepLength[s] = percentile(steps, 0.5);
    }
    r.stride = percentile(strides, 0.5);
    const std::vector<DataRange> data = dataRanges(m, r.metresPerUnit);
    r.dataStrideLow = r.dataSpeedLow = std::numeric_limits<double>::infinity();
    r.dataStrideHigh = r.dataSpeedHigh = 0;
    for (int s : nearestStyles(e)) {
        r.nearestStyles.push_back(s == 0 ? m.neutral : m.styles[s - 1]);
        r.dataStrideLow = std::min(r.dataStrideLow, data[s].strideLow);
        r.dataStrideHigh = std::max(r.dataStrideHigh, data[s].strideHigh);
        r.dataSpeedLow = std::min(r.dataSpeedLow, data[s].speedLow);
        r.dataSpeedHigh = std::max(r.dataSpeedHigh, data[s].speedHigh);
    }
    r.extrapolating = e.sum() > 1 + 1e-9 || (e.array() < -1e-9).any() || (e.array() > 1 + 1e-9).any();
    r.outsideRange = rangeExcursions(m, synthesizer.rangeOfMotion(), walk.frames);
    r.rangeOfRecordings = synthesizer.rangeOfMotion().recorded;
    contactChecks(r);
    dataChecks(r);
    for (const PlausibilityCheck& c : r.checks) r.grade = worse(r.grade, c.grade);
    for (const PlausibilityCheck& c : r.checks)
        if (c.grade == r.grade && r.grade != Grade::Green) r.summary += (r.summary.empty() ? "" : "; ") + c.reason;
    if (r.grade == Grade::Green) r.summary = "a plausible walk: every check is green";
    return r;
}

PositionChannels conventionOf(const SynthesisModel& m) {
    return m.positionsReplaceOffsets ? PositionChannels::ReplaceOffset : PositionChannels::AddToOffset;
}

}  // namespace

PlausibilityReport plausibilityReport(const Synthesizer& synthesizer, const Eigen::VectorXd& e, const Motion& walk) {
    const SynthesisModel& m = synthesizer.model();
    if (walk.channelCount != m.channelCount())
        throw std::invalid_argument("plausibility: the walk is not on the model's skeleton");
    WalkUnderTest w;
    const SkeletonTrack track = sampleSkeleton(walk, conventionOf(m));
    w.feet = footTracksOf(track, walk, m.ground.feet);
    for (int f = 0; f < walk.frameCount; ++f) w.frames.push_back(walk.frame(f));
    const Eigen::Vector3d travel =
        track.position(track.frameCount - 1, m.translationJoint) - track.position(0, m.translationJoint);
    const double seconds = (walk.frameCount - 1) * walk.frameTime;
    w.speed =
        seconds > 0 ? horizontal(travel, m.ground.verticalAxis) * inferUnitScale(m.ground.legLength) / seconds : kNaN;
    return report(synthesizer, e, w);
}

ReportedCycle reportedCycle(const Synthesizer& synthesizer, const Eigen::VectorXd& e, int framesPerCycle) {
    if (framesPerCycle < 3 || framesPerCycle > 100000)
        throw std::invalid_argument("synthesis: frames per cycle must be 3..100000 (got " +
                                    std::to_string(framesPerCycle) + ")");
    const SynthesisModel& m = synthesizer.model();
    const BlendedStyle b = synthesizer.blend(e);
    // One cycle and the next cycle's first frame (the travel per cycle).
    Motion cycle = m.skeleton;
    cycle.frameCount = framesPerCycle + 1;
    cycle.frameTime = b.cycleSeconds / framesPerCycle;
    cycle.frames.assign(static_cast<std::size_t>(cycle.frameCount) * cycle.channelCount, 0.0);
    for (int f = 0; f <= framesPerCycle; ++f)
        synthesizer.pose(b, static_cast<double>(f) / framesPerCycle, cycle.frame(f));
    const SkeletonTrack track = sampleSkeleton(cycle, conventionOf(m));
    ReportedCycle out;
    out.points = jointAndEndSitePositions(track, cycle);
    out.points.resize(static_cast<std::size_t>(framesPerCycle) * m.pointCount() * 3);
    if (!m.ground.available)
        throw std::invalid_argument(
            "plausibility: the model has no ground contact (its feet were not found), so its walks cannot be measured");
    // The cycle walked three times: poses repeat, the body moves on by the travel per cycle.
    const FootTracks one = footTracksOf(track, cycle, m.ground.feet);
    WalkUnderTest w;
    w.feet.frames = 3 * framesPerCycle;
    w.feet.frameTime = cycle.frameTime;
    for (int s = 0; s < 2; ++s)
        for (const std::vector<Eigen::Vector3d>& p : one.points[s]) {
            const Eigen::Vector3d travel = p[framesPerCycle] - p[0];
            std::vector<Eigen::Vector3d> walked;
            for (int c = 0; c < 3; ++c)
                for (int f = 0; f < framesPerCycle; ++f) walked.push_back(p[f] + c * travel);
            w.feet.points[s].push_back(std::move(walked));
        }
    for (int f = 0; f < framesPerCycle; ++f) w.frames.push_back(cycle.frame(f));
    const Eigen::Vector3d travel =
        track.position(framesPerCycle, m.translationJoint) - track.position(0, m.translationJoint);
    w.speed = horizontal(travel, m.ground.verticalAxis) * inferUnitScale(m.ground.legLength) / b.cycleSeconds;
    out.report = report(synthesizer, e, w);
    return out;
}

std::string plausibilityJson(const PlausibilityReport& r) {
    const auto number = [](double v) {
        return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
    };
    nlohmann::ordered_json j;
    j["grade"] = gradeName(r.grade);
    j["summary"] = r.summary;
    j["checks"] = nlohmann::ordered_json::array();
    for (const PlausibilityCheck& c : r.checks)
        j["checks"].push_back({{"name", c.name}, {"grade", gradeName(c.grade)}, {"reason", c.reason}});
    j["slip"] = {{"median", number(100 * r.contact.slipMedian)}, {"p90", number(100 * r.contact.slip90)}};
    j["slipLegs"] = {{"median", number(r.contact.slipMedian / r.legLength)},
                     {"p90", number(r.contact.slip90 / r.legLength)}};
    j["penetration"] = number(100 * r.contact.penetration);
    j["balance"] = number(r.contact.balance);
    j["stanceFrames"] = {r.contact.stanceFrames[0], r.contact.stanceFrames[1]};
    j["stepLength"] = {number(100 * r.stepLength[0]), number(100 * r.stepLength[1])};
    j["swingPeak"] = number(100 * r.swingPeak);
    j["stride"] = number(r.stride);
    j["speed"] = number(r.speed);
    j["legLength"] = number(r.legLength);
    j["data"] = {{"styles", r.nearestStyles},
                 {"stride", {number(r.dataStrideLow), number(r.dataStrideHigh)}},
                 {"speed", {number(r.dataSpeedLow), number(r.dataSpeedHigh)}}};
    j["extrapolating"] = r.extrapolating;
    j["rangeOf"] = r.rangeOfRecordings ? "recordings" : "mean cycles";
    j["outsideRange"] = nlohmann::ordered_json::array();
    for (const RangeExcursion& x : r.outsideRange)
        j["outsideRange"].push_back({{"joint", x.joint},
                                     {"axis", x.axis},
                                     {"value", x.value},
                                     {"low", x.low},
                                     {"high", x.high},
                                     {"beyond", x.beyond}});
    return j.dump();
}

}  // namespace anechoic
