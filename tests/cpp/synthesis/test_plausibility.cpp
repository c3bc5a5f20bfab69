// The plausibility measure (plausibility.hpp) on feet with a known answer: a figure sliding on
// both feet, and an ideal walk (each foot planted for 60% of the cycle, then swung one stride
// forward on an arc of known height). The same measure on synthesised walks, against the
// three.js one, is in tests/js/cli.test.mjs.
#include "plausibility.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace anechoic;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Feet in metres (Y up), one point each, at `fps`: the walk of the comment above, stride S,
// cycle T, swing height H; the right foot half a cycle behind.
FootTracks idealWalk(double S, double T, double H, int frames, double fps) {
    FootTracks feet;
    feet.frames = frames;
    feet.frameTime = 1 / fps;
    for (int s = 0; s < 2; ++s) {
        std::vector<Eigen::Vector3d> track;
        for (int f = 0; f < frames; ++f) {
            const double cycles = f / fps / T + (s ? 0.5 : 0.0);
            const double n = std::floor(cycles), u = cycles - n;
            const double side = s ? -0.1 : 0.1;
            if (u < 0.6) {
                track.emplace_back(side, 0.0, n * S);
            } else {
                const double w = (u - 0.6) / 0.4;  // swing progress
                track.emplace_back(side, H * std::sin(kPi * w), (n + 0.5 - 0.5 * std::cos(kPi * w)) * S);
            }
        }
        feet.points[s].push_back(std::move(track));
    }
    return feet;
}

}  // namespace

TEST(Plausibility, SlidingFigureSlipsAtItsSpeed) {
    FootTracks feet;
    feet.frames = 50;
    feet.frameTime = 0.01;
    for (int s = 0; s < 2; ++s) {
        std::vector<Eigen::Vector3d> track;
        for (int f = 0; f < 50; ++f) track.emplace_back(s ? -10 : 10, 0, 40 * f * 0.01);  // cm, 40 cm/s along Z
        feet.points[s].push_back(track);
    }
    const GroundContactMeasure m = measureGroundContact(feet, 1, 0.01);
    EXPECT_NEAR(m.slipMedian, 0.40, 1e-12);
    EXPECT_NEAR(m.slip90, 0.40, 1e-12);
    EXPECT_EQ(m.balance, 1);
    EXPECT_EQ(m.penetration, 0);
    EXPECT_EQ(m.stanceFrames[0], 50);
    // A foot held 10 cm up is never in stance.
    for (Eigen::Vector3d& p : feet.points[1][0]) p.y() = 10;
    EXPECT_EQ(measureGroundContact(feet, 1, 0.01).balance, 0);
}

TEST(Plausibility, IdealWalkHasItsStrideStepsAndSwingHeight) {
    const double S = 1.3, T = 1.1, H = 0.08, fps = 120;
    const FootTracks feet = idealWalk(S, T, H, static_cast<int>(5 * T * fps), fps);
    const GroundContactMeasure m = measureGroundContact(feet, 1, 1.0);
    EXPECT_EQ(m.slipMedian, 0);  // the lower foot is the planted one
    EXPECT_GT(m.balance, 0.95);
    EXPECT_EQ(m.penetration, 0);
    const StepMeasure steps = measureSteps(feet, 1, 1.0, S / T);
    for (int s = 0; s < 2; ++s) {
        ASSERT_GE(steps.footprints[s].size(), 4u);
        // A footprint takes in the swing's slow first and last frames: within a millimetre.
        for (std::size_t i = 1; i < steps.footprints[s].size(); ++i)
            EXPECT_NEAR((steps.footprints[s][i].centre - steps.footprints[s][i - 1].centre).norm(), S, 1e-3);
        ASSERT_FALSE(steps.swingPeaks[s].empty());
        for (double peak : steps.swingPeaks[s]) EXPECT_NEAR(peak, H, 2e-3 * H);  // sampled arc
    }
    // A frame pushed 2 cm into the floor is seen.
    FootTracks sunk = feet;
    sunk.points[0][0][100].y() = -0.02;
    sunk.points[1][0][100].y() = -0.02;
    EXPECT_NEAR(measureGroundContact(sunk, 1, 1.0).penetration, 0.02, 1e-12);
}

TEST(Plausibility, RefusesWhatItCannotMeasure) {
    FootTracks feet;
    feet.frames = 2;
    feet.frameTime = 0.01;
    feet.points[0].push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    feet.points[1].push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
    EXPECT_THROW(measureGroundContact(feet, 1, 0.01), std::invalid_argument);  // 2 frames
    feet.frames = 3;
    for (auto& side : feet.points) side[0].push_back(Eigen::Vector3d::Zero());
    EXPECT_THROW(measureGroundContact(feet, 3, 0.01), std::invalid_argument);  // no such axis
    EXPECT_THROW(measureGroundContact(feet, 1, 0), std::invalid_argument);     // no unit
    feet.points[1].clear();
    EXPECT_THROW(measureGroundContact(feet, 1, 0.01), std::invalid_argument);  // a foot without points
}
