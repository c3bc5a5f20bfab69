// How plausible a synthesised walk is (issue #15, item 4): ground contact of the feet, step
// symmetry, stride and speed against the data, joints against the styles' range of motion,
// each graded green / amber / red with the reason in words.
//
// The ground-contact figures are the issue's own measure, the one tests/support/walk-measure.mjs
// computes with three.js (agreement within 0.0015 cm/s, asserted to 0.01 in tests/js/cli.test.mjs):
// per frame the lowest point of each foot (ankle, toe and their end sites); the ground is the 5th
// percentile over the walk of the lower foot's lowest point; a foot is in stance when one of its
// points is within 3 cm of the ground; slip = the horizontal speed (central difference) of the
// slowest point within the band of the lower foot, over the frames where that foot is in stance.
// (The older in-repo measure of test_synthesis.cpp picks, per frame, the point nearest its *own*
// planted height over all frames. On the demo skeleton the ankle joint sits 6.4 cm above the
// floor, so a stance foot resting on it with the toes lifted counts as planted there, while the
// band sees no planted point and measures the swing foot passing low: that is why the two
// disagreed, e.g. 0.2-1 against 17.7 cm/s median for the demo's sad walk.)
#pragma once

#include "anatomy.hpp"
#include "motion.hpp"
#include "synthesis.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace anechoic {

// Per foot (left, right), per point, the world position in every frame.
struct FootTracks {
    std::array<std::vector<std::vector<Eigen::Vector3d>>, 2> points;
    int frames = 0;
    double frameTime = 0;
};

struct GroundContactMeasure {
    int frames = 0;
    double slipMedian = 0, slip90 = 0;  // m/s; NaN when no frame has the lower foot in stance
    double penetration = 0;             // m: deepest lowest foot point below the ground (>= 0)
    std::array<int, 2> stanceFrames{{0, 0}};
    double balance = 0;  // min / max of the two feet's stance frames
};

// The measure above. up: the vertical axis (0..2); metresPerUnit: of the positions.
GroundContactMeasure measureGroundContact(const FootTracks& feet, int up, double metresPerUnit);

// Where the feet were put down. A foot is planted while its slowest point moves over the ground at
// under a quarter of the walking speed (at least 5 cm/s) for 0.08 s or more; the 3 cm band cannot
// say it (a demo stance foot can rest on its ankle, 6 cm up, with the toes lifted out of the band).
struct Footprint {
    int first = 0, last = 0;  // frames
    Eigen::Vector3d centre;   // the mean of the foot's points over the planted frames, file units
};
struct StepMeasure {
    std::array<std::vector<Footprint>, 2> footprints;  // left, right, in time order
    // Each swing between two footprints of a foot: the highest its lowest point gets above the
    // ground (the 5th percentile of the lower foot's lowest point, as above), file units.
    std::array<std::vector<double>, 2> swingPeaks;
};
StepMeasure measureSteps(const FootTracks& feet, int up, double metresPerUnit, double walkingSpeed);

// The foot points of a walk on a model's skeleton (model.ground.feet), every frame of `walk`.
FootTracks footTracksOf(const Motion& walk, const std::array<std::vector<FootPoint>, 2>& feet,
                        PositionChannels convention);
// The same from the walk's forward kinematics already sampled (sampleSkeleton of `walk`).
FootTracks footTracksOf(const SkeletonTrack& track, const Motion& walk,
                        const std::array<std::vector<FootPoint>, 2>& feet);
// The foot points of any walk from its joint roles: each side's ankle and toe and their end sites.
// Throws std::invalid_argument when a side has no ankle or toe.
std::array<std::vector<FootPoint>, 2> footPointsOf(const Motion& walk);

enum class Grade { Green = 0, Amber = 1, Red = 2 };
const char* gradeName(Grade grade);  // "green", "amber", "red"

struct PlausibilityCheck {
    std::string name;  // slip, penetration, clearance, stance symmetry, step symmetry, stride, speed, range
    Grade grade = Grade::Green;
    std::string reason;  // in words, with the figures
};

// A joint's rotation outside the recorded range by more than 10% of its span, in one component
// (axis x, y or z of the joint's frame) of its rotation vector about its mean pose
// (detail/joint_range.hpp).
struct RangeExcursion {
    std::string joint, axis;
    double value = 0, low = 0, high = 0;  // degrees: the walk's extreme, the recorded range
    double beyond = 0;                    // how far outside the range, as a fraction of its span
};

struct PlausibilityReport {
    GroundContactMeasure contact;
    StepMeasure steps;
    double metresPerUnit = 0, legLength = 0;   // leg length in m
    double stride = 0, speed = 0;              // m (median, footprint to footprint of a foot), m/s (of the carrier)
    std::array<double, 2> stepLength{{0, 0}};  // m, medians: left (right footprint -> next left), right
    double swingPeak = 0;                      // m, the lowest of the swing peaks
    // The data's range for the nearest styles (their recorded cycles, StyleTables::strideRange
    // and speedRange): stride m, speed m/s.
    double dataStrideLow = 0, dataStrideHigh = 0, dataSpeedLow = 0, dataSpeedHigh = 0;
    std::vector<std::string> nearestStyles;
    bool extrapolating = false;  // some blend weight outside [0, 1]
    std::vector<RangeExcursion> outsideRange;
    // The range is the recordings' (SynthesisModel::jointRange); false in model files written
    // before it, where the styles' mean cycles stand for it.
    bool rangeOfRecordings = false;
    std::vector<PlausibilityCheck> checks;
    Grade grade = Grade::Green;  // the worst check
    std::string summary;         // the worst checks' reasons, one line
};

// Grades (targets of issue #15, item 5): slip median <= 3 cm/s and 90th percentile <= 30 cm/s
// green, up to twice that amber; penetration <= 1 cm green, <= 2 cm amber; stance time and step
// length symmetry (min / max of the two sides) >= 0.8 green, >= 0.6 amber; the smallest swing peak
// >= 0.03 leg lengths green, >= 0.015 amber; stride and speed within the nearest styles' recorded range
// widened by 10% green, by 25% amber; no joint rotation beyond the recorded range (every kept gait
// cycle of every style, SynthesisModel::jointRange) by more than 10% of its span (at least 1
// degree) green, else amber with the joint named (extrapolation is allowed, and told).
PlausibilityReport plausibilityReport(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues,
                                      const Motion& walk);

// One synthesised cycle for a viewer and its report without posing anything twice: the points of
// pointPositions (framesPerCycle frames) and the report of that cycle walked three times.
struct ReportedCycle {
    std::vector<double> points;
    PlausibilityReport report;
};
ReportedCycle reportedCycle(const Synthesizer& synthesizer, const Eigen::VectorXd& styleValues, int framesPerCycle);

// {grade, summary, checks: [{name, grade, reason}], slip: {median, p90} cm/s, slipLegs: {median,
// p90} leg lengths/s, penetration cm, balance, stanceFrames, stepLength cm [left, right], stride m,
// speed m/s, data: {styles, stride: [low, high], speed: [low, high]}, swingPeak cm, extrapolating,
// rangeOf ("recordings", or "mean cycles" for model files without SynthesisModel::jointRange),
// outsideRange: [{joint, axis, value, low, high, beyond}]} as JSON text (NaN as null).
std::string plausibilityJson(const PlausibilityReport& report);

}  // namespace anechoic
