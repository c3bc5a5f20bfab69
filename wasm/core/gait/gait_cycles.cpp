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

std::string percent(double fraction) { return format(100 * fraction, 0) + "%"; }

// Flexion of both hips over frames a..b (wrapping in a looping clip): ranges, degrees, and
// their correlation (-1 when they swing exactly in turn, 0 when either is still).
struct HipSwing {
    double rangeL = 0, rangeR = 0, correlation = 0;
    bool inTurn(double minDegrees) const { return correlation < -0.3 && std::min(rangeL, rangeR) >= minDegrees; }
};
HipSwing hipSwing(const JointAngles& angles, int a, int b, int loop) {
    std::vector<double> l, r;
    for (int f = a; f <= b; ++f) {
        const int frame = loop > 0 ? f % loop : std::min(f, angles.frameCount - 1);
        l.push_back(angles.at(frame, AngleJoint::HipL, AngleComponent::Flexion));
        r.push_back(angles.at(frame, AngleJoint::HipR, AngleComponent::Flexion));
    }
    HipSwing out;
    const auto [lMin, lMax] = std::minmax_element(l.begin(), l.end());
    const auto [rMin, rMax] = std::minmax_element(r.begin(), r.end());
    out.rangeL = *lMax - *lMin;
    out.rangeR = *rMax - *rMin;
    double ml = 0, mr = 0;
    for (std::size_t i = 0; i < l.size(); ++i) ml += l[i] / l.size(), mr += r[i] / r.size();
    double slr = 0, sll = 0, srr = 0;
    for (std::size_t i = 0; i < l.size(); ++i) {
        slr += (l[i] - ml) * (r[i] - mr);
        sll += (l[i] - ml) * (l[i] - ml);
        srr += (r[i] - mr) * (r[i] - mr);
    }
    if (sll > 0 && srr > 0) out.correlation = slr / std::sqrt(sll * srr);
    return out;
}

// Whether a candidate cycle is walking: the other foot lands near half the cycle (or, with no
// contact seen, the hips swing in turn), and the pelvis travels or the hips swing in turn
// (a treadmill). Fills the other foot's phase and the alignment; rejects the cycle in words.
void judgeWalking(GaitCycle& c, const std::vector<int>& otherContacts, const JointAngles& angles, int loop,
                  const GaitOptions& options) {
    const std::string start = footName(c.startFoot);
    const std::string other = footName(c.startFoot == Foot::Right ? Foot::Left : Foot::Right);
    const int length = c.endFrame - c.startFrame;
    for (int contact : otherContacts) {
        for (int unrolled : {contact, contact + loop}) {
            if (unrolled < c.startFrame || unrolled > c.endFrame || (loop == 0 && unrolled != contact)) continue;
            const double phase = double(unrolled - c.startFrame) / length;
            if (c.otherContactPhase < 0 || std::abs(phase - 0.5) < std::abs(c.otherContactPhase - 0.5))
                c.otherContactPhase = phase;
        }
    }
    if (c.startFoot == Foot::Left) c.alignPhase = c.otherContactPhase >= 0 ? c.otherContactPhase : 0.5;
    if (!c.kept) return;
    const HipSwing swing = hipSwing(angles, c.startFrame, c.endFrame, loop);
    const bool inTurn = swing.inTurn(options.minHipSwingDegrees);
    const std::string hips = "the hips do not swing in turn (flexion ranges " + format(swing.rangeL, 0) + "° and " +
                             format(swing.rangeR, 0) + "°, correlation " + format(swing.correlation, 2) + ")";
    if (c.otherContactPhase >= 0 && std::abs(c.otherContactPhase - 0.5) > options.maxContactPhaseDeviation) {
        c.kept = false;
        c.rejection = "not walking: the feet do not alternate (the " + other + " foot lands at " +
                      percent(c.otherContactPhase) + " of the " + start +
                      "-foot cycle, not near half: both feet together, as in jumping)";
    } else if (c.otherContactPhase < 0 && !inTurn) {
        c.kept = false;
        c.rejection = "not walking: the " + other + " foot does not land within the cycle and " + hips;
    } else if (c.speed < options.minTravelSpeed && !inTurn) {
        c.kept = false;
        c.rejection = "not walking: the pelvis travels at " + format(c.speed, 2) + " m/s and " + hips;
    }
}

// The cycles between successive contacts (`starts`) of one foot, each checked for a plausible
// duration and for walking, then against the median duration of those kept.
std::vector<GaitCycle> candidateCycles(const std::vector<int>& starts, Foot foot, const std::vector<int>& otherContacts,
                                       const SkeletonTrack& track, const JointAngles& angles, int pelvis,
                                       double unitScale, const GaitOptions& options) {
    const double dt = track.frameTime;
    const int minFrames = std::max(2, static_cast<int>(std::ceil(options.minCycleSeconds / dt)));
    const int maxFrames = static_cast<int>(std::floor(options.maxCycleSeconds / dt));
    const Vec& up = angles.body.up;
    std::vector<GaitCycle> cycles;
    for (std::size_t i = 0; i + 1 < starts.size(); ++i) {
        GaitCycle cycle;
        cycle.startFoot = foot;
        cycle.startFrame = starts[i];
        cycle.endFrame = starts[i + 1];
        cycle.duration = (cycle.endFrame - cycle.startFrame) * dt;
        Vec travel = track.position(cycle.endFrame, pelvis) - track.position(cycle.startFrame, pelvis);
        travel -= travel.dot(up) * up;
        cycle.speed = travel.norm() * unitScale / cycle.duration;
        if (cycle.endFrame - cycle.startFrame < minFrames || cycle.endFrame - cycle.startFrame > maxFrames) {
            cycle.kept = false;
            cycle.rejection = "duration " + format(cycle.duration, 2) + " s is outside " +
                              format(options.minCycleSeconds, 1) + ".." + format(options.maxCycleSeconds, 1) + " s";
        }
        judgeWalking(cycle, otherContacts, angles, 0, options);
        cycles.push_back(cycle);
    }
    std::vector<double> durations;
    for (const GaitCycle& c : cycles)
        if (c.kept) durations.push_back(c.duration);
    const double typical = median(durations);
    for (GaitCycle& c : cycles) {
        if (c.kept && std::abs(c.duration - typical) > options.maxDurationDeviation * typical) {
            c.kept = false;
            c.rejection = "duration " + format(c.duration, 2) + " s is more than " +
                          format(100 * options.maxDurationDeviation, 0) + "% from the median " + format(typical, 2) +
                          " s";
        }
    }
    return cycles;
}

int keptCount(const std::vector<GaitCycle>& cycles) {
    return static_cast<int>(std::count_if(cycles.begin(), cycles.end(), [](const GaitCycle& c) { return c.kept; }));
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

const char* footName(Foot foot) { return foot == Foot::Right ? "right" : "left"; }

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

// One cycle once around a looping clip, from the right-foot contact (or the first frame).
GaitCycle loopingCycle(const GaitAnalysis& g, const SkeletonTrack& track, const JointAngles& angles, int pelvis,
                       int period, const GaitOptions& options) {
    const int n = track.frameCount;
    GaitCycle cycle;
    cycle.startFrame = g.rightContacts.empty() ? 0 : g.rightContacts.front() % period;
    cycle.endFrame = cycle.startFrame + period;
    cycle.duration = period * track.frameTime;
    Vec travel = track.position(n - 1, pelvis) - track.position(0, pelvis);
    travel -= travel.dot(angles.body.up) * angles.body.up;
    cycle.speed = travel.norm() / ((n - 1) * track.frameTime) * g.unitScale;
    judgeWalking(cycle, g.leftContacts, angles, period, options);
    return cycle;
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
    const int pelvis = roles[BodyRole::Pelvis];
    const auto cyclesOf = [&](const std::vector<int>& starts, Foot foot, const std::vector<int>& other) {
        return candidateCycles(starts, foot, other, track, angles, pelvis, out.unitScale, options);
    };

    // Right-foot cycles; left-foot ones when the right foot gives none that is kept (a short clip).
    out.method = CycleMethod::FootContacts;
    out.cycles = cyclesOf(out.rightContacts, Foot::Right, out.leftContacts);
    if (keptCount(out.cycles) == 0 && out.leftContacts.size() >= 2) {
        std::vector<GaitCycle> leftCycles = cyclesOf(out.leftContacts, Foot::Left, out.rightContacts);
        if (keptCount(leftCycles) > 0 || out.cycles.empty()) {
            out.cycles = std::move(leftCycles);
            out.cycleFoot = Foot::Left;
            out.notes.push_back("the right foot lands " + std::to_string(out.rightContacts.size()) +
                                " time(s): cycles delimited by left-foot contacts (rotated to start at the right "
                                "foot's contact)");
        }
    }
    if (out.cycles.empty()) {
        // Feet never seen planting twice (no floor contact, skating, missing feet): use the
        // rhythm of the right hip instead, cutting at its maxima of flexion (late swing).
        std::vector<double> hip(n);
        for (int f = 0; f < n; ++f) hip[f] = angles.at(f, AngleJoint::HipR, AngleComponent::Flexion);
        const int period = dominantPeriod(hip, minFrames, std::min(maxFrames, n / 2));
        const std::vector<int> starts = period > 0 ? periodicMaxima(hip, period) : std::vector<int>{};
        if (starts.size() >= 2) {
            out.cycles = cyclesOf(starts, Foot::Right, out.leftContacts);
            out.method = CycleMethod::HipFlexionPeriod;
            out.notes.push_back("foot contacts found " + std::to_string(out.rightContacts.size()) + " (right) and " +
                                std::to_string(out.leftContacts.size()) +
                                " (left) times: cycles cut at maxima of right hip flexion (period " +
                                format(period * dt, 2) + " s)");
        }
    }
    const int period = out.cycles.empty() ? loopPeriod(angles) : 0;
    const bool periodPlausible = period >= minFrames && period <= maxFrames;
    if (out.cycles.empty() && options.useLoopingClips && periodPlausible) {
        out.method = CycleMethod::LoopingClip;
        out.loopPeriod = period;
        out.cycles.push_back(loopingCycle(out, track, angles, pelvis, period, options));
        out.notes.push_back(
            std::string("the clip loops (") +
            (period == n - 1 ? "its last frame repeats the first" : "its last frame runs on into the first") +
            "): used as one cycle of " + std::to_string(period) + " frames");
    }
    if (out.cycles.empty()) {
        out.method = CycleMethod::None;
        out.reason = "no full gait cycle: " + std::to_string(out.rightContacts.size()) + " right-foot contact(s) and " +
                     std::to_string(out.leftContacts.size()) + " left-foot contact(s) in " + std::to_string(n) +
                     " frames (" + format(n * dt, 2) + " s), pelvis travel " + format(body.travel * out.unitScale, 2) +
                     " m, and no periodic hip flexion";
        if (periodPlausible)
            out.reason += "; the clip looks like one looping cycle of " + std::to_string(period) +
                          " frames (allow looping clips to use it)";
        return out;
    }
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
                     " candidate(s); the first: " + out.cycles.front().rejection + ")";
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
