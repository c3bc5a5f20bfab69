// The demo corpus: real BVH that our parser reads, human joint ranges, feet that stay put,
// designed emotion effects measurable from the files, and identical bytes for one seed.
#include "bvh.hpp"
#include "demo_corpus.hpp"
#include "portable_math.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace anechoic;

namespace {

constexpr double kRadToDeg = 1.0 / portable::kDegree;

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * kRadToDeg;
}

// Angles measured from a parsed file by forward kinematics only (no knowledge of the generator).
struct Measured {
    std::vector<double> leftKnee, rightKnee, leftElbow, leftShoulderSwing, headPitch;
    double speed = 0;  // cm/s, root travel over the middle half of the file
};

Measured measure(const Motion& m) {
    auto joint = [&](const char* name) {
        const int j = m.findJoint(name);
        EXPECT_GE(j, 0) << name;
        return j;
    };
    const int lHip = joint("LeftUpLeg"), lKnee = joint("LeftLeg"), lAnkle = joint("LeftFoot");
    const int rHip = joint("RightUpLeg"), rKnee = joint("RightLeg"), rAnkle = joint("RightFoot");
    const int lShoulder = joint("LeftArm"), lElbow = joint("LeftForeArm"), lWrist = joint("LeftHand");
    const int head = joint("Head");
    Measured out;
    for (int f = 0; f < m.frameCount; ++f) {
        const Pose p = forwardKinematics(m, f);
        const auto& x = p.positions;
        out.leftKnee.push_back(angleBetween(x[lKnee] - x[lHip], x[lAnkle] - x[lKnee]));
        out.rightKnee.push_back(angleBetween(x[rKnee] - x[rHip], x[rAnkle] - x[rKnee]));
        out.leftElbow.push_back(angleBetween(x[lElbow] - x[lShoulder], x[lWrist] - x[lElbow]));
        // Arm swing: the upper arm's angle in the sagittal (Y-Z) plane of the world, forward positive.
        const Eigen::Vector3d arm = x[lElbow] - x[lShoulder];
        out.leftShoulderSwing.push_back(std::atan2(arm.z(), -arm.y()) * kRadToDeg);
        // Head pitch: forward tilt of the head's up direction in the world.
        const Eigen::Vector3d up = p.rotations[head] * Eigen::Vector3d::UnitY();
        out.headPitch.push_back(std::atan2(up.z(), up.y()) * kRadToDeg);
    }
    const int a = m.frameCount / 4, b = 3 * m.frameCount / 4;
    out.speed = (m.frame(b)[2] - m.frame(a)[2]) / ((b - a) * m.frameTime);
    return out;
}

// Excursion over the middle half of a file (steady walking), robust to noise.
double excursion(std::vector<double> v) {
    v = std::vector<double>(v.begin() + v.size() / 4, v.begin() + 3 * v.size() / 4);
    std::sort(v.begin(), v.end());
    return v[v.size() * 98 / 100] - v[v.size() * 2 / 100];
}
double middleMean(const std::vector<double>& v) {
    double sum = 0;
    for (std::size_t i = v.size() / 4; i < 3 * v.size() / 4; ++i) sum += v[i];
    return sum / static_cast<double>(3 * v.size() / 4 - v.size() / 4);
}

double phaseOf(const GaitParameters& p, const GeneratedWalk& w, int frame, int side) {
    const double phase = p.startPhase + w.progress[frame] + (side == kLeft ? 0.5 : 0.0);
    return phase - std::floor(phase);
}

// The three ground-contact points of one foot (heel, ball, toe tip) in a pose of the demo skeleton.
std::array<Eigen::Vector3d, 3> footPoints(const GaitParameters& p, const Pose& pose, int side) {
    const Eigen::Vector3d heel = demoHeelOffset(p.body), tip(0, 0, p.body.ballToToeTip);
    const int foot = side == kLeft ? kLeftFoot : kRightFoot;
    return {pose.positions[foot] + pose.rotations[foot] * heel, pose.positions[foot + 1],
            pose.positions[foot + 1] + pose.rotations[foot + 1] * tip};
}

}  // namespace

TEST(PortableMath, PortableFunctionsMatchTheStandardLibrary) {
    for (double x = -40; x < 40; x += 0.37) {
        EXPECT_NEAR(portable::portableSin(x), std::sin(x), 1e-15 * std::max(1.0, std::fabs(x)));
        EXPECT_NEAR(portable::portableCos(x), std::cos(x), 1e-15 * std::max(1.0, std::fabs(x)));
        EXPECT_NEAR(portable::portableAtan2(x, 3.1 - x), std::atan2(x, 3.1 - x), 1e-15);
    }
    for (double x = 1e-9; x < 1e3; x *= 1.7)
        EXPECT_NEAR(portable::portableLog(x), std::log(x), 1e-14 * std::max(1.0, std::fabs(std::log(x))));
    for (double x = -1; x <= 1; x += 0.05) EXPECT_NEAR(portable::portableAsin(x), std::asin(x), 1e-7);
}

TEST(PortableMath, EulerZxyReproducesTheRotation) {
    const portable::Quat q =
        portable::axisRotation(1, 20) * portable::axisRotation(0, -30) * portable::axisRotation(2, 50);
    const portable::EulerZxy e = portable::toEulerZxy(q);
    Joint joint;
    joint.channels = {ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation};
    const double values[3] = {e.z, e.x, e.y};
    const Eigen::Quaterniond parsed = localRotation(joint, values);  // the BVH convention of motion.hpp
    EXPECT_NEAR(std::fabs(parsed.dot(Eigen::Quaterniond(q.w, q.x, q.y, q.z))), 1.0, 1e-12);
}

TEST(PortableMath, RandomIsSeededAndNormal) {
    portable::PortableRandom a(5), b(5), c(6);
    double sum = 0, squares = 0;
    bool differs = false;
    for (int i = 0; i < 20000; ++i) {
        const double x = a.normal();
        EXPECT_EQ(x, b.normal());
        differs |= x != c.normal();
        sum += x;
        squares += x * x;
    }
    EXPECT_TRUE(differs);
    EXPECT_NEAR(sum / 20000, 0.0, 0.03);
    EXPECT_NEAR(squares / 20000, 1.0, 0.04);
}

TEST(DemoCorpus, LayoutNamesAndOptions) {
    const DemoCorpusOptions options;
    const std::vector<DemoTrialId> layout = demoCorpusLayout(options);
    ASSERT_EQ(layout.size(), 195u);
    std::set<std::string> names;
    for (const DemoTrialId& id : layout) names.insert(demoFileName(id));
    EXPECT_EQ(names.size(), 195u);
    EXPECT_TRUE(names.count("a01_neutral_1.bvh"));
    EXPECT_TRUE(names.count("a13_fearful_3.bvh"));
    EXPECT_EQ(demoFileName({1, Emotion::Angry, 2}), "a01_angry_2.bvh");
    EXPECT_THROW(validateDemoOptions({1, 13, 3, 30}), std::invalid_argument);
    EXPECT_THROW(validateDemoOptions({1, 0, 3, 60}), std::invalid_argument);
    EXPECT_THROW(validateDemoOptions({1, 13, 10, 60}), std::invalid_argument);
    EXPECT_THROW(demoGaitParameters(options, {14, Emotion::Sad, 1}), std::invalid_argument);
}

TEST(DemoCorpus, SameSeedSameBytesAndFilesStandAlone) {
    const DemoCorpusOptions options{42, 2, 2, 60};
    const std::vector<DemoFile> first = generateDemoCorpus(options);
    const std::vector<DemoFile> second = generateDemoCorpus(options);
    ASSERT_EQ(first.size(), 2u * 5u * 2u);
    for (std::size_t i = 0; i < first.size(); ++i) {
        EXPECT_EQ(first[i].name, second[i].name);
        EXPECT_EQ(first[i].text, second[i].text) << first[i].name;
    }
    // A file generated on its own, and inside a bigger corpus, is the same file.
    const DemoFile alone = generateDemoFile({42, 13, 3, 60}, {2, Emotion::Happy, 2});
    const auto match =
        std::find_if(first.begin(), first.end(), [](const DemoFile& f) { return f.name == "a02_happy_2.bvh"; });
    ASSERT_NE(match, first.end());
    EXPECT_EQ(alone.text, match->text);
    EXPECT_NE(generateDemoFile({43, 2, 2, 60}, {2, Emotion::Happy, 2}).text, alone.text);
}

TEST(DemoCorpus, EveryFileParsesAsAHumanSkeleton) {
    const DemoCorpusOptions options;
    for (const DemoTrialId& id : demoCorpusLayout(options)) {
        const DemoFile file = generateDemoFile(options, id);
        const BvhParseResult parsed = parseBvh(file.text, file.name);
        ASSERT_TRUE(parsed.ok()) << file.name;
        EXPECT_TRUE(parsed.diagnostics.empty()) << file.name << ": " << parsed.diagnostics.front().toString();
        const Motion& m = *parsed.motion;
        ASSERT_EQ(m.joints.size(), static_cast<std::size_t>(kDemoJointCount));
        EXPECT_EQ(m.channelCount, 6 + 3 * (kDemoJointCount - 1));
        EXPECT_NEAR(m.fps(), 60.0, 1e-3);  // the frame time is written to 6 digits
        // Several gait cycles: at least 3 s of walking.
        EXPECT_GT(m.frameCount * m.frameTime, 3.0) << file.name;
        // Y up and on the ground: the root stays at hip height, the head above it.
        const Pose p = forwardKinematics(m, m.frameCount / 2);
        EXPECT_GT(p.positions[kHips].y(), 70.0);
        EXPECT_LT(p.positions[kHips].y(), 120.0);
        EXPECT_GT(p.positions[kHead].y(), p.positions[kChest].y());
        // Walks along +Z.
        EXPECT_GT(m.frame(m.frameCount - 1)[2] - m.frame(0)[2], 200.0) << file.name;
    }
    EXPECT_NEAR(generateDemoWalk({2007, 13, 3, 120}, {1, Emotion::Neutral, 1}).motion.fps(), 120.0, 1e-9);
}

TEST(DemoCorpus, RestPoseIsAStandingTPose) {
    const Motion skeleton = makeDemoSkeleton(proportionsForHeight(170));
    Motion rest = skeleton;
    rest.frameCount = 1;
    rest.frames.assign(static_cast<std::size_t>(rest.channelCount), 0.0);
    rest.frames[1] = proportionsForHeight(170).standingRootHeight();
    const Pose p = forwardKinematics(rest, 0);
    EXPECT_NEAR(p.positions[kLeftFoot].x(), p.positions[kLeftUpLeg].x(), 1e-9);  // legs straight down
    EXPECT_LT(p.positions[kLeftFoot].y(), p.positions[kLeftLeg].y());
    EXPECT_GT(p.positions[kLeftHand].x(), p.positions[kLeftForeArm].x());  // left arm along +X
    EXPECT_LT(p.positions[kRightHand].x(), p.positions[kRightForeArm].x());
    EXPECT_GT(p.positions[kLeftToeBase].z(), p.positions[kLeftFoot].z());  // feet point forward
    EXPECT_NEAR(p.positions[kHead].y() + proportionsForHeight(170).head, 170.0, 1.0);
}

TEST(DemoCorpus, NeutralJointRangesAreHuman) {
    const DemoCorpusOptions options;
    for (int actor = 1; actor <= options.actors; ++actor) {
        const GeneratedWalk walk = generateDemoWalk(options, {actor, Emotion::Neutral, 1});
        const Motion parsed = readBvh(writeBvh(walk.motion, kDemoBvhPrecision), "neutral.bvh");
        const Measured m = measure(parsed);
        for (const std::vector<double>* knee : {&m.leftKnee, &m.rightKnee}) {
            const std::vector<double> middle(knee->begin() + knee->size() / 4, knee->begin() + 3 * knee->size() / 4);
            const double peak = *std::max_element(middle.begin(), middle.end());
            EXPECT_GE(peak, 50.0) << "actor " << actor;
            EXPECT_LE(peak, 70.0) << "actor " << actor;
            EXPECT_LT(*std::min_element(middle.begin(), middle.end()), 15.0) << "actor " << actor;
        }
        EXPECT_GT(m.speed, 80.0) << "actor " << actor;  // comfortable walking, 0.8..1.6 m/s
        EXPECT_LT(m.speed, 160.0) << "actor " << actor;
        EXPECT_GT(excursion(m.leftShoulderSwing), 15.0);
        EXPECT_LT(excursion(m.leftShoulderSwing), 60.0);
    }
}

TEST(DemoCorpus, KneeHasALoadingAndASwingPeak) {
    // The noise-free knee of one steady cycle, by phase: a small peak near 15 %, nearly
    // straight near 40 %, the big peak in swing near 72 %.
    GaitParameters p = demoGaitParameters({}, {3, Emotion::Neutral, 2});
    p.angleNoiseDegrees = p.positionNoiseCm = 0;
    const GeneratedWalk w = generateWalk(p);
    double loading = 0, mid = 1e9, swing = 0;
    for (std::size_t f = 0; f < w.progress.size(); ++f) {
        if (w.envelope[f] < 1) continue;
        const double phase = phaseOf(p, w, static_cast<int>(f), kRight);
        const double knee = w.angles[f][2 * kKneeFlexion + kRight];
        if (phase > 0.08 && phase < 0.25) loading = std::max(loading, knee);
        if (phase > 0.3 && phase < 0.45) mid = std::min(mid, knee);
        if (phase > 0.6 && phase < 0.85) swing = std::max(swing, knee);
    }
    EXPECT_GT(loading, 12.0);
    EXPECT_LT(loading, 25.0);
    EXPECT_LT(mid, loading - 5.0);
    EXPECT_GT(swing, 50.0);
}

TEST(DemoCorpus, LeftAndRightAlternateAndArmsSwingAgainstLegs) {
    GaitParameters p = demoGaitParameters({}, {5, Emotion::Neutral, 1});
    p.angleNoiseDegrees = p.positionNoiseCm = 0;
    const GeneratedWalk w = generateWalk(p);
    // Correlation over steady frames: left knee vs right knee half a cycle later is high;
    // right hip flexion vs right shoulder flexion is negative (arm forward when the leg is back).
    std::vector<double> rightHip, rightShoulder, leftHip;
    for (std::size_t f = 0; f < w.progress.size(); ++f) {
        if (w.envelope[f] < 1) continue;
        rightHip.push_back(w.angles[f][2 * kHipFlexion + kRight]);
        leftHip.push_back(w.angles[f][2 * kHipFlexion + kLeft]);
        rightShoulder.push_back(w.angles[f][2 * kShoulderFlexion + kRight]);
    }
    auto correlation = [](const std::vector<double>& a, const std::vector<double>& b) {
        double ma = 0, mb = 0;
        for (std::size_t i = 0; i < a.size(); ++i) ma += a[i] / a.size(), mb += b[i] / b.size();
        double ab = 0, aa = 0, bb = 0;
        for (std::size_t i = 0; i < a.size(); ++i)
            ab += (a[i] - ma) * (b[i] - mb), aa += (a[i] - ma) * (a[i] - ma), bb += (b[i] - mb) * (b[i] - mb);
        return ab / std::sqrt(aa * bb);
    };
    EXPECT_LT(correlation(rightHip, leftHip), -0.8);
    EXPECT_LT(correlation(rightHip, rightShoulder), -0.7);
}

TEST(DemoCorpus, StanceFeetDoNotSlideAndSwingFeetClearTheGround) {
    const DemoCorpusOptions options;
    double worstSlide = 0, slideSum = 0, worstClearance = 1e9, slowest = 1e9;
    int slideCount = 0;
    for (int actor = 1; actor <= 4; ++actor) {
        for (int style = 0; style < kEmotionCount; ++style) {
            GaitParameters p = demoGaitParameters(options, {actor, static_cast<Emotion>(style), 1});
            p.angleNoiseDegrees = p.positionNoiseCm = 0;  // noise would hide the kinematics
            const GeneratedWalk w = generateWalk(p);
            const Motion m = readBvh(writeBvh(w.motion, 9), "walk.bvh");
            Pose previous = forwardKinematics(m, 0);
            for (int f = 1; f < m.frameCount; ++f) {
                const Pose pose = forwardKinematics(m, f);
                for (int side : {kRight, kLeft}) {
                    const double phase = phaseOf(p, w, f, side);
                    const auto now = footPoints(p, pose, side), before = footPoints(p, previous, side);
                    double lowest = 1e9;
                    for (int k = 0; k < 3; ++k) {
                        lowest = std::min(lowest, now[k].y());
                        EXPECT_GT(now[k].y(), -0.01) << "a foot point below the ground";
                        // Mid-stance: every point of the foot on the ground stays where it is.
                        if (phase > 0.15 && phase < 0.4 && now[k].y() < 0.3) {
                            Eigen::Vector3d step = now[k] - before[k];
                            step.y() = 0;
                            worstSlide = std::max(worstSlide, step.norm() / m.frameTime);
                            slideSum += step.norm() / m.frameTime;
                            ++slideCount;
                        }
                    }
                    if (w.envelope[f] == 1 && phase > p.stanceFraction + 0.05 && phase < 0.9)
                        worstClearance = std::min(worstClearance, lowest);
                }
                previous = pose;
            }
            slowest = std::min(slowest, measure(m).speed);
        }
    }
    // Even the slowest (sad) walk is faster than 40 cm/s; a stance foot moves at a few percent of that at most.
    EXPECT_GT(slowest, 40.0);
    EXPECT_LT(worstSlide, 8.0);
    EXPECT_LT(slideSum / slideCount, 0.5);
    EXPECT_GT(worstClearance, 0.5);
}

TEST(DemoCorpus, PlantedFeetStayPutAlsoInDoubleSupportStartUpAndSlowDown) {
    // The point of a foot that is on the ground (its lowest of heel, ball and toe tip) in
    // mid-stance and, for the trailing foot, from the other heel strike to just before its
    // toe-off, in steady walking and in the start-up and slow-down: the trailing leg is held by
    // its hip and ankle (before, it slipped back by up to 9 cm at the leading heel strike).
    // Noise-free kinematics; with measurement error the root absorbs the pinned leg's error.
    const DemoCorpusOptions options;
    double worst[2] = {0, 0}, sum[2] = {0, 0};  // [steady, start-up or slow-down]
    int count[2] = {0, 0};
    for (int actor = 1; actor <= 13; actor += 3) {
        for (int style = 0; style < kEmotionCount; ++style) {
            GaitParameters p = demoGaitParameters(options, {actor, static_cast<Emotion>(style), 2});
            p.angleNoiseDegrees = p.positionNoiseCm = 0;
            const GeneratedWalk w = generateWalk(p);
            const Motion m = readBvh(writeBvh(w.motion, 9), "walk.bvh");
            Pose previous = forwardKinematics(m, 0);
            for (int f = 1; f < m.frameCount; ++f) {
                const Pose pose = forwardKinematics(m, f);
                for (int side : {kRight, kLeft}) {
                    const double phase = phaseOf(p, w, f, side), previousPhase = phaseOf(p, w, f - 1, side);
                    const bool midStance = phase > 0.15 && phase < 0.4;
                    const bool trailing = phase > 0.55 && phase < p.stanceFraction - 0.05;
                    if (!(midStance || trailing) || previousPhase > phase) continue;
                    const auto now = footPoints(p, pose, side), before = footPoints(p, previous, side);
                    int lowest = 0;
                    for (int k = 1; k < 3; ++k)
                        if (now[k].y() < now[lowest].y()) lowest = k;
                    Eigen::Vector3d step = now[lowest] - before[lowest];
                    step.y() = 0;
                    const int part = w.envelope[f] == 1 ? 0 : 1;
                    const double speed = step.norm() / m.frameTime;
                    worst[part] = std::max(worst[part], speed);
                    sum[part] += speed;
                    ++count[part];
                }
                previous = pose;
            }
        }
    }
    std::printf("foot point on the ground (cm/s): steady mean %.2f max %.1f; start-up/slow-down mean %.2f max %.1f\n",
                sum[0] / count[0], worst[0], sum[1] / count[1], worst[1]);
    ASSERT_GT(count[1], 100);
    for (int part : {0, 1}) {
        // The gait-cycle stage calls a foot planted below 0.5 leg lengths/s, about 43 cm/s.
        EXPECT_LT(sum[part] / count[part], 1.0) << part;
        EXPECT_LT(worst[part], 15.0) << part;
    }
}

TEST(DemoCorpus, DesignedEmotionEffectsAreMeasurableWithTheirSigns) {
    // Mean over actors and takes of each measure per style, from the parsed BVH files.
    const DemoCorpusOptions options;
    std::map<Emotion, std::vector<double>> speed, knee, elbow, arm, head, elbowMean;
    for (const DemoTrialId& id : demoCorpusLayout(options)) {
        const DemoFile file = generateDemoFile(options, id);
        const Measured m = measure(readBvh(file.text, file.name));
        speed[id.style].push_back(m.speed);
        knee[id.style].push_back(excursion(m.leftKnee));
        elbow[id.style].push_back(excursion(m.leftElbow));
        arm[id.style].push_back(excursion(m.leftShoulderSwing));
        head[id.style].push_back(middleMean(m.headPitch));
        elbowMean[id.style].push_back(middleMean(m.leftElbow));
    }
    auto mean = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x;
        return s / v.size();
    };
    auto versusNeutral = [&](std::map<Emotion, std::vector<double>>& measureOf, Emotion style) {
        return mean(measureOf[style]) - mean(measureOf[Emotion::Neutral]);
    };
    // Speed: happy and angry faster, sad and fearful slower (Montepare 1987, Roether 2009).
    EXPECT_GT(versusNeutral(speed, Emotion::Happy), 10);
    EXPECT_GT(versusNeutral(speed, Emotion::Angry), 15);
    EXPECT_LT(versusNeutral(speed, Emotion::Sad), -20);
    EXPECT_LT(versusNeutral(speed, Emotion::Fearful), -20);
    // Arm swing: larger for happy and angry, smaller for sad.
    EXPECT_GT(versusNeutral(arm, Emotion::Happy), 5);
    EXPECT_GT(versusNeutral(arm, Emotion::Angry), 5);
    EXPECT_LT(versusNeutral(arm, Emotion::Sad), -8);
    EXPECT_LT(versusNeutral(elbow, Emotion::Sad), -4);
    EXPECT_GT(versusNeutral(elbow, Emotion::Angry), 4);
    // Fear: smaller knee amplitude (Omlor & Giese 2007); angry larger.
    EXPECT_LT(versusNeutral(knee, Emotion::Fearful), -4);
    EXPECT_GT(versusNeutral(knee, Emotion::Angry), 2);
    // The knee excursion a user measures, as docs/demo-corpus.md states it (within 0.03): less
    // than the template factors because the swing-clearance rule flexes a knee that would
    // otherwise let the foot touch the floor, most in the short, crouched fearful strides.
    const std::map<Emotion, double> documentedKneeExcursion = {
        {Emotion::Happy, 1.04}, {Emotion::Angry, 1.10}, {Emotion::Sad, 0.93}, {Emotion::Fearful, 0.86}};
    for (const auto& [style, factor] : documentedKneeExcursion) {
        const double measured = mean(knee[style]) / mean(knee[Emotion::Neutral]);
        std::printf("knee excursion %s: x%.3f of neutral (documented x%.2f)\n", emotionName(style), measured, factor);
        EXPECT_NEAR(measured, factor, 0.03) << emotionName(style);
    }
    // Posture: sad head bent forward; angry and fearful elbows more flexed on average.
    EXPECT_GT(versusNeutral(head, Emotion::Sad), 15);
    EXPECT_GT(versusNeutral(elbowMean, Emotion::Angry), 6);
    EXPECT_GT(versusNeutral(elbowMean, Emotion::Fearful), 10);
}

TEST(DemoCorpus, ActorsDifferAndExpressTheirOwnStrength) {
    const DemoCorpusOptions options;
    std::set<double> heights, strengths;
    for (int actor = 1; actor <= options.actors; ++actor) {
        const DemoActor a = demoActor(options, actor);
        heights.insert(std::round(a.body.height));
        strengths.insert(std::round(a.strength[static_cast<int>(Emotion::Sad)] * 100));
        EXPECT_GE(a.body.height, 152);
        EXPECT_LE(a.body.height, 195);
    }
    EXPECT_GT(heights.size(), 8u);
    EXPECT_GT(strengths.size(), 8u);
}

TEST(DemoCorpus, CyclesVaryFromCycleToCycle) {
    GaitParameters p = demoGaitParameters({}, {7, Emotion::Neutral, 1});
    p.angleNoiseDegrees = p.positionNoiseCm = 0;
    const GeneratedWalk w = generateWalk(p);
    // Peak knee flexion of each steady cycle of the right leg: not all equal.
    std::map<int, double> peaks;
    std::map<int, int> frames;
    for (std::size_t f = 0; f < w.progress.size(); ++f) {
        if (w.envelope[f] < 1) continue;
        const int cycle = static_cast<int>(std::floor(p.startPhase + w.progress[f]));
        peaks[cycle] = std::max(peaks[cycle], w.angles[f][2 * kKneeFlexion + kRight]);
        ++frames[cycle];
    }
    // Only whole cycles inside the steady part.
    const int perCycle = static_cast<int>(p.cycleSeconds * p.fps);
    for (auto it = peaks.begin(); it != peaks.end();)
        it = frames[it->first] < 0.9 * perCycle ? peaks.erase(it) : std::next(it);
    ASSERT_GE(peaks.size(), 3u);
    double low = 1e9, high = 0;
    for (const auto& [cycle, peak] : peaks) low = std::min(low, peak), high = std::max(high, peak);
    EXPECT_GT(high - low, 0.3);
    EXPECT_LT(high - low, 10.0);
}
