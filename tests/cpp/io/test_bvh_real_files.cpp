// The BVH parser on every real file in ../shared/data/bvh-edge and bandai-d1-walk: each file
// has a stated expected outcome. Skips when the shared data is absent; the rules themselves
// are tested on self-made files in test_bvh_reader.cpp.
#include "bvh.hpp"

#include <gtest/gtest.h>

#include <dirent.h>
#include <algorithm>
#include <cctype>
#include <fstream>
#include <locale>
#include <map>
#include <sstream>

using namespace anechoic;

namespace {

const std::string kData = ANECHOIC_SHARED_DATA;
const std::string kEdge = kData + "/bvh-edge/";
const std::string kBandai = kData + "/bandai-d1-walk/";

bool readFile(const std::string& path, std::string& text) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream out;
    out << in.rdbuf();
    text = out.str();
    return true;
}

std::vector<std::string> bvhFilesIn(const std::string& folder) {
    std::vector<std::string> names;
    if (DIR* dir = opendir(folder.c_str())) {
        while (const dirent* entry = readdir(dir)) {
            const std::string name = entry->d_name;
            if (name.size() > 4 && name.compare(name.size() - 4, 4, ".bvh") == 0) names.push_back(name);
        }
        closedir(dir);
    }
    std::sort(names.begin(), names.end());
    return names;
}

#define REQUIRE_SHARED_DATA()                                                                                \
    do {                                                                                                     \
        if (bvhFilesIn(kEdge + "real").empty() || bvhFilesIn(kBandai).empty())                               \
            GTEST_SKIP() << "shared data not found at " << kData << " (../shared/data beside the checkout)"; \
    } while (0)

BvhParseResult parseFile(const std::string& path) {
    std::string text;
    EXPECT_TRUE(readFile(path, text)) << path;
    return parseBvh(text, path);
}

// An independent, naive reading of the frame values: every whitespace-separated token after
// the "Frame Time:" line, read by a classic-locale stream. Ground truth for well-formed files.
std::vector<double> naiveFrameValues(const std::string& text) {
    std::string lowered = text;
    for (char& c : lowered) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    const std::size_t label = lowered.find("frame time:");
    std::size_t start = text.find_first_of("\r\n", label);
    std::istringstream in(text.substr(start == std::string::npos ? text.size() : start));
    in.imbue(std::locale::classic());
    std::vector<double> values;
    double v;
    while (in >> v) values.push_back(v);
    return values;
}

struct Expected {
    std::string file;  // under bvh-edge/
    bool ok;
    int joints;
    int channels;
    int frames;
    double frameTime;
    // Diagnostics in order: severity, line, column, a part of the message.
    std::vector<std::tuple<Severity, int, int, std::string>> diagnostics;
};

const std::vector<Expected>& expectations() {
    static const std::vector<Expected> table = {
        {"derived/derived_3ch_root_sciE__threejs_pirouette_4bd7c4d_first3frames.bvh", true, 20, 60, 3, 0.00833333, {}},
        {"derived/derived_truncated__threejs_pirouette_4bd7c4d_declares592_has3.bvh",
         true,
         20,
         60,
         3,
         0.00833333,
         {{Severity::Warning, 123, 9, "the file declares 592 frames but holds 3; the 3 present are used"}}},
        {"real/6ch_all_joints__24fps__walk-cycle_creativeinquiry.bvh", true, 19, 114, 42, 0.041667, {}},
        {"real/blank_lines_tab_separated_2frames__bvhio_example.bvh", true, 18, 57, 2, 0.033333, {}},
        {"real/crlf_tab_after_colon__bvh-python_test_mocapbank.bvh", true, 19, 60, 455, 0.033333, {}},
        {"real/dummy_root_6ch_all_tab_after_colon_31frames__bandai_d1_walk_normal_002.bvh",
         true,
         22,
         132,
         31,
         0.0333333,
         {}},
        {"real/lf_no_trailing_spaces__bvh_anim_test_mocapbank.bvh", true, 19, 60, 455, 0.033333, {}},
        {"real/minimal_20frames_trailing_space__usdBVHAnim_test_bvh.bvh", true, 2, 9, 20, 0.041667, {}},
        {"real/minimal_2joints__bvh_anim_test_simple.bvh", true, 2, 9, 2, 0.033333333, {}},
        {"real/mixed_eol__cmu_walk_120fps__bvh-matlab_walk.bvh", true, 31, 96, 344, 0.0083333, {}},
        {"real/mixed_rot_orders_XYZ_YXZ__animated_drawings_fair1_zombie.bvh", true, 27, 84, 779, 0.0333333, {}},
        {"real/odd_frametime_0.008342__animated_drawings_fair1_jumping.bvh", true, 27, 84, 654, 0.008342, {}},
        {"synthetic/synthetic_comma_decimals.bvh",
         false,
         0,
         0,
         0,
         0,
         {{Severity::Error, 121, 13,
           "frame time '0,033333' uses a decimal comma; BVH needs a decimal point (0.033333)"}}},
        {"synthetic/synthetic_cr_only_eol.bvh", true, 18, 57, 2, 0.033333, {}},
        {"synthetic/synthetic_crlf_eol.bvh", true, 18, 57, 2, 0.033333, {}},
        {"synthetic/synthetic_dummy_root_0_channels.bvh", true, 19, 57, 2, 0.033333, {}},
        {"synthetic/synthetic_frames_declared_gt_lines.bvh",
         true,
         18,
         57,
         2,
         0.033333,
         {{Severity::Warning, 120, 9, "the file declares 5 frames but holds 2; the 2 present are used"}}},
        {"synthetic/synthetic_frames_declared_lt_lines.bvh",
         true,
         18,
         57,
         2,
         0.033333,
         {{Severity::Warning, 120, 9, "the file declares 1 frame but holds 2; the 2 present are used"}}},
        {"synthetic/synthetic_frames_on_one_line.bvh", true, 18, 57, 2, 0.033333, {}},
        {"synthetic/synthetic_lowercase_keywords.bvh", true, 18, 57, 2, 0.033333, {}},
        {"synthetic/synthetic_missing_motion.bvh",
         false,
         0,
         0,
         0,
         0,
         {{Severity::Error, 119, 1, "no MOTION section: the file ends after the hierarchy"}}},
        {"synthetic/synthetic_multiple_roots.bvh", true, 36, 114, 2, 0.033333, {}},
        {"synthetic/synthetic_nan_values.bvh",
         false,
         0,
         0,
         0,
         0,
         {{Severity::Error, 122, 18, "frame 1, Zrotation of joint 'Hips': 'nan' is NaN (not a number)"}}},
        {"synthetic/synthetic_no_trailing_newline.bvh", true, 18, 57, 2, 0.033333, {}},
        {"synthetic/synthetic_truncated_last_frame.bvh",
         true,
         18,
         57,
         1,
         0.033333,
         {{Severity::Warning, 123, 1,
           "the last frame is cut short on this line: it holds 29 of 57 values and is dropped"}}},
        {"synthetic/synthetic_utf8_bom.bvh", true, 18, 57, 2, 0.033333, {}},
        {"synthetic/synthetic_zero_frames.bvh",
         false,
         0,
         0,
         0,
         0,
         {{Severity::Error, 120, 9, "the file declares 0 frames and holds none: there is no motion to use"}}},
    };
    return table;
}

}  // namespace

TEST(BvhSharedEdge, EveryEdgeFileHasAnExpectation) {
    REQUIRE_SHARED_DATA();
    std::vector<std::string> listed;
    for (const Expected& e : expectations()) listed.push_back(e.file);
    std::vector<std::string> present;
    for (const char* folder : {"derived", "real", "synthetic"})
        for (const std::string& name : bvhFilesIn(kEdge + folder)) present.push_back(std::string(folder) + "/" + name);
    std::sort(listed.begin(), listed.end());
    EXPECT_EQ(present, listed);
}

TEST(BvhSharedEdge, EachFileGivesItsExpectedOutcome) {
    REQUIRE_SHARED_DATA();
    for (const Expected& e : expectations()) {
        SCOPED_TRACE(e.file);
        std::string text;
        ASSERT_TRUE(readFile(kEdge + e.file, text));
        const BvhParseResult r = parseBvh(text, e.file);
        ASSERT_EQ(r.ok(), e.ok) << (r.diagnostics.empty() ? "" : r.diagnostics.back().toString());
        ASSERT_EQ(r.diagnostics.size(), e.diagnostics.size())
            << (r.diagnostics.empty() ? "" : r.diagnostics[0].toString());
        for (std::size_t i = 0; i < e.diagnostics.size(); ++i) {
            const auto& [severity, line, column, part] = e.diagnostics[i];
            const Diagnostic& d = r.diagnostics[i];
            EXPECT_EQ(d.file, e.file);
            EXPECT_EQ(d.severity, severity);
            EXPECT_EQ(d.line, line) << d.toString();
            EXPECT_EQ(d.column, column) << d.toString();
            EXPECT_NE(d.message.find(part), std::string::npos) << d.toString();
        }
        if (!e.ok) continue;
        const Motion& m = *r.motion;
        EXPECT_EQ(static_cast<int>(m.joints.size()), e.joints);
        EXPECT_EQ(m.channelCount, e.channels);
        EXPECT_EQ(m.frameCount, e.frames);
        EXPECT_DOUBLE_EQ(m.frameTime, e.frameTime);
        // Values agree with an independent naive reading of the same text.
        std::vector<double> naive = naiveFrameValues(text);
        naive.resize(std::min(naive.size(), m.frames.size()));
        EXPECT_EQ(m.frames, naive);
    }
}

TEST(BvhSharedEdge, NamedValuesOfSomeFiles) {
    REQUIRE_SHARED_DATA();
    {
        const Motion m =
            *parseFile(kEdge + "derived/derived_3ch_root_sciE__threejs_pirouette_4bd7c4d_first3frames.bvh").motion;
        EXPECT_EQ(m.joints[0].name, "hip");
        EXPECT_EQ(m.joints[0].channels.size(), 3u);  // a root with only rotations
        EXPECT_EQ(m.joints[0].channels[0], ChannelType::Zrotation);
        EXPECT_DOUBLE_EQ(m.frame(0)[3], -0.188090882288002);
        EXPECT_DOUBLE_EQ(m.frame(2)[57], 1.22754338871176);
    }
    {
        const Motion m = *parseFile(kEdge + "real/minimal_2joints__bvh_anim_test_simple.bvh").motion;
        EXPECT_EQ(m.joints[1].name, "End");  // a joint named like the End Site keyword
        EXPECT_EQ(m.endSites.size(), 1u);
        EXPECT_EQ(m.endSites[0].offset, Eigen::Vector3d(0, 0, 30));
        EXPECT_EQ(m.frame(1)[8], 1.0);
    }
    {
        const Motion m = *parseFile(kEdge + "real/mixed_rot_orders_XYZ_YXZ__animated_drawings_fair1_zombie.bvh").motion;
        // Two rotation orders in one file: each joint keeps its own.
        std::map<std::vector<ChannelType>, int> orders;
        for (const Joint& j : m.joints) {
            std::vector<ChannelType> rotations;
            for (ChannelType c : j.channels)
                if (isRotation(c)) rotations.push_back(c);
            ++orders[rotations];
        }
        EXPECT_EQ(orders.size(), 2u);
        EXPECT_EQ(orders.count({ChannelType::Xrotation, ChannelType::Yrotation, ChannelType::Zrotation}), 1u);
        EXPECT_EQ(orders.count({ChannelType::Yrotation, ChannelType::Xrotation, ChannelType::Zrotation}), 1u);
        EXPECT_DOUBLE_EQ(m.frame(0)[1], -113.8641);
    }
    {
        const Motion m = *parseFile(kEdge + "real/mixed_eol__cmu_walk_120fps__bvh-matlab_walk.bvh").motion;
        EXPECT_EQ(m.joints[30].name, "RThumb");
        EXPECT_NEAR(m.fps(), 120.0, 1e-3);
        EXPECT_DOUBLE_EQ(m.frame(0)[0], 10.4194);
        EXPECT_DOUBLE_EQ(m.frame(343)[95], 3.3779);
    }
    {
        const Motion m = *parseFile(kEdge + "real/odd_frametime_0.008342__animated_drawings_fair1_jumping.bvh").motion;
        EXPECT_NEAR(m.fps(), 119.875, 1e-3);
    }
    {
        const Motion m = *parseFile(kEdge + "real/minimal_20frames_trailing_space__usdBVHAnim_test_bvh.bvh").motion;
        EXPECT_EQ(m.joints[1].name, "Foo");
        EXPECT_EQ(m.joints[0].channels[3], ChannelType::Xrotation);  // XYZ order
        EXPECT_DOUBLE_EQ(m.frame(19)[7], 89.999996);
    }
}

TEST(BvhSharedEdge, CrlfAndLfCopiesParseToIdenticalValues) {
    REQUIRE_SHARED_DATA();
    const Motion crlf = *parseFile(kEdge + "real/crlf_tab_after_colon__bvh-python_test_mocapbank.bvh").motion;
    const Motion lf = *parseFile(kEdge + "real/lf_no_trailing_spaces__bvh_anim_test_mocapbank.bvh").motion;
    ASSERT_EQ(crlf.joints.size(), lf.joints.size());
    for (std::size_t j = 0; j < lf.joints.size(); ++j) {
        EXPECT_EQ(crlf.joints[j].name, lf.joints[j].name);
        EXPECT_EQ(crlf.joints[j].offset, lf.joints[j].offset);
        EXPECT_EQ(crlf.joints[j].channels, lf.joints[j].channels);
    }
    EXPECT_EQ(crlf.frameTime, lf.frameTime);
    EXPECT_EQ(crlf.frames, lf.frames);
}

TEST(BvhSharedEdge, SyntheticVariantsEqualTheirSource) {
    REQUIRE_SHARED_DATA();
    // Every synthetic file is an edit of the bvhio example; where the edit keeps the data,
    // the data must come out identical.
    const Motion source = *parseFile(kEdge + "real/blank_lines_tab_separated_2frames__bvhio_example.bvh").motion;
    for (const char* name :
         {"synthetic_cr_only_eol", "synthetic_crlf_eol", "synthetic_utf8_bom", "synthetic_no_trailing_newline",
          "synthetic_lowercase_keywords", "synthetic_frames_on_one_line", "synthetic_frames_declared_gt_lines",
          "synthetic_frames_declared_lt_lines"}) {
        SCOPED_TRACE(name);
        const BvhParseResult r = parseFile(kEdge + "synthetic/" + name + ".bvh");
        ASSERT_TRUE(r.ok());
        const Motion& m = *r.motion;
        ASSERT_EQ(m.joints.size(), source.joints.size());
        for (std::size_t j = 0; j < m.joints.size(); ++j) {
            EXPECT_EQ(m.joints[j].name, source.joints[j].name);
            EXPECT_EQ(m.joints[j].offset, source.joints[j].offset);
        }
        EXPECT_EQ(m.frames, source.frames);
    }
    // The dummy root adds one fixed joint above the same skeleton and data.
    const Motion dummy = *parseFile(kEdge + "synthetic/synthetic_dummy_root_0_channels.bvh").motion;
    EXPECT_EQ(dummy.joints[0].name, "Armature");
    EXPECT_TRUE(dummy.joints[0].channels.empty());
    EXPECT_EQ(dummy.joints[1].parent, 0);
    EXPECT_EQ(dummy.frames, source.frames);
    // Two roots: the second copy's columns follow the first's.
    const Motion two = *parseFile(kEdge + "synthetic/synthetic_multiple_roots.bvh").motion;
    EXPECT_EQ(two.joints[18].name, "Hips2");
    EXPECT_EQ(two.joints[18].parent, -1);
    EXPECT_EQ(two.joints[18].firstChannel, 57);
    for (int f = 0; f < 2; ++f)
        EXPECT_EQ(std::vector<double>(two.frame(f), two.frame(f) + 57),
                  std::vector<double>(source.frame(f), source.frame(f) + 57));
    // The truncated file keeps its first, complete frame.
    const Motion cut = *parseFile(kEdge + "synthetic/synthetic_truncated_last_frame.bvh").motion;
    EXPECT_EQ(std::vector<double>(cut.frame(0), cut.frame(0) + 57),
              std::vector<double>(source.frame(0), source.frame(0) + 57));
}

TEST(BvhSharedBandai, EveryWalkParsesCleanlyWithTheDocumentedSkeleton) {
    REQUIRE_SHARED_DATA();
    const std::vector<std::string> names = {
        "joint_Root", "Hips",   "Spine",      "Chest",      "Neck",       "Head",   "Shoulder_L", "UpperArm_L",
        "LowerArm_L", "Hand_L", "Shoulder_R", "UpperArm_R", "LowerArm_R", "Hand_R", "UpperLeg_L", "LowerLeg_L",
        "Foot_L",     "Toes_L", "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};
    const std::vector<ChannelType> order = {ChannelType::Xposition, ChannelType::Yposition, ChannelType::Zposition,
                                            ChannelType::Zrotation, ChannelType::Xrotation, ChannelType::Yrotation};
    const std::vector<std::string> files = bvhFilesIn(kBandai);
    EXPECT_EQ(files.size(), 30u);
    for (const std::string& file : files) {
        SCOPED_TRACE(file);
        std::string text;
        ASSERT_TRUE(readFile(kBandai + file, text));
        const BvhParseResult r = parseBvh(text, file);
        ASSERT_TRUE(r.ok());
        EXPECT_TRUE(r.diagnostics.empty()) << r.diagnostics.front().toString();
        const Motion& m = *r.motion;
        ASSERT_EQ(m.joints.size(), names.size());
        for (std::size_t j = 0; j < names.size(); ++j) {
            EXPECT_EQ(m.joints[j].name, names[j]);
            EXPECT_EQ(m.joints[j].channels, order);
        }
        EXPECT_EQ(m.endSites.size(), 5u);
        EXPECT_NEAR(m.fps(), 30.0, 1e-4);
        // The frame count is the header's, and the number of data lines.
        const std::size_t header = text.find("Frames:");
        EXPECT_EQ(m.frameCount, std::stoi(text.substr(header + 7)));
        const std::vector<double> naive = naiveFrameValues(text);
        EXPECT_EQ(m.frames, naive);
        // The dummy root never turns; it stays put too, except in normal_002 (the 31-frame
        // non-walk), where it slides along +Z by 5.25447 per frame.
        const bool slides = file == "dataset-1_walk_normal_002.bvh";
        for (int f = 0; f < m.frameCount; ++f)
            for (int c = 0; c < 6; ++c)
                if (!(slides && c == 2)) {
                    ASSERT_EQ(m.frame(f)[c], 0.0) << "frame " << f;
                }
        if (slides) {
            EXPECT_DOUBLE_EQ(m.frame(1)[2], 5.25447);
        }
        // The memory rule holds on real data.
        Motion skeleton = m;
        skeleton.frames = std::vector<double>();
        EXPECT_LE(static_cast<double>(m.memoryBytes()), 1.2 * static_cast<double>(m.frames.size() * sizeof(double)) +
                                                            static_cast<double>(skeleton.memoryBytes()));
    }
    // The one clip that is not a walk is still a valid file: 31 frames.
    EXPECT_EQ(parseFile(kBandai + "dataset-1_walk_normal_002.bvh").motion->frameCount, 31);
}

TEST(BvhSharedBandai, WriterRoundTripOnEveryWalk) {
    REQUIRE_SHARED_DATA();
    for (const std::string& file : bvhFilesIn(kBandai)) {
        SCOPED_TRACE(file);
        const Motion m = *parseFile(kBandai + file).motion;
        // The files print 6 significant digits at most; 9 reproduces every value exactly.
        const Motion again = readBvh(writeBvh(m, 9), "again.bvh");
        EXPECT_EQ(again.frames, m.frames);
        EXPECT_EQ(again.frameTime, m.frameTime);
        ASSERT_EQ(again.joints.size(), m.joints.size());
        for (std::size_t j = 0; j < m.joints.size(); ++j) {
            EXPECT_EQ(again.joints[j].name, m.joints[j].name);
            EXPECT_EQ(again.joints[j].parent, m.joints[j].parent);
            EXPECT_EQ(again.joints[j].offset, m.joints[j].offset);
        }
        ASSERT_EQ(again.endSites.size(), m.endSites.size());
        for (std::size_t s = 0; s < m.endSites.size(); ++s) EXPECT_EQ(again.endSites[s].offset, m.endSites[s].offset);
    }
}

TEST(BvhSharedEdge, WriterRoundTripOnEveryReadableEdgeFile) {
    REQUIRE_SHARED_DATA();
    for (const Expected& e : expectations()) {
        if (!e.ok) continue;
        SCOPED_TRACE(e.file);
        const Motion m = *parseFile(kEdge + e.file).motion;
        const BvhParseResult again = parseBvh(writeBvh(m, 17), "again.bvh");
        ASSERT_TRUE(again.ok());
        EXPECT_TRUE(again.diagnostics.empty());
        EXPECT_EQ(again.motion->frames, m.frames);
        EXPECT_EQ(again.motion->joints.size(), m.joints.size());
    }
}
