// Dataset X: degree-of-freedom presets, trial labels from file names, time normalisation,
// the row layout, and all Bandai walks.
#include "bvh.hpp"
#include "dataset.hpp"
#include "synthetic_walker.hpp"
#include "time_normalise.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace anechoic;

TEST(DatasetDofs, PresetsAndLists) {
    const std::vector<DegreeOfFreedom> paper = parseDegreesOfFreedom("paper");
    ASSERT_EQ(paper.size(), 10u);
    EXPECT_EQ(paper[0].name(), "hip_l.flexion");
    EXPECT_EQ(paper[9].name(), "clavicle_r.flexion");
    for (const DegreeOfFreedom& d : paper) EXPECT_EQ(d.component, AngleComponent::Flexion);
    EXPECT_EQ(parseDegreesOfFreedom("all flexion").size(), static_cast<std::size_t>(kAngleJointCount));
    EXPECT_EQ(parseDegreesOfFreedom("All Angles").size(), static_cast<std::size_t>(3 * kAngleJointCount));
    const std::vector<DegreeOfFreedom> list = parseDegreesOfFreedom(" knee_r.abduction, spine, knee_r.abduction ");
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[0].name(), "knee_r.abduction");
    EXPECT_EQ(list[1].name(), "spine.flexion");
    try {
        parseDegreesOfFreedom("knee_l.bend");
        FAIL();
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("knee_l.bend"), std::string::npos);
    }
}

TEST(DatasetLabels, DefaultRuleAndPatterns) {
    TrialLabel l = labelFromFileName("/data/dataset-1_walk_angry_001.bvh");
    EXPECT_EQ(l.style, "angry");
    EXPECT_EQ(l.take, "001");
    EXPECT_EQ(l.actor, "");
    l = labelFromFileName("dataset-1_walk_not-confident_002.bvh");
    EXPECT_EQ(l.style, "not-confident");
    l = labelFromFileName("C:\\mocap\\anna_sad_03.bvh");
    EXPECT_EQ(l.actor, "anna");
    EXPECT_EQ(l.style, "sad");
    EXPECT_EQ(l.take, "03");
    l = labelFromFileName("happy_2.bvh");
    EXPECT_EQ(l.style, "happy");
    EXPECT_EQ(l.take, "2");
    l = labelFromFileName("zombie.bvh");
    EXPECT_EQ(l.style, "zombie");
    bool matched = false;
    l = labelFromFileName("S07-Fear-T2.bvh", "{actor}-{style}-T{take}", &matched);
    EXPECT_TRUE(matched);
    EXPECT_EQ(l.actor, "S07");
    EXPECT_EQ(l.style, "Fear");
    EXPECT_EQ(l.take, "2");
    l = labelFromFileName("walk_proud_x9.bvh", "walk_{style}_*", &matched);
    EXPECT_TRUE(matched);
    EXPECT_EQ(l.style, "proud");
    l = labelFromFileName("other_name.bvh", "walk_{style}_*", &matched);
    EXPECT_FALSE(matched);
    EXPECT_EQ(l.actor, "other");  // default rule
    EXPECT_EQ(l.style, "name");
    EXPECT_THROW(labelFromFileName("a.bvh", "{mood}"), std::invalid_argument);
}

TEST(TimeNormalise, BandLimitedCycleIsResampledExactly) {
    // 37 frames of a cycle with harmonics 1..3 plus a linear drift that the cycle removes.
    const int m = 37;
    const auto clean = [&](double u) {
        return 10 + 20 * std::sin(6.283185307179586 * u / m) + 5 * std::cos(3 * 6.283185307179586 * u / m + 1);
    };
    const FrameSignal drifting = [&](int f) { return clean(f - 5) + 0.25 * (f - 5); };
    const std::vector<double> y = normaliseCycle(drifting, 5, 5 + m, 100);
    ASSERT_EQ(y.size(), 100u);
    // After drift removal the cycle is clean(u) - ramp + the constant offset at the start.
    for (int s = 0; s < 100; ++s) {
        const double u = s * m / 100.0;
        const double drift = 0.25 * m;
        EXPECT_NEAR(y[s], clean(u) + 0.25 * u - drift * u / m, 1e-9) << s;
    }
    // It closes on itself: the value after the last sample equals the first.
    EXPECT_NEAR(y[0], drifting(5), 1e-9);
}

TEST(TimeNormalise, EvenLengthCyclePassesThroughItsFrames) {
    const FrameSignal x = [](int f) { return std::sin(0.3 * f) + 0.1 * f * f; };
    const std::vector<double> y = normaliseCycle(x, 0, 20, 40, false);  // samples at every half frame
    for (int f = 0; f < 20; ++f) EXPECT_NEAR(y[2 * f], x(f), 1e-9) << f;
}

TEST(TimeNormalise, WholeClipSplineIsExactOnLinesAndHitsEveryFrame) {
    const std::vector<double> line = normaliseClip([](int f) { return 3.0 - 0.5 * f; }, 11, 21);
    for (int s = 0; s < 21; ++s) EXPECT_NEAR(line[s], 3.0 - 0.25 * s, 1e-12);
    const FrameSignal x = [](int f) { return std::cos(0.7 * f); };
    const std::vector<double> y = normaliseClip(x, 9, 17);  // frames at every other sample
    for (int f = 0; f < 9; ++f) EXPECT_NEAR(y[2 * f], x(f), 1e-12);
    EXPECT_THROW(normaliseClip(x, 1, 10), std::invalid_argument);
}

// The published samples range is what buildDataset accepts: both ends work, one beyond is refused.
TEST(Dataset, SamplesLimitIsWhatBuildDatasetAccepts) {
    const Motion walk = synthetic::makeWalk(6.0);
    const DatasetLimits limits = datasetLimits();
    DatasetOptions options;
    for (int samples : {limits.minSamples, limits.maxSamples}) {
        options.samples = samples;
        const Dataset d = buildDataset({{"bob_normal_01.bvh", &walk, std::nullopt, std::nullopt}}, options);
        EXPECT_EQ(d.X.cols(), samples);
    }
    for (int samples : {limits.minSamples - 1, limits.maxSamples + 1}) {
        options.samples = samples;
        try {
            buildDataset({{"bob_normal_01.bvh", &walk, std::nullopt, std::nullopt}}, options);
            ADD_FAILURE() << samples << " samples accepted";
        } catch (const std::invalid_argument& e) {
            EXPECT_NE(std::string(e.what()).find("samples per cycle must be 8..10000, got " + std::to_string(samples)),
                      std::string::npos)
                << e.what();
        }
    }
}

TEST(Dataset, RowLayoutLabelsAndMeans) {
    const Motion walk = synthetic::makeWalk(6.0);
    const Motion still = synthetic::makeMotion(60, [](int) { return synthetic::ModelPose(); });
    DatasetOptions options;
    options.selection = CycleSelection::Every;
    options.samples = 50;
    const Dataset d = buildDataset({{"bob_normal_01.bvh", &walk, std::nullopt},
                                    {"bob_sad_01.bvh", &still, std::nullopt},
                                    {"bob_happy_02.bvh", &walk, std::nullopt}},
                                   options);
    ASSERT_EQ(d.trials.size(), 3u);
    EXPECT_TRUE(d.trials[0].usable);
    EXPECT_FALSE(d.trials[1].usable);
    EXPECT_NE(d.trials[1].reason.find("no full gait cycle"), std::string::npos) << d.trials[1].reason;
    EXPECT_EQ(d.trials[0].sampleCount, 5);
    EXPECT_EQ(d.trials[2].firstSample, 5);
    EXPECT_EQ(d.sampleCount(), 10);
    ASSERT_EQ(d.X.rows(), 10 * 10);
    ASSERT_EQ(d.X.cols(), 50);
    ASSERT_EQ(d.rows.size(), 100u);
    EXPECT_EQ(d.rows[d.row(7, 3)].trial, 2);
    EXPECT_EQ(d.rows[d.row(7, 3)].dof, 3);
    EXPECT_EQ(d.rows[d.row(7, 3)].cycle, 2);
    EXPECT_EQ(d.neutralStyle, "normal");
    EXPECT_EQ(d.trials[2].label.style, "happy");
    for (int r = 0; r < d.X.rows(); ++r) EXPECT_NEAR(d.rowMeans[r], d.X.row(r).mean(), 1e-12);
    // Identical synthetic cycles: every sample of a DoF is the same trajectory.
    EXPECT_LT((d.X.middleRows(0, 10) - d.X.middleRows(90, 10)).cwiseAbs().maxCoeff(), 1e-9);

    options.selection = CycleSelection::Mean;
    options.neutralStyle = "sad";
    const Dataset mean = buildDataset({{"w_normal_1", &walk, std::nullopt}}, options);
    EXPECT_EQ(mean.sampleCount(), 1);
    EXPECT_EQ(mean.neutralStyle, "sad");
    EXPECT_LT((mean.X - d.X.middleRows(0, 10)).cwiseAbs().maxCoeff(), 1e-9);

    options.selection = CycleSelection::WholeClip;
    const Dataset clip = buildDataset({{"still", &still, std::nullopt}}, options);
    EXPECT_TRUE(clip.trials[0].usable);  // no cycles needed
    EXPECT_EQ(clip.X.rows(), 10);
}

TEST(Dataset, AnEditedLabelOverridesTheFileName) {
    const Motion walk = synthetic::makeWalk(3.0);
    TrialInput edited{"take7.bvh", &walk, std::nullopt, TrialLabel{"ann", "angry", "7"}};
    const Dataset d = buildDataset({{"bob_normal_01.bvh", &walk, std::nullopt}, edited});
    EXPECT_EQ(d.trials[0].label.style, "normal");
    EXPECT_EQ(d.trials[1].label.actor, "ann");
    EXPECT_EQ(d.trials[1].label.style, "angry");
    EXPECT_TRUE(d.trials[1].notes.empty());
}

TEST(Dataset, MissingArmsMakeATrialUnusableNamingTheRoles) {
    synthetic::Encoding e;
    e.names[synthetic::ClavL] = "Thing";
    e.names[synthetic::ClavR] = "Other";
    const Motion walk = synthetic::makeWalk(4.0, {}, e);
    const Dataset d = buildDataset({{"x.bvh", &walk, std::nullopt}});
    ASSERT_EQ(d.trials.size(), 1u);
    // Topology finds the clavicles as the shoulders' parents below the chest.
    EXPECT_TRUE(d.trials[0].usable) << d.trials[0].reason;
    JointRoles roles = findJointRoles(walk);
    assignRole(roles, walk, BodyRole::ClavicleL, "");
    const Dataset edited = buildDataset({{"x.bvh", &walk, roles}});
    EXPECT_FALSE(edited.trials[0].usable);
    EXPECT_NE(edited.trials[0].reason.find("clavicle_l"), std::string::npos) << edited.trials[0].reason;
}

TEST(DatasetRealData, AllBandaiWalksIntoX) {
    const std::string dir = std::string(ANECHOIC_SHARED_DATA) + "/bandai-d1-walk/";
    if (!std::ifstream(dir + "dataset-1_walk_normal_001.bvh")) GTEST_SKIP() << "shared data not found at " << dir;
    std::vector<Motion> motions;
    std::vector<std::string> names;
    for (const char* style : {"active", "angry", "childish", "chimpira", "feminine", "giant", "happy", "masculinity",
                              "musical", "normal", "not-confident", "old", "proud", "sad", "tired"})
        for (const char* take : {"001", "002"}) {
            names.push_back(std::string("dataset-1_walk_") + style + "_" + take + ".bvh");
            std::ifstream in(dir + names.back(), std::ios::binary);
            std::ostringstream s;
            s << in.rdbuf();
            motions.push_back(readBvh(s.str(), names.back()));
        }
    std::vector<TrialInput> inputs;
    for (std::size_t i = 0; i < motions.size(); ++i) inputs.push_back({names[i], &motions[i], std::nullopt});
    const Dataset d = buildDataset(inputs);
    ASSERT_EQ(d.trials.size(), 30u);
    int usable = 0;
    for (const TrialSummary& t : d.trials) {
        usable += t.usable;
        EXPECT_TRUE(t.positionsReplaceOffsets) << t.name;
        if (t.name == "dataset-1_walk_normal_002.bvh") {
            EXPECT_FALSE(t.usable);
            EXPECT_NE(t.reason.find("no full gait cycle"), std::string::npos) << t.reason;
        } else {
            EXPECT_TRUE(t.usable) << t.name << ": " << t.reason;
        }
    }
    EXPECT_EQ(usable, 29);
    EXPECT_EQ(d.X.rows(), 290);
    EXPECT_EQ(d.X.cols(), 100);
    EXPECT_EQ(d.neutralStyle, "normal");
    EXPECT_TRUE(d.X.allFinite());
    // Drift removal closes every cycle, so the circular model sees no jump at the boundary:
    // almost all mean-removed variance lies in the first 15 harmonics (the issue measured
    // 2% outside them without drift removal, 0.005% with it).
    double total = 0, high = 0;
    const int n = static_cast<int>(d.X.cols());
    for (int r = 0; r < d.X.rows(); ++r) {
        for (int k = 1; k <= n / 2; ++k) {
            double re = 0, im = 0;
            for (int t = 0; t < n; ++t) {
                re += d.X(r, t) * std::cos(6.283185307179586 * k * t / n);
                im -= d.X(r, t) * std::sin(6.283185307179586 * k * t / n);
            }
            const double power = (k == n / 2 ? 1.0 : 2.0) * (re * re + im * im);
            total += power;
            if (k > 15) high += power;
        }
    }
    EXPECT_LT(high / total, 1e-3) << "fraction of variance above harmonic 15: " << high / total;
}
