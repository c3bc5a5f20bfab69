// Readable features of the emotion model (amplitude changes per style and DoF, in words) and
// circular delay statistics per style, on models and delays with known answers.
#include "emotion_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace anechoic;

namespace {

struct Draws {  // reproducible draws from raw 64-bit values
    std::mt19937_64 engine;
    explicit Draws(std::uint64_t seed) : engine(seed) {}
    double uniform() { return static_cast<double>(engine() >> 11) * 0x1.0p-53; }
    double normal() { return std::sqrt(-2 * std::log(1 - uniform())) * std::cos(6.283185307179586 * uniform()); }
};

// Two DoFs x two sources. Neutral: elbow weights (3, 4) -> amplitude 5, knee (1, 0) -> 1.
// angry: elbow (+0.6, +0.8) -> 6 (+20%); sad: knee (-0.5, 0) -> 0.5 (-50%); fear: nothing.
EmotionModel knownModel() {
    EmotionModel m;
    m.neutral = "neutral";
    m.styles = {"angry", "sad", "fear"};
    m.dofs = 2;
    m.sources = 2;
    m.neutralWeights.resize(4);
    m.neutralWeights << 3, 4, 1, 0;
    m.styleEffects = Eigen::MatrixXd::Zero(4, 3);
    m.styleEffects(0, 0) = 0.6;
    m.styleEffects(1, 0) = 0.8;
    m.styleEffects(2, 1) = -0.5;
    return m;
}
const std::vector<std::string> kDofNames = {"elbow_l", "knee_r"};

}  // namespace

TEST(EmotionFeatures, AmplitudeChangesInPercentAndDegrees) {
    const std::vector<StyleFeatures> f = emotionFeatures(knownModel(), kDofNames);
    ASSERT_EQ(f.size(), 3u);
    const DofEffect& angryElbow = f[0].dofs[0];
    EXPECT_EQ(f[0].style, "angry");
    EXPECT_DOUBLE_EQ(angryElbow.neutralAmplitude, 5.0);
    EXPECT_DOUBLE_EQ(angryElbow.styleAmplitude, 6.0);
    EXPECT_NEAR(angryElbow.changeDegrees, 1.0, 1e-12);
    EXPECT_NEAR(angryElbow.changePercent, 20.0, 1e-12);
    EXPECT_EQ(angryElbow.sign, 1);
    EXPECT_FALSE(angryElbow.zero);
    EXPECT_NEAR(angryElbow.sourceChangePercent[0], 20.0, 1e-12);
    EXPECT_NEAR(angryElbow.sourceChangePercent[1], 20.0, 1e-12);
    EXPECT_EQ(angryElbow.sourceZero, (std::vector<bool>{false, false}));
    const DofEffect& angryKnee = f[0].dofs[1];
    EXPECT_TRUE(angryKnee.zero);
    EXPECT_EQ(angryKnee.sign, 0);
    EXPECT_EQ(angryKnee.changeDegrees, 0.0);
    const DofEffect& sadKnee = f[1].dofs[1];
    EXPECT_NEAR(sadKnee.changePercent, -50.0, 1e-12);
    EXPECT_NEAR(sadKnee.changeDegrees, -0.5, 1e-12);
    EXPECT_EQ(sadKnee.sign, -1);
    EXPECT_EQ(sadKnee.sourceZero, (std::vector<bool>{false, true}));
    EXPECT_EQ(sadKnee.sourceChangePercent[1], 0.0);  // a zero entry on a zero neutral weight: no change
    for (const DofEffect& e : f[2].dofs) EXPECT_TRUE(e.zero);
}

TEST(EmotionFeatures, RenderedInWords) {
    EmotionModel m = knownModel();
    m.styleEffects(2, 0) = -0.25;  // angry knee -25%: listed after the larger elbow change
    m.styleEffects(2, 2) = 0.03;   // fear knee +3%: small changes get a decimal
    const std::vector<std::string> lines = describeEmotionFeatures(emotionFeatures(m, kDofNames), kDofNames);
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines[0], "angry: elbow_l amplitude +20% (+1.0\u00b0), knee_r amplitude -25% (-0.2\u00b0)");
    EXPECT_EQ(lines[2], "fear: knee_r amplitude +3.0% (+0.03\u00b0)");
    EXPECT_EQ(lines[1], "sad: knee_r amplitude -50% (-0.5\u00b0)");
    m.styleEffects(2, 2) = 0;
    EXPECT_EQ(describeEmotionFeatures(emotionFeatures(m, kDofNames), kDofNames)[2], "fear: no change");
}

TEST(EmotionFeatures, GramMatricesAccountForCorrelatedDelayedSources) {
    std::vector<Eigen::MatrixXd> gram(2, Eigen::MatrixXd::Identity(2, 2));
    gram[0] << 1, 0.5, 0.5, 1;
    const std::vector<StyleFeatures> f = emotionFeatures(knownModel(), kDofNames, gram);
    // a^T G a for (3, 4): 9 + 16 + 2 * 0.5 * 12 = 37; for (3.6, 4.8): 1.44 x 37.
    EXPECT_NEAR(f[0].dofs[0].neutralAmplitude, std::sqrt(37.0), 1e-12);
    EXPECT_NEAR(f[0].dofs[0].styleAmplitude, 1.2 * std::sqrt(37.0), 1e-12);
    EXPECT_NEAR(f[0].dofs[0].changePercent, 20.0, 1e-12);
    EXPECT_THROW(emotionFeatures(knownModel(), kDofNames, {Eigen::MatrixXd::Identity(2, 2)}), std::invalid_argument);
    EXPECT_THROW(emotionFeatures(knownModel(), {"elbow_l"}), std::invalid_argument);
    gram[1] = Eigen::MatrixXd::Identity(4, 4);
    EXPECT_THROW(emotionFeatures(knownModel(), kDofNames, gram), std::invalid_argument);
}

TEST(EmotionFeatures, EachStyleUsesItsOwnGramMatricesAndTheAugmentedForm) {
    // Neutral, angry, sad, fear: the identity except angry's elbow, whose sources are correlated
    // by its delays, and sad's knee in the augmented form [[G, g], [g^T, q]].
    std::vector<std::vector<Eigen::MatrixXd>> styleGram(
        4, std::vector<Eigen::MatrixXd>(2, Eigen::MatrixXd::Identity(2, 2)));
    styleGram[1][0] << 1, -0.5, -0.5, 1;
    Eigen::MatrixXd augmented = Eigen::MatrixXd::Identity(3, 3);
    augmented(0, 2) = augmented(2, 0) = 0.1;
    augmented(2, 2) = 0.04;
    styleGram[2][1] = augmented;
    const std::vector<StyleFeatures> f = emotionFeatures(knownModel(), kDofNames, styleGram);
    // angry elbow (3.6, 4.8): 3.6^2 + 4.8^2 - 3.6 * 4.8 = 18.72 against neutral's 25.
    EXPECT_NEAR(f[0].dofs[0].neutralAmplitude, 5.0, 1e-12);
    EXPECT_NEAR(f[0].dofs[0].styleAmplitude, std::sqrt(18.72), 1e-12);
    EXPECT_EQ(f[0].dofs[0].sign, -1);  // larger weights, smaller amplitude: the delays decide
    // sad knee (0.5, 0): 0.25 + 2 * 0.5 * 0.1 + 0.04 = 0.39.
    EXPECT_NEAR(f[1].dofs[1].styleAmplitude, std::sqrt(0.39), 1e-12);
    // fear has no C entry: no change and no sign, whatever its Gram matrices.
    EXPECT_TRUE(f[2].dofs[1].zero);
    EXPECT_EQ(f[2].dofs[1].sign, 0);
    EXPECT_THROW(emotionFeatures(knownModel(), kDofNames, std::vector<std::vector<Eigen::MatrixXd>>(3)),
                 std::invalid_argument);
}

TEST(EmotionFeatures, ChangeFromAZeroNeutralAmplitudeIsInDegreesOnly) {
    EmotionModel m = knownModel();
    m.neutralWeights.segment(2, 2).setZero();
    const std::vector<StyleFeatures> f = emotionFeatures(m, kDofNames);
    EXPECT_TRUE(std::isnan(f[1].dofs[1].changePercent));
    EXPECT_EQ(describeEmotionFeatures(f, kDofNames)[1], "sad: knee_r amplitude +0.5\u00b0 (from zero)");
}

namespace {

// 3 styles x `perStyle` trials, 2 DoFs x 1 source, period 100: feature 0 has the same delay 10
// in every style, feature 1 shifts by `shift` samples per style; trial noise sd 1 sample.
struct DelayData {
    Eigen::MatrixXd delays;
    std::vector<std::string> styles;
};
DelayData makeDelays(double shift, int perStyle, std::uint64_t seed) {
    Draws draws(seed);
    const std::vector<std::string> names = {"neutral", "happy", "sad"};
    DelayData d;
    d.delays.resize(3 * perStyle, 2);
    for (int s = 0; s < 3; ++s)
        for (int i = 0; i < perStyle; ++i) {
            d.delays(s * perStyle + i, 0) = 10 + draws.normal();
            d.delays(s * perStyle + i, 1) = -20 + s * shift + draws.normal();
            d.styles.push_back(names[s]);
        }
    return d;
}

}  // namespace

TEST(EmotionDelays, StyleIndependentDelaysAreRecognised) {
    const DelayData d = makeDelays(0.0, 8, 1);
    const DelayStatistics s = delayStatistics(d.delays, 100, d.styles, "neutral", 1);
    ASSERT_EQ(s.styles.size(), 3u);
    EXPECT_EQ(s.styles[0].style, "neutral");
    EXPECT_EQ(s.styles[0].trials, 8);
    for (const StyleDelays& style : s.styles) {
        EXPECT_NEAR(style.mean[0], 10, 1.0);
        EXPECT_NEAR(style.mean[1], -20, 1.0);
        EXPECT_NEAR(style.spread[0], 1.0, 0.5);
    }
    EXPECT_LT(s.ratio[0], 1);
    EXPECT_LT(s.ratio[1], 1);
    EXPECT_TRUE(s.styleIndependent);
    EXPECT_EQ(s.fractionAtMostOne, 1.0);
    EXPECT_NE(s.summary.find("look style-independent"), std::string::npos) << s.summary;
}

TEST(EmotionDelays, StyleDependentDelaysAreRecognised) {
    const DelayData d = makeDelays(6.0, 8, 2);
    const DelayStatistics s = delayStatistics(d.delays, 100, d.styles, "neutral", 1);
    EXPECT_NEAR(s.styles[1].mean[1], -14, 1.0);
    EXPECT_NEAR(s.styles[2].mean[1], -8, 1.0);
    EXPECT_LT(s.ratio[0], 1);
    EXPECT_GT(s.ratio[1], 3);  // style means 6 samples apart, trials scatter by 1
    EXPECT_NEAR(s.betweenStyleSpread[1], 6 * std::sqrt(2.0 / 3.0), 1.0);  // SD of (-20, -14, -8)
    // Summarised: only feature 1 when feature 0's weights are negligible.
    Eigen::MatrixXd weights(24, 2);
    weights.col(0).setConstant(0.01);
    weights.col(1).setConstant(1.0);
    const DelayStatistics relevant = delayStatistics(d.delays, 100, d.styles, "neutral", 2, weights);
    EXPECT_EQ(relevant.summarised, (std::vector<bool>{false, true}));
    EXPECT_FALSE(relevant.styleIndependent);
    EXPECT_NE(relevant.summary.find("depend on the style"), std::string::npos) << relevant.summary;
}

TEST(EmotionDelays, StatisticsAreCircular) {
    // Delays either side of the half-cycle: the circular mean is at +-50, the spread 0.5 samples
    // (an arithmetic mean would say 0 with spread 49.5).
    Eigen::MatrixXd delays(4, 1);
    delays << 49.5, -49.5, 49.5, -49.5;
    const DelayStatistics s = delayStatistics(delays, 100, {"neutral", "neutral", "sad", "sad"}, "neutral", 1);
    EXPECT_NEAR(std::abs(s.styles[0].mean[0]), 50.0, 1e-9);
    EXPECT_NEAR(s.styles[0].spread[0], 0.5, 0.01);
    EXPECT_NEAR(s.betweenStyleSpread[0], 0.0, 1e-6);
}

TEST(EmotionDelays, OneTrialPerStyleCannotBeJudged) {
    Eigen::MatrixXd delays(3, 1);
    delays << 1, 2, 3;
    const DelayStatistics s = delayStatistics(delays, 100, {"neutral", "happy", "sad"}, "neutral", 1);
    EXPECT_TRUE(std::isnan(s.withinStyleSpread[0]));
    EXPECT_FALSE(s.styleIndependent);
    EXPECT_NE(s.summary.find("cannot be judged"), std::string::npos) << s.summary;
}

TEST(EmotionDelays, BadInputIsRefused) {
    const Eigen::MatrixXd delays = Eigen::MatrixXd::Zero(2, 2);
    EXPECT_THROW(delayStatistics(delays, 0, {"neutral", "sad"}, "neutral", 1), std::invalid_argument);
    EXPECT_THROW(delayStatistics(delays, 100, {"neutral"}, "neutral", 1), std::invalid_argument);
    EXPECT_THROW(delayStatistics(delays, 100, {"sad", "sad"}, "neutral", 1), std::invalid_argument);
    EXPECT_THROW(delayStatistics(delays, 100, {"neutral", "sad"}, "neutral", 3), std::invalid_argument);
    EXPECT_THROW(delayStatistics(delays, 100, {"neutral", "sad"}, "neutral", 1, Eigen::MatrixXd::Zero(3, 2)),
                 std::invalid_argument);
}
