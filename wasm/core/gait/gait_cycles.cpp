#include "gait_cycles.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace anechoic {
namespace {

using Vec = Eigen::Vector3d;

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
double percentile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(q * (v.size() - 1))];
}

// Frames where one foot is planted: its ankle or toe is near its own lowest height and
// nearly still. Heights along `up`, speeds horizontal, both relative to the leg length.
std::vector<char> footContact(const SkeletonTrack& t, const Vec& up, double legLength,
                              std::initializer_list<int> points) {
    const int n = t.frameCount;
    std::vector<char> contact(n, 0);
    for (int joint : points) {
        if (joint < 0) continue;
        std::vector<double> height(n), speed(n);
        for (int f = 0; f < n; ++f) {
            height[f] = t.position(f, joint).dot(up);
            const int a = std::max(0, f - 1), b = std::min(n - 1, f + 1);
            Vec v = (t.position(b, joint) - t.position(a, joint)) / ((b - a) * t.frameTime);
            v -= v.dot(up) * up;
            speed[f] = v.norm();
        }
        const double floor = percentile(height, 0.05);
        for (int f = 0; f < n; ++f)
            if (height[f] - floor < 0.08 * legLength && speed[f] < 0.5 * legLength) contact[f] = 1;
    }
    return contact;
}

// Removes gaps and contact runs shorter than `minFrames` (marker jitter, not steps). Gaps first:
// a contact broken up by noise is one contact, not pieces that vanish and leave one long gap.
void debounce(std::vector<char>& c, int minFrames) {
    for (char value : {char(0), char(1)}) {
        std::size_t i = 0;
        while (i < c.size()) {
            std::size_t j = i;
            while (j < c.size() && c[j] == c[i]) ++j;
            if (c[i] == value && j - i < static_cast<std::size_t>(minFrames) && i > 0 && j < c.size())
                std::fill(c.begin() + i, c.begin() + j, static_cast<char>(1 - value));
            i = j;
        }
    }
}

std::vector<int> onsets(const std::vector<char>& c) {
    std::vector<int> out;
    for (std::size_t f = 1; f < c.size(); ++f)
        if (c[f] && !c[f - 1]) out.push_back(static_cast<int>(f));
    return out;
}

// Period (frames) of a signal by its autocorrelation, searched within [minLag, maxLag];
// 0 when there is no clear peak.
int dominantPeriod(const std::vector<double>& x, int minLag, int maxLag) {
    const int n = static_cast<int>(x.size());
    double mean = 0;
    for (double v : x) mean += v;
    mean /= n;
    double energy = 0;
    for (double v : x) energy += (v - mean) * (v - mean);
    if (energy <= 0) return 0;
    int best = 0;
    double bestValue = 0.3;  // a weaker correlation is not a rhythm
    for (int lag = std::max(1, minLag); lag <= std::min(maxLag, n - 1); ++lag) {
        double sum = 0;
        for (int t = 0; t + lag < n; ++t) sum += (x[t] - mean) * (x[t + lag] - mean);
        const double r = sum / energy * n / (n - lag);
        if (r > bestValue) {
            bestValue = r;
            best = lag;
        }
    }
    return best;
}

// Maxima of x, one per period, each the largest value within half a period around it.
std::vector<int> periodicMaxima(const std::vector<double>& x, int period) {
    std::vector<int> out;
    const int n = static_cast<int>(x.size()), half = std::max(1, period / 2);
    for (int t = 1; t + 1 < n; ++t) {
        bool isMax = true;
        for (int u = std::max(0, t - half); u <= std::min(n - 1, t + half) && isMax; ++u)
            if (x[u] > x[t] || (x[u] == x[t] && u < t)) isMax = false;
        // A maximum at the clip's edge may be cut off: require half a period of context.
        if (isMax && t >= half / 2 && t + half / 2 < n) out.push_back(t);
    }
    return out;
}

// A clip that loops: its last frame repeats the first (period frameCount - 1), or the step
// from the last frame back to the first is like the steps next to it (period frameCount).
// Judged on hip and knee flexion of both legs; 0 when the clip does not loop.
int loopPeriod(const JointAngles& angles) {
    const int n = angles.frameCount;
    if (n < 4) return 0;
    bool closed = true, open = true;
    for (AngleJoint j : {AngleJoint::HipL, AngleJoint::HipR, AngleJoint::KneeL, AngleJoint::KneeR}) {
        const auto x = [&](int f) { return angles.at(f, j, AngleComponent::Flexion); };
        const double wrap = std::abs(x(0) - x(n - 1));
        const double neighbours = std::max(std::abs(x(1) - x(0)), std::abs(x(n - 1) - x(n - 2)));
        if (wrap > 0.5) closed = false;
        if (wrap > 2.5 * neighbours + 0.5) open = false;
    }
    return closed ? n - 1 : open ? n : 0;
}

std::string format(double v, int digits) {
    std::ostringstream s;
    s.precision(digits);
    s << std::fixed << v;
    return s.str();
}

}  // namespace

const char* cycleMethodName(CycleMethod method) {
    switch (method) {
        case CycleMethod::FootContacts:
            return "foot contacts";
        case CycleMethod::HipFlexionPeriod:
            return "hip flexion periodicity";
        case CycleMethod::LoopingClip:
            return "looping clip";
        case CycleMethod::None:
            break;
    }
    return "none";
}

std::vector<int> GaitAnalysis::keptCycleIndices() const {
    std::vector<int> out;
    for (std::size_t i = 0; i < cycles.size(); ++i)
        if (cycles[i].kept) out.push_back(static_cast<int>(i));
    return out;
}

double inferUnitScale(double legLengthUnits) {
    if (!(legLengthUnits > 0)) return 0;
    const double scale = 0.84 / legLengthUnits;
    for (double unit : {1.0, 0.1, 0.01, 0.001, 0.0254})
        if (std::abs(scale / unit - 1.0) < 0.2) return unit;
    return scale;
}

namespace {

// Contact runs and gaps shorter than this are marker jitter, not steps (see debounce).
constexpr double kDebounceSeconds = 0.08;

// One cycle from the right-foot contact (or the first frame) once around the loop of a clip
// whose last frame runs into its first.
void useLoopingClip(const SkeletonTrack& track, int pelvis, const Vec& up, int period, GaitAnalysis& out) {
    const int n = track.frameCount;
    const double dt = track.frameTime;
    out.method = CycleMethod::LoopingClip;
    out.loopPeriod = period;
    const int start = out.rightContacts.empty() ? 0 : out.rightContacts.front() % period;
    GaitCycle cycle;
    cycle.startFrame = start;
    cycle.endFrame = start + period;
    cycle.duration = period * dt;
    Vec travel = track.position(n - 1, pelvis) - track.position(0, pelvis);
    travel -= travel.dot(up) * up;
    cycle.speed = travel.norm() / ((n - 1) * dt) * out.unitScale;
    for (int l : out.leftContacts) {
        const int unrolled = l < start ? l + period : l;
        if (unrolled > start && unrolled < start + period) cycle.leftContactPhase = double(unrolled - start) / period;
    }
    out.cycles.push_back(cycle);
    out.keptCycles = 1;
    out.cycleDuration = cycle.duration;
    out.cadence = 120.0 / cycle.duration;
    out.speed = cycle.speed;
    out.usable = true;
    out.notes.push_back(
        std::string("the clip loops (") +
        (period == n - 1 ? "its last frame repeats the first" : "its last frame runs on into the first") +
        "): used as one cycle of " + std::to_string(period) + " frames");
}

// The cycles between consecutive starts, each checked for a plausible duration
// (minFrames..maxFrames) and then against the median duration of the plausible ones.
void cutCycles(const SkeletonTrack& track, const std::vector<int>& starts, int pelvis, const Vec& up, int minFrames,
               int maxFrames, const GaitOptions& options, GaitAnalysis& out) {
    const double dt = track.frameTime;
    for (std::size_t i = 0; i + 1 < starts.size(); ++i) {
        GaitCycle cycle;
        cycle.startFrame = starts[i];
        cycle.endFrame = starts[i + 1];
        cycle.duration = (cycle.endFrame - cycle.startFrame) * dt;
        Vec travel = track.position(cycle.endFrame, pelvis) - track.position(cycle.startFrame, pelvis);
        travel -= travel.dot(up) * up;
        cycle.speed = travel.norm() * out.unitScale / cycle.duration;
        for (int l : out.leftContacts)
            if (l > cycle.startFrame && l < cycle.endFrame) {
                cycle.leftContactPhase = double(l - cycle.startFrame) / (cycle.endFrame - cycle.startFrame);
                break;
            }
        if (cycle.endFrame - cycle.startFrame < minFrames || cycle.endFrame - cycle.startFrame > maxFrames) {
            cycle.kept = false;
            cycle.rejection = "duration " + format(cycle.duration, 2) + " s is outside " +
                              format(options.minCycleSeconds, 1) + ".." + format(options.maxCycleSeconds, 1) + " s";
        }
        out.cycles.push_back(cycle);
    }
    std::vector<double> durations;
    for (const GaitCycle& c : out.cycles)
        if (c.kept) durations.push_back(c.duration);
    const double typical = median(durations);
    for (GaitCycle& c : out.cycles) {
        if (c.kept && std::abs(c.duration - typical) > options.maxDurationDeviation * typical) {
            c.kept = false;
            c.rejection = "duration " + format(c.duration, 2) + " s is more than " +
                          format(100 * options.maxDurationDeviation, 0) + "% from the median " + format(typical, 2) +
                          " s";
        }
    }
}

}  // namespace

GaitAnalysis analyseGait(const SkeletonTrack& track, const JointRoles& roles, const JointAngles& angles,
                         const GaitOptions& options) {
    GaitAnalysis out;
    const BodyAxes& body = angles.body;
    const int n = track.frameCount;
    const double dt = track.frameTime;
    out.unitScaleInferred = !(options.unitScale > 0);
    out.unitScale = out.unitScaleInferred ? inferUnitScale(body.legLength) : options.unitScale;
    if (!(dt > 0)) {
        out.reason = "the frame time is not positive";
        return out;
    }
    const int minFrames = std::max(2, static_cast<int>(std::ceil(options.minCycleSeconds / dt)));
    const int maxFrames = static_cast<int>(std::floor(options.maxCycleSeconds / dt));

    std::vector<char> right =
        footContact(track, body.up, body.legLength, {roles[BodyRole::AnkleR], roles[BodyRole::ToeR]});
    std::vector<char> left =
        footContact(track, body.up, body.legLength, {roles[BodyRole::AnkleL], roles[BodyRole::ToeL]});
    const int debounceFrames = std::max(1, static_cast<int>(std::round(kDebounceSeconds / dt)));
    debounce(right, debounceFrames);
    debounce(left, debounceFrames);
    out.rightContacts = onsets(right);
    out.leftContacts = onsets(left);

    std::vector<int> starts = out.rightContacts;
    out.method = CycleMethod::FootContacts;
    if (starts.size() < 2) {
        // Feet never seen planting twice (no floor contact, skating, missing feet): use the
        // rhythm of the right hip instead, cutting at its maxima of flexion (late swing).
        std::vector<double> hip(n);
        for (int f = 0; f < n; ++f) hip[f] = angles.at(f, AngleJoint::HipR, AngleComponent::Flexion);
        const int period = dominantPeriod(hip, minFrames, std::min(maxFrames, n / 2));
        if (period > 0) {
            starts = periodicMaxima(hip, period);
            out.method = CycleMethod::HipFlexionPeriod;
            out.notes.push_back("right-foot contacts found " + std::to_string(out.rightContacts.size()) +
                                " times: cycles cut at maxima of right hip flexion (period " + format(period * dt, 2) +
                                " s)");
        }
    }
    const Vec up = body.up;
    const int pelvis = roles[BodyRole::Pelvis];
    const int period = starts.size() < 2 ? loopPeriod(angles) : 0;
    const bool periodPlausible = period >= minFrames && period <= maxFrames;
    if (starts.size() < 2 && options.useLoopingClips && periodPlausible) {
        useLoopingClip(track, pelvis, up, period, out);
        return out;
    }
    if (starts.size() < 2) {
        out.method = CycleMethod::None;
        const double seconds = n * dt;
        out.reason = "no full gait cycle: " + std::to_string(out.rightContacts.size()) + " right-foot contact(s) in " +
                     std::to_string(n) + " frames (" + format(seconds, 2) + " s), pelvis travel " +
                     format(body.travel * out.unitScale, 2) + " m, and no periodic hip flexion";
        if (periodPlausible)
            out.reason += "; the clip looks like one looping cycle of " + std::to_string(period) +
                          " frames (allow looping clips to use it)";
        return out;
    }
    cutCycles(track, starts, pelvis, up, minFrames, maxFrames, options, out);
    std::vector<double> durations;
    double speedSum = 0;
    for (const GaitCycle& c : out.cycles) {
        if (!c.kept) continue;
        durations.push_back(c.duration);
        speedSum += c.speed;
        ++out.keptCycles;
    }
    if (out.keptCycles == 0) {
        out.reason = "no full gait cycle passed the checks (" + std::to_string(out.cycles.size()) +
                     " candidate(s): " + out.cycles.front().rejection + ")";
        return out;
    }
    out.cycleDuration = median(durations);
    out.cadence = 120.0 / out.cycleDuration;
    out.speed = speedSum / out.keptCycles;
    out.usable = true;
    if (!body.facesTravel)
        out.notes.push_back(
            "the pelvis faces against the direction of travel (walking backwards, or left and right swapped?)");
    return out;
}

}  // namespace anechoic
