// BVH parser and writer on files the tests make themselves: every grammar rule, every
// diagnostic of docs/bvh.md, limits, round trips, memory, and random corruption.
#include "bvh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace anechoic;

namespace {

// Hips (6 channels) -> Spine (3, ZXY) -> End Site; Hips -> Leg (3, XYZ) -> End Site.
// Two frames, one per line. Lines: 1 HIERARCHY ... 25 MOTION, 26 Frames, 27 Frame Time, 28-29 frames.
const std::string kBase =
    "HIERARCHY\n"                                                                 // 1
    "ROOT Hips\n"                                                                 // 2
    "{\n"                                                                         // 3
    "  OFFSET 1 2 3\n"                                                            // 4
    "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"  // 5
    "  JOINT Spine\n"                                                             // 6
    "  {\n"                                                                       // 7
    "    OFFSET 0 10 0\n"                                                         // 8
    "    CHANNELS 3 Zrotation Xrotation Yrotation\n"                              // 9
    "    End Site\n"                                                              // 10
    "    {\n"                                                                     // 11
    "      OFFSET 0 5 0\n"                                                        // 12
    "    }\n"                                                                     // 13
    "  }\n"                                                                       // 14
    "  JOINT Leg\n"                                                               // 15
    "  {\n"                                                                       // 16
    "    OFFSET 2 -10 0\n"                                                        // 17
    "    CHANNELS 3 Xrotation Yrotation Zrotation\n"                              // 18
    "    End Site\n"                                                              // 19
    "    {\n"                                                                     // 20
    "      OFFSET 0 -8 0\n"                                                       // 21
    "    }\n"                                                                     // 22
    "  }\n"                                                                       // 23
    "}\n"                                                                         // 24
    "MOTION\n"                                                                    // 25
    "Frames: 2\n"                                                                 // 26
    "Frame Time: 0.04\n"                                                          // 27
    "0.5 1.5 2.5 10 20 30 1 2 3 4 5 6\n"                                          // 28
    "-0.5 -1.5 -2.5 -10 -20 -30 -1 -2 -3 -4 -5 -6\n";                             // 29

const std::vector<double> kBaseValues = {0.5,  1.5,  2.5,  10,  20,  30,  1,  2,  3,  4,  5,  6,
                                         -0.5, -1.5, -2.5, -10, -20, -30, -1, -2, -3, -4, -5, -6};

std::string replaceAll(std::string text, const std::string& from, const std::string& to) {
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
        text.replace(at, from.size(), to);
    return text;
}
std::string replaceOnce(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << "test text has no '" << from << "'";
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

int countErrors(const BvhParseResult& r) {
    int n = 0;
    for (const Diagnostic& d : r.diagnostics) n += d.severity == Severity::Error;
    return n;
}

// The only error of a failed parse, after checking the result is consistent.
Diagnostic errorOf(const BvhParseResult& r) {
    EXPECT_FALSE(r.ok());
    EXPECT_EQ(countErrors(r), 1);
    if (r.diagnostics.empty()) return Diagnostic{};
    EXPECT_EQ(r.diagnostics.back().severity, Severity::Error);
    return r.diagnostics.back();
}

std::vector<Diagnostic> warningsOf(const BvhParseResult& r) {
    EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : r.diagnostics.back().toString());
    EXPECT_EQ(countErrors(r), 0);
    return r.diagnostics;
}

bool mentions(const Diagnostic& d, const std::string& part) { return d.message.find(part) != std::string::npos; }

void expectError(const std::string& text, int line, int column, const std::string& part, const BvhLimits& limits = {}) {
    const Diagnostic d = errorOf(parseBvh(text, "t.bvh", limits));
    EXPECT_EQ(d.file, "t.bvh");
    EXPECT_EQ(d.line, line) << d.toString();
    EXPECT_EQ(d.column, column) << d.toString();
    EXPECT_TRUE(mentions(d, part)) << "'" << part << "' not in: " << d.toString();
}

void expectSingleWarning(const std::string& text, int line, const std::string& part) {
    const std::vector<Diagnostic> w = warningsOf(parseBvh(text, "t.bvh"));
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].severity, Severity::Warning);
    EXPECT_EQ(w[0].line, line) << w[0].toString();
    EXPECT_TRUE(mentions(w[0], part)) << "'" << part << "' not in: " << w[0].toString();
}

void expectSameMotion(const Motion& a, const Motion& b) {
    ASSERT_EQ(a.joints.size(), b.joints.size());
    for (std::size_t j = 0; j < a.joints.size(); ++j) {
        EXPECT_EQ(a.joints[j].name, b.joints[j].name);
        EXPECT_EQ(a.joints[j].parent, b.joints[j].parent);
        EXPECT_EQ(a.joints[j].channels, b.joints[j].channels);
        EXPECT_EQ(a.joints[j].firstChannel, b.joints[j].firstChannel);
        EXPECT_EQ(a.joints[j].offset, b.joints[j].offset);
    }
    ASSERT_EQ(a.endSites.size(), b.endSites.size());
    for (std::size_t s = 0; s < a.endSites.size(); ++s) {
        EXPECT_EQ(a.endSites[s].parent, b.endSites[s].parent);
        EXPECT_EQ(a.endSites[s].offset, b.endSites[s].offset);
    }
    EXPECT_EQ(a.frameTime, b.frameTime);
    EXPECT_EQ(a.frameCount, b.frameCount);
    EXPECT_EQ(a.channelCount, b.channelCount);
    EXPECT_EQ(a.frames, b.frames);
}

}  // namespace

// ---- grammar -------------------------------------------------------------------------

TEST(BvhGrammar, ReadsSkeletonChannelsAndFrames) {
    const BvhParseResult r = parseBvh(kBase, "base.bvh");
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r.diagnostics.empty());
    const Motion& m = *r.motion;
    ASSERT_EQ(m.joints.size(), 3u);
    EXPECT_EQ(m.joints[0].name, "Hips");
    EXPECT_EQ(m.joints[1].name, "Spine");
    EXPECT_EQ(m.joints[2].name, "Leg");
    EXPECT_EQ(m.joints[0].parent, -1);
    EXPECT_EQ(m.joints[1].parent, 0);
    EXPECT_EQ(m.joints[2].parent, 0);
    EXPECT_EQ(m.joints[0].offset, Eigen::Vector3d(1, 2, 3));
    EXPECT_EQ(m.joints[2].offset, Eigen::Vector3d(2, -10, 0));
    EXPECT_EQ(m.joints[1].channels,
              (std::vector<ChannelType>{ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation}));
    EXPECT_EQ(m.joints[2].channels,
              (std::vector<ChannelType>{ChannelType::Xrotation, ChannelType::Yrotation, ChannelType::Zrotation}));
    EXPECT_EQ(m.joints[1].firstChannel, 6);
    EXPECT_EQ(m.joints[2].firstChannel, 9);
    ASSERT_EQ(m.endSites.size(), 2u);
    EXPECT_EQ(m.endSites[1].parent, 2);
    EXPECT_EQ(m.endSites[1].offset, Eigen::Vector3d(0, -8, 0));
    EXPECT_EQ(m.channelCount, 12);
    EXPECT_EQ(m.frameCount, 2);
    EXPECT_DOUBLE_EQ(m.frameTime, 0.04);
    EXPECT_EQ(m.frames, kBaseValues);
    EXPECT_EQ(m.findJoint("Leg"), 2);
}

TEST(BvhGrammar, EveryKindOfWhitespaceGivesTheSameMotion) {
    const Motion base = readBvh(kBase);
    const std::vector<std::string> variants = {
        replaceAll(kBase, "\n", "\r\n"),                                        // CRLF
        replaceAll(kBase, "\n", "\r"),                                          // CR only
        replaceAll(replaceAll(kBase, "\n", "\r\n"), "\r\nMOTION", "\nMOTION"),  // mixed
        replaceAll(kBase, " ", "\t"),                                           // tabs
        replaceAll(kBase, "\n", " \t \n\n"),                                    // trailing spaces, blank lines
        kBase.substr(0, kBase.size() - 1),                                      // no final newline
        "\xEF\xBB\xBF" + kBase,                                                 // UTF-8 BOM
        "\n\n  " + replaceAll(kBase, " ", "   "),                               // leading blank lines, wide gaps
        replaceAll(kBase, "\n", "\f\v\n"),                                      // form feeds, vertical tabs
    };
    for (std::size_t v = 0; v < variants.size(); ++v) {
        SCOPED_TRACE("variant " + std::to_string(v));
        const BvhParseResult r = parseBvh(variants[v]);
        ASSERT_TRUE(r.ok()) << r.diagnostics.back().toString();
        EXPECT_TRUE(r.diagnostics.empty());
        expectSameMotion(*r.motion, base);
    }
}

TEST(BvhGrammar, LineNumbersCountCrLfCrlfAndBomAlike) {
    // The same bad value on line 28, column 3, whatever the line ends; the BOM takes no column.
    const std::string bad = replaceOnce(kBase, "0.5 1.5", "0.5 x1.5");
    for (const std::string eol : {"\n", "\r\n", "\r"}) {
        SCOPED_TRACE("eol " + std::to_string(eol.size()));
        expectError(replaceAll(bad, "\n", eol), 28, 5, "'x1.5' is not a number");
        expectError("\xEF\xBB\xBF" + replaceAll(bad, "\n", eol), 28, 5, "not a number");
    }
}

TEST(BvhGrammar, KeywordsInAnyLetterCase) {
    std::string text = kBase;
    for (const char* k : {"HIERARCHY", "ROOT", "JOINT", "OFFSET", "CHANNELS", "MOTION"}) {
        std::string lowerK(k);
        for (char& c : lowerK) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        text = replaceAll(text, k, lowerK);
    }
    text = replaceAll(text, "End Site", "end SITE");
    text = replaceOnce(text, "Frames:", "FRAMES:");
    text = replaceOnce(text, "Frame Time:", "frame time:");
    text = replaceAll(text, "Zrotation", "ZROTATION");
    text = replaceAll(text, "Xposition", "xposition");
    expectSameMotion(readBvh(text), readBvh(kBase));
}

TEST(BvhGrammar, NumbersWithExponentsLeadingDotsSignsAndNegativeZero) {
    std::string text = replaceOnce(kBase, "0.5 1.5 2.5 10 20 30", "5e-1 .15E1 +2.5 1E1 2.0e+1 30.");
    text = replaceOnce(text, "-1 -2 -3", "-1 -0 -.3e1");
    text = replaceOnce(text, "OFFSET 1 2 3", "OFFSET 1.0E0 +2 0.3e1");
    const Motion m = readBvh(text);
    EXPECT_EQ(std::vector<double>(m.frames.begin(), m.frames.begin() + 6),
              (std::vector<double>{0.5, 1.5, 2.5, 10, 20, 30}));
    EXPECT_EQ(m.frame(1)[6], -1.0);
    EXPECT_EQ(m.frame(1)[7], 0.0);
    EXPECT_TRUE(std::signbit(m.frame(1)[7]));  // -0 is kept as read
    EXPECT_EQ(m.frame(1)[8], -3.0);
    EXPECT_EQ(m.joints[0].offset, Eigen::Vector3d(1, 2, 3));
}

TEST(BvhGrammar, FramesMayShareLinesOrWrapAcrossThem) {
    const std::string oneLine = replaceOnce(kBase, "6\n-0.5", "6 -0.5");
    const std::string wrapped = replaceAll(replaceAll(kBase, "20 30 ", "20\n30\n  "), "-4 -5", "-4\n\n-5");
    for (const std::string& text : {oneLine, wrapped}) {
        const BvhParseResult r = parseBvh(text);
        ASSERT_TRUE(r.ok());
        EXPECT_TRUE(r.diagnostics.empty()) << r.diagnostics.front().toString();
        EXPECT_EQ(r.motion->frames, kBaseValues);
    }
}

TEST(BvhGrammar, HeaderLabelsInAnySpacing) {
    for (const auto& [frames, time] :
         std::vector<std::pair<std::string, std::string>>{{"Frames:2", "Frame Time:0.04"},
                                                          {"Frames : 2", "Frame Time : 0.04"},
                                                          {"Frames :2", "FrameTime: 0.04"},
                                                          {"Frames:\t2", "Frame\tTime:\t0.04"}}) {
        std::string text = replaceOnce(kBase, "Frames: 2", frames);
        text = replaceOnce(text, "Frame Time: 0.04", time);
        SCOPED_TRACE(frames + " / " + time);
        const Motion m = readBvh(text);
        EXPECT_EQ(m.frameCount, 2);
        EXPECT_DOUBLE_EQ(m.frameTime, 0.04);
    }
}

TEST(BvhGrammar, JointNamesKeepPunctuationAndSpaces) {
    std::string text = replaceOnce(kBase, "ROOT Hips", "ROOT mixamorig:Hips");
    text = replaceOnce(text, "JOINT Spine", "JOINT Spine (upper) #1");
    text = replaceOnce(text, "JOINT Leg\n  {", "JOINT Left.Leg-2 {");  // brace on the name's line
    const Motion m = readBvh(text);
    EXPECT_EQ(m.joints[0].name, "mixamorig:Hips");
    EXPECT_EQ(m.joints[1].name, "Spine (upper) #1");
    EXPECT_EQ(m.joints[2].name, "Left.Leg-2");
    EXPECT_EQ(m.frames, kBaseValues);
}

TEST(BvhGrammar, NamesAreTrimmedOfEveryKindOfSpace) {
    // Found by fuzzing: a vertical tab before the name was kept, and the writer then refused it.
    const Motion m = readBvh(replaceOnce(replaceOnce(kBase, "ROOT Hips", std::string("ROOT\v\f Hips\v")),
                                         "JOINT Leg\n  {", "JOINT \fLeg \v{"));
    EXPECT_EQ(m.joints[0].name, "Hips");
    EXPECT_EQ(m.joints[2].name, "Leg");
    expectSameMotion(readBvh(writeBvh(m)), m);
}

TEST(BvhGrammar, AJointMayBeNamedLikeAKeyword) {
    const Motion m = readBvh(replaceOnce(kBase, "JOINT Leg", "JOINT End"));
    EXPECT_EQ(m.joints[2].name, "End");
    EXPECT_EQ(m.endSites.size(), 2u);
}

TEST(BvhGrammar, NameOnTheLineAfterItsKeyword) {
    const Motion m = readBvh(replaceOnce(kBase, "JOINT Spine", "JOINT\n    Spine"));
    EXPECT_EQ(m.joints[1].name, "Spine");
}

TEST(BvhGrammar, MultipleRootsEachOwnTheirColumns) {
    const std::string second =
        "ROOT Prop\n{\n  OFFSET 100 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n"
        "  End Site\n  {\n    OFFSET 0 1 0\n  }\n}\nMOTION";
    std::string text = replaceOnce(kBase, "MOTION", second);
    text = replaceOnce(text, "4 5 6\n", "4 5 6 7 8 9\n");
    text = replaceOnce(text, "-4 -5 -6\n", "-4 -5 -6 -7 -8 -9\n");
    const BvhParseResult r = parseBvh(text);
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r.diagnostics.empty());
    const Motion& m = *r.motion;
    ASSERT_EQ(m.joints.size(), 4u);
    EXPECT_EQ(m.joints[3].name, "Prop");
    EXPECT_EQ(m.joints[3].parent, -1);
    EXPECT_EQ(m.joints[3].firstChannel, 12);
    EXPECT_EQ(m.channelCount, 15);
    EXPECT_EQ(m.frame(1)[14], -9.0);
    const Pose pose = forwardKinematics(m, 0);
    EXPECT_TRUE(pose.positions[3].isApprox(Eigen::Vector3d(107, 8, 9)));
}

TEST(BvhGrammar, RootWithZeroChannelsAboveTheRealRoot) {
    std::string text =
        replaceOnce(kBase, "ROOT Hips\n{\n", "ROOT Armature\n{\n  OFFSET 0 0 0\n  CHANNELS 0\nJOINT Hips\n{\n");
    text = replaceOnce(text, "}\nMOTION", "}\n}\nMOTION");
    const BvhParseResult r = parseBvh(text);
    ASSERT_TRUE(r.ok());
    EXPECT_TRUE(r.diagnostics.empty());
    EXPECT_EQ(r.motion->joints.size(), 4u);
    EXPECT_TRUE(r.motion->joints[0].channels.empty());
    EXPECT_EQ(r.motion->joints[1].firstChannel, 0);
    EXPECT_EQ(r.motion->frames, kBaseValues);
}

TEST(BvhGrammar, AnyChannelCountAndOrder) {
    // A joint with 2 channels, one with 9 (two rotations per axis) and positions on a child.
    std::string text = replaceOnce(kBase, "CHANNELS 3 Zrotation Xrotation Yrotation", "CHANNELS 2 Yrotation Xposition");
    text = replaceOnce(text, "CHANNELS 3 Xrotation Yrotation Zrotation",
                       "CHANNELS 4 Zposition Zrotation Zrotation Xrotation");
    text = replaceOnce(text, "0.5 1.5 2.5 10 20 30 1 2 3 4 5 6", "0 0 0 0 0 0 0 7 0 45 45 0");
    const Motion m = readBvh(text);
    EXPECT_EQ(m.channelCount, 12);
    EXPECT_EQ(m.joints[2].firstChannel, 8);
    const Pose pose = forwardKinematics(m, 0);
    // Spine: offset (0,10,0) + Xposition 7, relative to Hips at (1,2,3).
    EXPECT_TRUE(pose.positions[1].isApprox(Eigen::Vector3d(8, 12, 3)));
    // Leg: two Z rotations of 45 degrees compose to 90.
    const Eigen::Vector3d down = pose.rotations[2] * Eigen::Vector3d(0, -1, 0);
    EXPECT_TRUE(down.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12)) << down.transpose();
}

// ---- forward kinematics: rotations compose in channel order ---------------------------

TEST(BvhKinematics, RotationsComposeInChannelOrderAsThreeJsDoes) {
    // R = R(ch1) * R(ch2): with Z90 then X90 the child offset (0,1,0) maps to (0,0,1);
    // with X90 then Z90 it maps to (-1,0,0).
    const std::string zx =
        "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 2 Zrotation Xrotation\nJOINT B\n{\nOFFSET 0 1 0\nCHANNELS 0\n"
        "End Site\n{\nOFFSET 0 1 0\n}\n}\n}\nMOTION\nFrames: 1\nFrame Time: 1\n90 90\n";
    const Pose pzx = forwardKinematics(readBvh(zx), 0);
    EXPECT_TRUE(pzx.positions[1].isApprox(Eigen::Vector3d(0, 0, 1), 1e-12)) << pzx.positions[1].transpose();
    const Pose pxz = forwardKinematics(readBvh(replaceOnce(zx, "Zrotation Xrotation", "Xrotation Zrotation")), 0);
    EXPECT_TRUE(pxz.positions[1].isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12)) << pxz.positions[1].transpose();
}

TEST(BvhKinematics, AllJointPositionsMatchesPerFramePoses) {
    const Motion m = readBvh(kBase);
    const std::vector<double> all = allJointPositions(m);
    ASSERT_EQ(all.size(), 2u * 3u * 3u);
    for (int f = 0; f < 2; ++f) {
        const Pose pose = forwardKinematics(m, f);
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) EXPECT_EQ(all[(f * 3 + j) * 3 + k], pose.positions[j][k]);
    }
    // Root position = offset + position channels.
    EXPECT_TRUE(forwardKinematics(m, 0).positions[0].isApprox(Eigen::Vector3d(1.5, 3.5, 5.5)));
}

// ---- diagnostics: errors -------------------------------------------------------------

TEST(BvhErrors, EmptyFileAndNoHierarchy) {
    expectError("", 1, 1, "the file is empty");
    expectError(" \n\t\r\n", 1, 1, "the file is empty");
    expectError("\n\nHIERARCHI\nROOT", 3, 1, "expected 'HIERARCHY'");
    expectError("HIERARCHY\n", 2, 1, "no ROOT");
    expectError("HIERARCHY\nMOTION\n", 2, 1, "no ROOT before MOTION");
}

TEST(BvhErrors, MissingMotionSection) {
    const std::string text = kBase.substr(0, kBase.find("MOTION"));
    expectError(text, 25, 1, "no MOTION section");
}

TEST(BvhErrors, ZeroFramesDeclaredAndNone) {
    expectError(
        kBase.substr(0, kBase.find("Frame Time")).replace(kBase.find("Frames: 2") + 8, 1, "0") + "Frame Time: 0.04\n",
        26, 9, "declares 0 frames and holds none");
    expectError(kBase.substr(0, kBase.find("0.5 1.5")), 26, 9, "declares 2 frames but holds no frame data");
}

TEST(BvhErrors, NonNumberNamesFrameChannelLineAndColumn) {
    const Diagnostic d = errorOf(parseBvh(replaceOnce(kBase, "-30", "abc"), "walk.bvh"));
    EXPECT_EQ(d.line, 29);
    EXPECT_EQ(d.column, 24);
    EXPECT_EQ(d.message, "frame 2, Yrotation of joint 'Hips': 'abc' is not a number");
    EXPECT_EQ(d.toString(), "walk.bvh:29:24: error: frame 2, Yrotation of joint 'Hips': 'abc' is not a number");
}

TEST(BvhErrors, DecimalCommaIsNamed) {
    expectError(replaceOnce(kBase, "0.5 1.5", "0,5 1.5"), 28, 1,
                "'0,5' uses a decimal comma; BVH needs a decimal point (0.5)");
    expectError(replaceOnce(kBase, "OFFSET 0 10 0", "OFFSET 0 10,25 0"), 8, 14, "decimal comma");
    expectError(replaceOnce(kBase, "0.04", "0,04"), 27, 13, "frame time '0,04' uses a decimal comma");
    expectError(replaceOnce(kBase, "-0.5 -1.5", "-0,5 -1,5"), 29, 1, "decimal comma");
    expectError(replaceOnce(kBase, "0.5 1.5", "0.5,1.5"), 28, 1, "holds a comma; BVH separates values with spaces");
}

TEST(BvhErrors, NanAndInfinityAreErrorsWithTheirPlace) {
    expectError(replaceOnce(kBase, " 20 30 1", " nan 30 1"), 28, 16,
                "frame 1, Xrotation of joint 'Hips': 'nan' is NaN");
    expectError(replaceOnce(kBase, " 20 30 1", " 1.#QNAN 30 1"), 28, 16, "'1.#QNAN' is NaN");
    expectError(replaceOnce(kBase, " 20 30 1", " -nan(ind) 30 1"), 28, 16, "is NaN");
    expectError(replaceOnce(kBase, " 20 30 1", " 1.#IND00 30 1"), 28, 16, "is NaN");
    expectError(replaceOnce(kBase, " 20 30 1", " NaN 30 1"), 28, 16, "is NaN");
    expectError(replaceOnce(kBase, " 20 30 1", " -inf 30 1"), 28, 16, "'-inf' is infinite");
    expectError(replaceOnce(kBase, " 20 30 1", " 1.#INF 30 1"), 28, 16, "is infinite");
    expectError(replaceOnce(kBase, " 20 30 1", " 1e999 30 1"), 28, 16, "'1e999' is too large for a double");
    expectError(replaceOnce(kBase, "OFFSET 0 5 0", "OFFSET 0 nan 0"), 12, 16, "OFFSET value 'nan' is NaN");
}

TEST(BvhErrors, TheOnlyFrameCutShort) {
    std::string text = replaceOnce(kBase, "Frames: 2", "Frames: 1");
    text = text.substr(0, text.find(" 4 5 6"));
    expectError(text, 28, 1, "the only frame is cut short: it holds 9 of 12 values");
}

TEST(BvhErrors, UnknownChannelAndChannelCounts) {
    expectError(replaceOnce(kBase, "Xrotation Yrotation Zrotation", "Xrotation Yrot Zrotation"), 18, 26,
                "unknown channel 'Yrot' in joint 'Leg' (line 15)");
    expectError(replaceOnce(kBase, "CHANNELS 3 Xrotation", "CHANNELS 4 Xrotation"), 19, 5,
                "the CHANNELS line of joint 'Leg' (line 15) declares 4 channels but lists 3");
    expectError(replaceOnce(kBase, "CHANNELS 3 Xrotation", "CHANNELS 2 Xrotation"), 18, 36,
                "lists more channel names than its count 2");
    expectError(replaceOnce(kBase, "CHANNELS 3 Xrotation", "CHANNELS 65 Xrotation"), 18, 14,
                "channel count '65' is absurd; the limit is 64");
    expectError(replaceOnce(kBase, "CHANNELS 3 Xrotation", "CHANNELS -3 Xrotation"), 18, 14, "not a whole number");
    expectError(replaceOnce(kBase, "CHANNELS 3 Xrotation", "CHANNELS 2.5 Xrotation"), 18, 14, "not a whole number");
}

TEST(BvhErrors, UnbalancedBraces) {
    // A joint left open: MOTION comes inside it.
    expectError(replaceOnce(kBase, "  }\n}\nMOTION", "  }\nMOTION"), 24, 1,
                "unbalanced braces: MOTION appears inside joint 'Hips' (line 2); a '}' is missing");
    // The file ends inside a joint.
    expectError(kBase.substr(0, kBase.find("  JOINT Leg")), 15, 1,
                "unbalanced braces: the file ends inside joint 'Hips' (line 2); a '}' is missing");
    // One '}' too many.
    expectError(replaceOnce(kBase, "}\nMOTION", "}\n}\nMOTION"), 25, 1, "unbalanced braces: this '}' closes nothing");
    // A JOINT inside an End Site.
    expectError(replaceOnce(kBase, "      OFFSET 0 5 0\n", "      OFFSET 0 5 0\n      JOINT X\n"), 13, 7,
                "unbalanced braces: JOINT inside the End Site on line 10");
    // A second ROOT inside the first.
    expectError(replaceOnce(kBase, "  JOINT Leg", "  ROOT Leg"), 15, 3, "ROOT appears inside joint 'Hips'");
    // Missing '{'.
    expectError(replaceOnce(kBase, "JOINT Spine\n  {", "JOINT Spine\n"), 8, 5,
                "expected '{' after JOINT on line 6 but found 'OFFSET'");
}

TEST(BvhErrors, StructureRules) {
    expectError(replaceOnce(kBase, "OFFSET 0 10 0\n", "OFFSET 0 10 0\nOFFSET 0 1 0\n"), 9, 1,
                "joint 'Spine' (line 6) has a second OFFSET");
    expectError(replaceOnce(kBase, "OFFSET 0 10 0\n", "OFFSET 0 10\n"), 9, 5,
                "the OFFSET of joint 'Spine' (line 6) has 2 values");
    expectError(replaceOnce(kBase, "    CHANNELS 3 Zrotation Xrotation Yrotation\n",
                            "    CHANNELS 3 Zrotation Xrotation Yrotation\n    CHANNELS 0\n"),
                10, 5, "has a second CHANNELS line");
    expectError(replaceOnce(kBase, "      OFFSET 0 5 0\n", "      OFFSET 0 5 0\n      CHANNELS 0\n"), 13, 7,
                "an End Site has no CHANNELS");
    expectError(replaceOnce(kBase, "End Site\n    {\n      OFFSET 0 5 0", "End Sight\n    {\n      OFFSET 0 5 0"), 10,
                9, "expected 'Site' after 'End'");
    expectError(replaceOnce(kBase, "    OFFSET 2 -10 0", "    OFFSET 2 -10 0 extra"), 17, 20,
                "unexpected 'extra' in joint 'Leg'");
    expectError(replaceOnce(kBase, "MOTION\n", "MOTION\nFrame Count: 2\n"), 26, 1, "expected 'Frames:'");
    expectError(replaceOnce(kBase, "Frame Time: 0.04", "Time: 0.04"), 27, 1, "expected 'Frame Time:'");
    expectError(replaceOnce(kBase, "Frames: 2", "Frames= 2"), 26, 7, "expected ':' after 'Frames'");
}

TEST(BvhErrors, TwoOpeningBracesOnTheNameLine) {
    // Found by fuzzing: "JOINT End {   {" gave the name "End {", which no writer can write back.
    expectError(replaceOnce(kBase, "JOINT Leg\n  {", "JOINT Leg {   {"), 15, 9, "the name 'Leg {' ends in '{'");
}

TEST(BvhErrors, ChannelsAfterChildrenAreRejected) {
    std::string text =
        replaceOnce(kBase, "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n", "");
    text = replaceOnce(text, "  }\n}\nMOTION",
                       "  }\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n}\nMOTION");
    expectError(text, 23, 3, "the CHANNELS of joint 'Hips' (line 2) come after its children");
}

TEST(BvhErrors, FrameTimeAndFrameCountMustMakeSense) {
    expectError(replaceOnce(kBase, "0.04", "0"), 27, 13, "must be more than 0 seconds");
    expectError(replaceOnce(kBase, "0.04", "-0.04"), 27, 13, "must be more than 0 seconds");
    expectError(replaceOnce(kBase, "Frames: 2", "Frames: 2.5"), 26, 9, "frame count '2.5' is not a whole number");
    expectError(replaceOnce(kBase, "Frames: 2", "Frames: 99999999999"), 26, 9,
                "frame count '99999999999' is absurd; the limit is 2147483647");
}

TEST(BvhErrors, NoChannelsAtAll) {
    const std::string text = "HIERARCHY\nROOT A\n{\nOFFSET 0 0 0\nCHANNELS 0\n}\nMOTION\nFrames: 3\nFrame Time: 0.1\n";
    expectError(text, 8, 9, "no joint has channels");
}

TEST(BvhErrors, LimitsAreStated) {
    BvhLimits small;
    small.maxBytes = 100;
    expectError(kBase, 0, 0, "the file is " + std::to_string(kBase.size()) + " bytes; the limit is 100 bytes", small);
    small = BvhLimits{};
    small.maxJoints = 2;
    expectError(kBase, 15, 3, "more than 2 joints; the limit is 2", small);
    small = BvhLimits{};
    small.maxJoints = 1000;
    small.maxValues = 20;
    expectError(kBase, 29, 34, "more than 20 channel values; the limit is 20", small);
    small = BvhLimits{};
    small.maxChannelsPerJoint = 5;
    expectError(kBase, 5, 12, "channel count '6' is absurd; the limit is 5", small);
}

TEST(BvhErrors, DeepNestingHitsTheJointLimitNotTheStack) {
    auto chain = [](int depth) {
        std::string text = "HIERARCHY\n";
        for (int d = 0; d < depth; ++d)
            text += (d ? "JOINT J" : "ROOT J") + std::to_string(d) + "\n{\nOFFSET 0 1 0\nCHANNELS 1 Zrotation\n";
        for (int d = 0; d < depth; ++d) text += "}\n";
        text += "MOTION\nFrames: 1\nFrame Time: 0.1\n";
        for (int d = 0; d < depth; ++d) text += "1 ";
        return text;
    };
    const Motion m = readBvh(chain(1000));
    EXPECT_EQ(m.joints.size(), 1000u);
    EXPECT_EQ(m.joints.back().parent, 998);
    // 1000 rotations of 1 degree about Z: the last joint sits on an arc, nowhere near straight up.
    EXPECT_LT(forwardKinematics(m, 0).positions.back().y(), 999.0 * 0.9);
    const Diagnostic d = errorOf(parseBvh(chain(100000)));
    EXPECT_TRUE(mentions(d, "more than 1000 joints; the limit is 1000")) << d.toString();
}

TEST(BvhErrors, ResultHoldsAtMostOneErrorAndItIsLast) {
    const BvhParseResult r = parseBvh(replaceOnce(
        replaceOnce(kBase, "JOINT Leg\n  {\n    OFFSET 2 -10 0\n", "JOINT Leg\n  {\n"), "-20 -30", "-20 x"));
    EXPECT_FALSE(r.ok());
    ASSERT_EQ(r.diagnostics.size(), 2u);
    EXPECT_EQ(r.diagnostics[0].severity, Severity::Warning);
    EXPECT_EQ(r.diagnostics[1].severity, Severity::Error);
    EXPECT_THROW(readBvh(replaceOnce(kBase, "-20 -30", "-20 x")), InputError);
}

// ---- diagnostics: warnings with usable data ------------------------------------------

TEST(BvhWarnings, TruncatedLastFrameKeepsCompleteFrames) {
    const std::string text = kBase.substr(0, kBase.find(" -4 -5 -6"));
    const BvhParseResult r = parseBvh(text, "cut.bvh");
    const std::vector<Diagnostic> w = warningsOf(r);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].line, 29);
    EXPECT_EQ(w[0].message,
              "the last frame is cut short on this line: it holds 9 of 12 values and is dropped; "
              "1 complete frame kept");
    EXPECT_EQ(r.motion->frameCount, 1);
    EXPECT_EQ(r.motion->frames, std::vector<double>(kBaseValues.begin(), kBaseValues.begin() + 12));
}

TEST(BvhWarnings, MoreFramesDeclaredThanPresent) {
    expectSingleWarning(replaceOnce(kBase, "Frames: 2", "Frames: 7"), 26,
                        "the file declares 7 frames but holds 2; the 2 present are used");
    EXPECT_EQ(parseBvh(replaceOnce(kBase, "Frames: 2", "Frames: 7")).motion->frames, kBaseValues);
    // Cut mid-frame and far fewer frames: both facts are reported.
    const BvhParseResult r = parseBvh(replaceOnce(kBase, "Frames: 2", "Frames: 9").substr(0, kBase.find(" -4 -5 -6")));
    const std::vector<Diagnostic> w = warningsOf(r);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_TRUE(mentions(w[0], "cut short"));
    EXPECT_TRUE(mentions(w[1], "declares 9 frames but holds 1"));
}

TEST(BvhWarnings, FewerFramesDeclaredThanPresentUsesAll) {
    expectSingleWarning(replaceOnce(kBase, "Frames: 2", "Frames: 1"), 26,
                        "the file declares 1 frame but holds 2; the 2 present are used");
    expectSingleWarning(replaceOnce(kBase, "Frames: 2", "Frames: 0"), 26, "declares 0 frames but holds 2");
    EXPECT_EQ(parseBvh(replaceOnce(kBase, "Frames: 2", "Frames: 1")).motion->frameCount, 2);
}

TEST(BvhWarnings, MissingChannelsOrOffset) {
    const BvhParseResult r = parseBvh(replaceOnce(kBase, "    CHANNELS 3 Xrotation Yrotation Zrotation\n", ""));
    // Leg lost its 3 channels, so each data line now holds 3 values too many: data lines
    // disagree with the skeleton and say so.
    const std::vector<Diagnostic> w = warningsOf(r);
    ASSERT_GE(w.size(), 1u);
    EXPECT_EQ(w[0].line, 15);
    EXPECT_TRUE(mentions(w[0], "joint 'Leg' (line 15) has no CHANNELS line; it is treated as fixed"))
        << w[0].toString();
    EXPECT_TRUE(r.motion->joints[2].channels.empty());

    expectSingleWarning(replaceOnce(kBase, "    OFFSET 0 10 0\n", ""), 6,
                        "joint 'Spine' (line 6) has no OFFSET; 0 0 0 is used");
    expectSingleWarning(replaceOnce(kBase, "      OFFSET 0 5 0\n", ""), 10, "the End Site on line 10 has no OFFSET");
}

TEST(BvhWarnings, LineThatDoesNotHoldWholeFrames) {
    // A value lost in line-per-frame data shifts every later value: warned at that line.
    std::string text = replaceOnce(kBase, "Frames: 2", "Frames: 3");
    text = replaceOnce(text, "4 5 6\n", "4 5\n7 8 9 10 11 12 13 14 15 16 17 18 19\n");
    expectSingleWarning(text, 28,
                        "this line holds 11 values but a frame has 12 channels; the frames after it may be misaligned");
    // Frames wrapped over several lines each are not misaligned: no warning.
    const BvhParseResult wrapped =
        parseBvh(replaceAll(replaceAll(kBase, " 1 2 3 ", "\n1 2 3\n"), " -1 -2 -3 ", "\n-1 -2 -3\n"));
    ASSERT_TRUE(wrapped.ok());
    EXPECT_TRUE(wrapped.diagnostics.empty());
    EXPECT_EQ(wrapped.motion->frames, kBaseValues);
}

TEST(BvhWarnings, TextAfterTheLastFrameIsIgnored) {
    expectSingleWarning(kBase + "END OF FILE\n", 30, "text after the last frame is ignored, from 'END'");
    // ... but a non-number inside the declared frames is an error.
    expectError(replaceOnce(kBase, "Frames: 2", "Frames: 3") + "END\n", 30, 1,
                "frame 3, Xposition of joint 'Hips': 'END' is not a number");
}

TEST(BvhWarnings, DuplicateJointNames) {
    const BvhParseResult r = parseBvh(replaceOnce(kBase, "JOINT Leg", "JOINT Spine"));
    const std::vector<Diagnostic> w = warningsOf(r);
    ASSERT_EQ(w.size(), 1u);
    EXPECT_EQ(w[0].line, 15);
    EXPECT_EQ(w[0].column, 9);
    EXPECT_TRUE(mentions(w[0], "joint name 'Spine' is used again (first on line 6)"));
    EXPECT_EQ(r.motion->findJoint("Spine"), 1);
}

TEST(BvhWarnings, MessagesQuoteAtMost40BytesAndNoControlCharacters) {
    const std::string junk = std::string(1000, 'x') + "\x01\x02";
    const Diagnostic d = errorOf(parseBvh(replaceOnce(kBase, "-20 -30", "-20 " + junk)));
    EXPECT_LT(d.message.size(), 120u) << d.message;
    EXPECT_TRUE(mentions(d, "'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...'"));
    const Diagnostic c = errorOf(parseBvh(replaceOnce(kBase, "-20 -30", std::string("-20 \x01z"))));
    EXPECT_TRUE(mentions(c, "'?z'")) << c.message;
}

// ---- writer --------------------------------------------------------------------------

TEST(BvhWriter, RoundTripReproducesStructureAndValues) {
    const Motion m = readBvh(kBase);
    const std::string text = writeBvh(m);
    const BvhParseResult again = parseBvh(text, "again.bvh");
    ASSERT_TRUE(again.ok());
    EXPECT_TRUE(again.diagnostics.empty());
    expectSameMotion(*again.motion, m);
}

TEST(BvhWriter, PrintedPrecisionBoundsTheRoundTripError) {
    Motion m = readBvh(kBase);
    std::mt19937_64 random(20240607);
    for (double& v : m.frames) v = static_cast<double>(random() >> 11) * 0x1.0p-53 * 720.0 - 360.0;  // [-360, 360)
    m.joints[1].offset = Eigen::Vector3d(1.0 / 3.0, -2.0 / 7.0, 1e-7);
    for (int precision : {6, 9, 12, 17}) {
        SCOPED_TRACE("precision " + std::to_string(precision));
        const Motion again = readBvh(writeBvh(m, precision));
        ASSERT_EQ(again.frames.size(), m.frames.size());
        const double relative = 0.5 * std::pow(10.0, 1 - precision);
        for (std::size_t i = 0; i < m.frames.size(); ++i)
            ASSERT_LE(std::abs(again.frames[i] - m.frames[i]), relative * std::abs(m.frames[i])) << i;
        if (precision == 17) {
            EXPECT_EQ(again.frames, m.frames);
            EXPECT_EQ(again.joints[1].offset, m.joints[1].offset);
        }
        // Writing what was read gives the same text: the writer is stable.
        EXPECT_EQ(writeBvh(again, precision), writeBvh(readBvh(writeBvh(again, precision)), precision));
    }
}

TEST(BvhWriter, ColumnsFollowTheWrittenJointOrder) {
    // Joints stored root, A, B, A1 (A1 is A's child): a BVH file lists them root, A, A1, B,
    // so A1's values must move before B's in each written frame.
    Motion m;
    m.joints = {Joint{"root", -1, Eigen::Vector3d(0, 0, 0), {ChannelType::Xposition}, 0},
                Joint{"A", 0, Eigen::Vector3d(1, 0, 0), {ChannelType::Zrotation}, 1},
                Joint{"B", 0, Eigen::Vector3d(-1, 0, 0), {ChannelType::Zrotation}, 2},
                Joint{"A1", 1, Eigen::Vector3d(0, 1, 0), {ChannelType::Xrotation}, 3}};
    m.endSites = {EndSite{3, Eigen::Vector3d(0, 1, 0)}, EndSite{2, Eigen::Vector3d(0, -1, 0)}};
    m.channelCount = 4;
    m.frameCount = 1;
    m.frameTime = 0.5;
    m.frames = {10, 20, 30, 40};
    const Motion again = readBvh(writeBvh(m));
    ASSERT_EQ(again.joints.size(), 4u);
    EXPECT_EQ(again.joints[2].name, "A1");
    EXPECT_EQ(again.joints[2].parent, 1);
    EXPECT_EQ(again.frames, (std::vector<double>{10, 20, 40, 30}));
    ASSERT_EQ(again.endSites.size(), 2u);
    EXPECT_EQ(again.endSites[0].parent, 2);  // A1's
    // Same world positions whatever the storage order.
    const Pose a = forwardKinematics(m, 0), b = forwardKinematics(again, 0);
    for (const char* name : {"root", "A", "B", "A1"})
        EXPECT_TRUE(a.positions[m.findJoint(name)].isApprox(b.positions[again.findJoint(name)], 1e-12)) << name;
}

TEST(BvhWriter, RefusesMotionsItCannotWriteTruthfully) {
    Motion m = readBvh(kBase);
    m.frames[3] = std::nan("");
    EXPECT_THROW(writeBvh(m), std::invalid_argument);
    m = readBvh(kBase);
    m.frames.pop_back();
    EXPECT_THROW(writeBvh(m), std::invalid_argument);
    m = readBvh(kBase);
    m.joints[1].name = "two\nlines";
    EXPECT_THROW(writeBvh(m), std::invalid_argument);
    m = readBvh(kBase);
    m.joints[1].parent = 2;
    EXPECT_THROW(writeBvh(m), std::invalid_argument);
    EXPECT_THROW(writeBvh(Motion{}), std::invalid_argument);
}

TEST(BvhWriter, NegativeZeroIsWrittenAsZero) {
    Motion m = readBvh(replaceOnce(kBase, "0.5 1.5", "-0 1.5"));
    const std::string text = writeBvh(m);
    EXPECT_EQ(text.find("-0 "), std::string::npos);
    EXPECT_EQ(readBvh(text).frames[0], 0.0);
}

// ---- memory ---------------------------------------------------------------------------

namespace {
std::size_t skeletonBytes(const Motion& m) {
    Motion skeleton = m;
    skeleton.frames = std::vector<double>();
    return skeleton.memoryBytes();
}
}  // namespace

TEST(BvhMemory, MotionHoldsLittleMoreThanItsValues) {
    // A lying header (a million frames declared, two present) must not keep a big reservation.
    for (const std::string& text : {kBase, replaceOnce(kBase, "Frames: 2", "Frames: 1000000")}) {
        const Motion m = *parseBvh(text).motion;
        const std::size_t values = m.frames.size() * sizeof(double);
        EXPECT_GE(m.memoryBytes(), values + skeletonBytes(m));
        EXPECT_LE(static_cast<double>(m.memoryBytes()),
                  1.2 * static_cast<double>(values) + static_cast<double>(skeletonBytes(m)));
    }
}

TEST(BvhMemory, MemoryBytesCountsFramesNamesAndChannels) {
    Motion m = readBvh(kBase);
    const std::size_t before = m.memoryBytes();
    m.frames.reserve(m.frames.capacity() + 1000);
    EXPECT_GE(m.memoryBytes(), before + 1000 * sizeof(double));
    const std::size_t withFrames = m.memoryBytes();
    m.joints[0].name = std::string(500, 'n');
    EXPECT_GE(m.memoryBytes(), withFrames + 500);
}

// ---- never crash, never lie: random corruption -----------------------------------------

TEST(BvhRobustness, RandomCorruptionGivesConsistentResults) {
    std::mt19937_64 random(7);
    const std::string alphabet = " \t\r\n{}:.,-+eE0123456789abcXYZ#";
    for (int trial = 0; trial < 3000; ++trial) {
        std::string text = kBase;
        const int edits = 1 + static_cast<int>(random() % 4);
        for (int e = 0; e < edits; ++e) {
            const std::size_t at = random() % (text.size() + 1);
            switch (random() % 4) {
                case 0:
                    text.insert(at, 1, alphabet[random() % alphabet.size()]);
                    break;
                case 1:
                    if (at < text.size()) text.erase(at, 1 + random() % 8);
                    break;
                case 2:
                    if (at < text.size()) text[at] = alphabet[random() % alphabet.size()];
                    break;
                default:
                    text.resize(at);
                    break;
            }
        }
        const BvhParseResult r = parseBvh(text, "fuzz.bvh");
        ASSERT_LE(countErrors(r), 1);
        ASSERT_EQ(r.ok(), countErrors(r) == 0) << text;
        for (const Diagnostic& d : r.diagnostics) {
            ASSERT_FALSE(d.message.empty());
            ASSERT_GE(d.line, 1) << d.toString();
        }
        if (!r.ok()) continue;
        const Motion& m = *r.motion;
        ASSERT_GT(m.frameCount, 0);
        ASSERT_GT(m.frameTime, 0.0);
        ASSERT_EQ(m.frames.size(), static_cast<std::size_t>(m.frameCount) * m.channelCount);
        for (double v : m.frames) ASSERT_TRUE(std::isfinite(v));
        int channels = 0;
        for (std::size_t j = 0; j < m.joints.size(); ++j) {
            ASSERT_LT(m.joints[j].parent, static_cast<int>(j));
            ASSERT_EQ(m.joints[j].firstChannel, channels);
            channels += static_cast<int>(m.joints[j].channels.size());
        }
        ASSERT_EQ(channels, m.channelCount);
        // What was read can be written and reads back the same.
        expectSameMotion(readBvh(writeBvh(m, 17)), m);
    }
}
