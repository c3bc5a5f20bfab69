// The emotion features agree with the data (issue 17, item 1): for every style x DoF the
// reported amplitude change equals, within 3 percentage points, the change of the RMS of the
// style's mean-removed rows of X over the neutral's, measured here from X itself; the sign
// agrees wherever the data change by more than 5%. On the default demo corpus (13 actors x 5
// styles x 3 takes) every style x DoF is selected and checked, and the designed directions
// (docs/demo-corpus.md) are recovered; on the Bandai walks every selected effect is checked.
#include "analysis.hpp"

#include "trial_sets.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

using namespace anechoic;

namespace {

// 100 * (RMS of the style's mean-removed rows of dof / the neutral's - 1), straight from X.
double measuredChange(const AnalysisResult& r, const std::string& style, int dof) {
    double energy[2] = {0, 0};
    int count[2] = {0, 0};
    for (int sample = 0; sample < r.dataset.sampleCount(); ++sample) {
        const std::string& label = r.emotionTrials.styles[static_cast<std::size_t>(sample)];
        const int which = label == style ? 1 : label == r.emotionTrials.neutral ? 0 : -1;
        if (which < 0) continue;
        const Eigen::RowVectorXd row = r.dataset.X.row(r.dataset.row(sample, dof));
        energy[which] += (row.array() - row.mean()).square().mean();
        ++count[which];
    }
    return 100 * (std::sqrt((energy[1] / count[1]) / (energy[0] / count[0])) - 1);
}

struct Agreement {
    int checked = 0, unselected = 0;
    double worst = 0;
};

// Every selected style x DoF: within 3 points of the measurement, same sign beyond 5%.
Agreement checkAgreement(const AnalysisResult& r) {
    Agreement a;
    const std::vector<std::string> names = r.dofNames();
    for (const StyleFeatures& style : r.features)
        for (const DofEffect& e : style.dofs) {
            const double measured = measuredChange(r, style.style, e.dof);
            EXPECT_NEAR(e.measuredChangePercent, measured, 1e-9) << style.style << " " << names[e.dof];
            if (e.zero) {
                ++a.unselected;
                continue;
            }
            ++a.checked;
            a.worst = std::max(a.worst, std::abs(e.changePercent - measured));
            EXPECT_NEAR(e.changePercent, measured, 3.0) << style.style << " " << names[e.dof];
            if (std::abs(measured) > 5) {
                EXPECT_EQ(e.sign, measured > 0 ? 1 : -1) << style.style << " " << names[e.dof];
            }
        }
    return a;
}

AnalysisOptions options() {
    AnalysisOptions o = anechoic::testing::quickAnalysisOptions();  // n = 3, positive
    o.separation.restarts = 2;
    o.separation.maxIterations = 40;
    return o;
}

}  // namespace

TEST(EmotionAgreement, DemoCorpusEveryStyleAndDofAgreesWithTheRowsOfX) {
    const anechoic::testing::ParsedTrials corpus = anechoic::testing::demoTrials(13, 3);
    const AnalysisResult r = analyse(corpus.inputs, options());
    ASSERT_TRUE(r.emotionFitted) << r.emotionReason;
    EXPECT_TRUE(r.emotion.model.relaxed);
    const Agreement a = checkAgreement(r);
    EXPECT_EQ(a.checked, 40);  // 4 styles x 10 DoFs, each selected
    EXPECT_EQ(a.unselected, 0);
    std::cout << "demo corpus: " << a.checked << " style x DoF effects within " << a.worst << " points of X\n";

    // The designed amplitude factors (docs/demo-corpus.md; knee: the measured excursion),
    // every one of at least 5%: the reported change has the designed direction on both sides.
    const std::map<std::string, std::map<std::string, double>> design = {
        {"hip", {{"happy", 1.12}, {"angry", 1.15}, {"sad", 0.80}, {"fearful", 0.82}}},
        {"knee", {{"angry", 1.10}, {"sad", 0.93}, {"fearful", 0.86}}},
        {"shoulder", {{"happy", 1.45}, {"angry", 1.50}, {"sad", 0.45}, {"fearful", 0.70}}},
        {"elbow", {{"happy", 1.35}, {"angry", 1.45}, {"sad", 0.50}, {"fearful", 0.75}}},
        {"clavicle", {{"happy", 1.30}, {"angry", 1.40}, {"sad", 0.50}}},
    };
    const std::vector<std::string> names = r.dofNames();
    int designed = 0;
    for (const StyleFeatures& style : r.features)
        for (const DofEffect& e : style.dofs) {
            const std::string joint = names[e.dof].substr(0, names[e.dof].find('_'));
            const auto factors = design.find(joint);
            if (factors == design.end() || !factors->second.count(style.style)) continue;
            ++designed;
            EXPECT_EQ(e.sign, factors->second.at(style.style) > 1 ? 1 : -1) << style.style << " " << names[e.dof];
        }
    EXPECT_EQ(designed, 36);
}

TEST(EmotionAgreementShared, BandaiEverySelectedStyleAndDofAgreesWithTheRowsOfX) {
    if (!std::filesystem::exists(anechoic::testing::bandaiFolder()))
        GTEST_SKIP() << "shared data absent at " << anechoic::testing::bandaiFolder();
    const anechoic::testing::ParsedTrials corpus = anechoic::testing::bandaiTrials();
    const AnalysisResult r = analyse(corpus.inputs, options());
    ASSERT_TRUE(r.emotionFitted) << r.emotionReason;
    const Agreement a = checkAgreement(r);
    EXPECT_EQ(a.checked + a.unselected, 140);  // 14 styles x 10 DoFs
    EXPECT_GT(a.checked, 0);
    std::cout << "Bandai: " << a.checked << " selected style x DoF effects within " << a.worst << " points of X, "
              << a.unselected << " not selected by the lasso\n";
}

TEST(EmotionAgreement, PenalisedEffectsAreKeptBesideTheRelaxedOnes) {
    const anechoic::testing::ParsedTrials corpus = anechoic::testing::demoTrials(3, 2);
    AnalysisOptions o = options();
    o.emotion.gamma = 20;  // a fixed penalty that shrinks
    const AnalysisResult r = analyse(corpus.inputs, o);
    ASSERT_TRUE(r.emotionFitted) << r.emotionReason;
    const EmotionModel& m = r.emotion.model;
    ASSERT_EQ(m.penalisedEffects.rows(), m.styleEffects.rows());
    // The lasso shrinks towards 0; the relaxed refit of a selected DoF is the unpenalised one, and a
    // DoF without any lasso entry stays exactly 0 in both.
    double shrunk = 0, relaxed = 0;
    for (Eigen::Index p = 0; p < m.styleEffects.rows(); ++p)
        for (Eigen::Index k = 0; k < m.styleEffects.cols(); ++k) {
            shrunk += std::abs(m.penalisedEffects(p, k));
            relaxed += std::abs(m.styleEffects(p, k));
        }
    EXPECT_GT(relaxed, shrunk);
    for (Eigen::Index k = 0; k < m.styleEffects.cols(); ++k)
        for (int dof = 0; dof < m.dofs; ++dof) {
            const bool lassoZero = m.penalisedEffects.col(k).segment(dof * m.sources, m.sources).isZero(0);
            const bool relaxedZero = m.styleEffects.col(k).segment(dof * m.sources, m.sources).isZero(0);
            EXPECT_EQ(lassoZero, relaxedZero) << "style " << k << " dof " << dof;
        }
}

TEST(EmotionWarnings, OneFileAndOneActorStylesAreNamed) {
    // 3 actors x 2 takes, then: sad from one file only, happy from actor a01's two takes only.
    const anechoic::testing::ParsedTrials corpus = anechoic::testing::demoTrials(3, 2);
    std::vector<TrialInput> inputs;
    for (const TrialInput& t : corpus.inputs) {
        const bool sad = t.name.find("_sad_") != std::string::npos, happy = t.name.find("_happy_") != std::string::npos;
        if (sad && t.name != "a02_sad_1.bvh") continue;
        if (happy && t.name.rfind("a01_", 0) != 0) continue;
        inputs.push_back(t);
    }
    const AnalysisResult r = analyse(inputs, anechoic::testing::quickAnalysisOptions());
    ASSERT_TRUE(r.emotionFitted) << r.emotionReason;
    ASSERT_EQ(r.emotionWarnings.size(), 2u);
    for (const StyleFeatures& f : r.features) {
        if (f.style == "sad") {
            ASSERT_EQ(f.warnings.size(), 1u);
            EXPECT_EQ(f.warnings[0],
                      "\"sad\" has one file (a02_sad_1.bvh): its effects cannot be told from "
                      "take-to-take variation");
        } else if (f.style == "happy") {
            ASSERT_EQ(f.warnings.size(), 1u);
            EXPECT_EQ(f.warnings[0],
                      "\"happy\": all 2 files are from actor a01: its effects cannot be told from that "
                      "actor's way of walking");
        } else {
            EXPECT_TRUE(f.warnings.empty()) << f.style;
        }
    }
    // The full corpus needs none.
    const AnalysisResult full = analyse(corpus.inputs, anechoic::testing::quickAnalysisOptions());
    EXPECT_TRUE(full.emotionWarnings.empty());
}
