// Labels under the user's control (labels.hpp): the named layouts, templates, regular expressions
// with named groups, a folder per style, CSV and JSON label files, and the errors that name what
// and where. Every file name here is made by the test.
#include "labels.hpp"
#include "synthetic_walker.hpp"

#include <gtest/gtest.h>

using namespace anechoic;

namespace {

// The error message of `f()`, or "" when it does not throw std::invalid_argument.
template <class F>
std::string thrown(F f) {
    try {
        f();
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

void expectLabel(const FileLabel& f, const std::string& actor, const std::string& style, const std::string& take) {
    EXPECT_TRUE(f.ok()) << f.error;
    EXPECT_EQ(f.label.actor, actor);
    EXPECT_EQ(f.label.style, style);
    EXPECT_EQ(f.label.take, take);
}

}  // namespace

TEST(Labels, TheTwoFailingLayoutsAreReadByTheirRules) {
    // The default guess reads <actor>_<style>_<take>: wrong for these two layouts (issue 17 item 4).
    EXPECT_EQ(labelFromFileName("neutral_01_000.bvh").style, "01");
    EXPECT_EQ(labelFromFileName("walk_sad_050_050.bvh").style, "050");
    expectLabel(labelFiles({"neutral_01_000.bvh"}, "style_actor_take")[0], "01", "neutral", "000");
    expectLabel(labelFiles({"walk_sad_050_050.bvh"}, "walk_{style}_*_{take}")[0], "", "sad", "050");
    expectLabel(labelFiles({"walk_sad_050_050.bvh"}, R"(walk_(?<style>[a-z]+)_(?<actor>\d+)_(?<take>\d+))")[0], "050",
                "sad", "050");
}

TEST(Labels, NamedLayoutsKeepStylesWithUnderscores) {
    const std::vector<FileLabel> sat = labelFiles({"/data/not_confident_s07_2.BVH", "happy_a1_3"}, "style_actor_take");
    expectLabel(sat[0], "s07", "not_confident", "2");
    expectLabel(sat[1], "a1", "happy", "3");
    const std::vector<FileLabel> ast = labelFiles({"C:\\mocap\\anna_not_confident_03.bvh"}, "actor_style_take");
    expectLabel(ast[0], "anna", "not_confident", "03");
    const FileLabel few = labelFiles({"/data/happy_2.bvh"}, "actor_style_take")[0];
    EXPECT_FALSE(few.ok());
    EXPECT_TRUE(contains(few.error, "\"happy_2.bvh\"")) << few.error;
    EXPECT_TRUE(contains(few.error, "2 parts")) << few.error;
    const FileLabel empty = labelFiles({"happy__2.bvh"}, "style_actor_take")[0];
    EXPECT_FALSE(empty.ok());
    EXPECT_TRUE(contains(empty.error, "empty part")) << empty.error;
}

TEST(Labels, FolderPerStyle) {
    const std::vector<FileLabel> f =
        labelFiles({"corpus/sad/anna_02.bvh", "C:\\x\\happy\\t1.bvh", "loose.bvh"}, "folder");
    expectLabel(f[0], "anna", "sad", "02");
    expectLabel(f[1], "", "happy", "t1");
    EXPECT_FALSE(f[2].ok());
    EXPECT_TRUE(contains(f[2].error, "\"loose.bvh\" is not in a folder")) << f[2].error;
}

TEST(Labels, TemplatesMustMatchTheWholeName) {
    const std::vector<FileLabel> f = labelFiles({"S07-Fear-T2.bvh", "S07_Fear_T2.bvh"}, "{actor}-{style}-T{take}");
    expectLabel(f[0], "S07", "Fear", "2");
    EXPECT_FALSE(f[1].ok());
    EXPECT_TRUE(contains(f[1].error, "\"S07_Fear_T2.bvh\" does not match the label pattern")) << f[1].error;
    EXPECT_TRUE(contains(thrown([] { parseLabelRule("{mood}_{take}"); }), "unknown field {mood}"));
    EXPECT_TRUE(contains(thrown([] { parseLabelRule("{actor}_{take}"); }), "no {style} field"));
    EXPECT_TRUE(contains(thrown([] { parseLabelRule("{style"); }), "'{' without '}'"));
}

TEST(Labels, RegularExpressionsWithNamedGroups) {
    const std::string rule = R"((?<actor>[A-Z]\d+)(?:-x)?-(?<style>[a-z]+)(?<take>\d*))";
    const std::vector<FileLabel> f = labelFiles({"/d/S3-x-sad7.bvh", "S3-angry.bvh", "s3-angry.bvh"}, rule);
    expectLabel(f[0], "S3", "sad", "7");
    expectLabel(f[1], "S3", "angry", "");
    EXPECT_FALSE(f[2].ok());
    EXPECT_TRUE(contains(f[2].error, "\"s3-angry.bvh\" does not match the label regular expression")) << f[2].error;
    // Groups are counted past escaped and bracketed parentheses.
    expectLabel(labelFiles({"(a)_b[x]_1"}, R"(\((?<actor>[^)(])\)_(?<style>b[(]?\[x\])_(?<take>1))")[0], "a", "b[x]",
                "1");
    // With a '/', the end of the path from a folder boundary.
    const std::vector<FileLabel> p = labelFiles({"/data/sad/anna_02.bvh", "C:\\d\\happy\\bob_1.bvh", "anna_02.bvh"},
                                                R"((?<style>[^/]+)/(?<actor>[^/_]+)_(?<take>\d+)\.bvh)");
    expectLabel(p[0], "anna", "sad", "02");
    expectLabel(p[1], "bob", "happy", "1");
    EXPECT_FALSE(p[2].ok());
    EXPECT_TRUE(contains(thrown([] { parseLabelRule(R"((?<actor>\w+)_(?<take>\d+))"); }), "no (?<style>...) group"));
    EXPECT_TRUE(contains(thrown([] { parseLabelRule(R"([a-z]+_\d+)"); }), "no (?<style>...) group"));
    EXPECT_TRUE(contains(thrown([] { parseLabelRule(R"((?<mood>\w+))"); }), "unknown group (?<mood>)"));
    EXPECT_TRUE(contains(thrown([] { parseLabelRule(R"((?<style>\w+)_(?<style>\w+))"); }), "two groups named style"));
    EXPECT_TRUE(contains(thrown([] { parseLabelRule(R"((?<style>[a-z+)"); }), "does not compile"));
}

TEST(Labels, CsvLabelFile) {
    const std::string csv =
        "\xEF\xBB\xBF"
        "File;Style;Actor;Take\r\n"
        "takes/t01.bvh; sad ;anna;1\r\n"
        "\r\n"
        "t02;\"not; confident\";bob;2\r\n"
        "t03.bvh;neutral;\"c\"\"d\";3\r\n";
    const LabelTable table = readLabelTable(csv, "labels.csv");
    ASSERT_EQ(table.rows.size(), 3u);
    EXPECT_EQ(table.rows[1].where, "labels.csv line 4");
    const std::vector<std::string> paths{"/x/takes/t01.bvh", "/x/other/t02.bvh", "t03.bvh", "t04.bvh"};
    const std::vector<FileLabel> f = labelFilesFromTable(paths, table);
    expectLabel(f[0], "anna", "sad", "1");
    expectLabel(f[1], "bob", "not; confident", "2");
    expectLabel(f[2], "c\"d", "neutral", "3");
    EXPECT_FALSE(f[3].ok());
    EXPECT_EQ(f[3].error, "no row of labels.csv names \"t04.bvh\"");

    EXPECT_TRUE(
        contains(thrown([&] { labelFilesFromTable({"/x/t01.bvh"}, readLabelTable("file,style\nt09,sad\n", "l.csv")); }),
                 "l.csv line 2: \"t09\" is none of the 1 files given"));
    EXPECT_TRUE(contains(
        thrown([&] {
            labelFilesFromTable({"/a/t01.bvh", "/b/t01.bvh"}, readLabelTable("file,style\nt01,sad\n", "l.csv"));
        }),
        "names 2 files"));
    EXPECT_TRUE(contains(thrown([] { readLabelTable("file,mood\nt01,sad\n", "l.csv"); }),
                         "l.csv line 1: the header names no style column"));
    EXPECT_TRUE(contains(thrown([] { readLabelTable("file,style\nt01,sad,x\n", "l.csv"); }),
                         "l.csv line 2: 3 fields, the header has 2"));
    EXPECT_TRUE(contains(thrown([] { readLabelTable("file,style\nt01,\n", "l.csv"); }), "l.csv line 2: no style"));
    EXPECT_TRUE(contains(thrown([] { readLabelTable("file,style\nt01,sad\n\nt01,happy\n", "l.csv"); }),
                         "l.csv line 4: \"t01\" again (first at l.csv line 2)"));
    EXPECT_TRUE(contains(thrown([] { readLabelTable("file,style\n\"t01,sad\n", "l.csv"); }), "a quote is not closed"));
}

TEST(Labels, JsonLabelFile) {
    const std::vector<std::string> paths{"a/t1.bvh", "a/t2.bvh"};
    const std::vector<FileLabel> arr =
        labelFilesFromTable(paths, readLabelTable(R"([{"file": "t1.bvh", "style": "sad", "actor": "anna", "take": 1},
                                  {"file": "a/t2.bvh", "style": "happy"}])",
                                                  "labels.json"));
    expectLabel(arr[0], "anna", "sad", "1");
    expectLabel(arr[1], "", "happy", "");
    const std::vector<FileLabel> obj =
        labelFilesFromTable(paths, readLabelTable(R"({"t1": "sad", "t2": {"style": "old", "actor": "b"}})", "l.json"));
    expectLabel(obj[0], "", "sad", "");
    expectLabel(obj[1], "b", "old", "");
    EXPECT_TRUE(contains(thrown([] { readLabelTable(R"([{"file": "t1", "style": "sad"},)", "l.json"); }),
                         "l.json: not valid JSON"));
    EXPECT_TRUE(contains(thrown([] { readLabelTable(R"([{"file": "t1", "mood": "sad"}])", "l.json"); }),
                         "l.json entry 1: unknown key \"mood\""));
    EXPECT_TRUE(contains(thrown([] { readLabelTable(R"([{"file": "t1"}])", "l.json"); }), "l.json entry 1: no style"));
    EXPECT_TRUE(contains(thrown([&] { labelFilesFromTable(paths, readLabelTable(R"({"t9": "sad"})", "l.json")); }),
                         "l.json entry \"t9\": \"t9\" is none of the 2 files given"));
}

TEST(Labels, DatasetMarksAFileTheRuleDoesNotMatchUnusable) {
    const Motion walk = synthetic::makeWalk(4.0);
    DatasetOptions options;
    options.labelPattern = "style_actor_take";
    std::vector<TrialInput> inputs(3);
    inputs[0].name = "neutral_01_000.bvh";
    inputs[1].name = "sad_2.bvh";
    inputs[2].name = "x.bvh";
    inputs[2].label = TrialLabel{"a", "happy", "1"};
    for (TrialInput& input : inputs) input.motion = &walk;
    const Dataset d = buildDataset(inputs, options);
    ASSERT_EQ(d.trials.size(), 3u);
    EXPECT_TRUE(d.trials[0].usable) << d.trials[0].reason;
    EXPECT_EQ(d.trials[0].label.style, "neutral");
    EXPECT_EQ(d.trials[0].label.actor, "01");
    EXPECT_EQ(d.neutralStyle, "neutral");
    EXPECT_FALSE(d.trials[1].usable);
    EXPECT_TRUE(contains(d.trials[1].reason, "\"sad_2.bvh\" does not match the label rule style_actor_take"))
        << d.trials[1].reason;
    EXPECT_TRUE(d.trials[2].usable);  // an edited label wins over the rule
    EXPECT_EQ(d.trials[2].label.style, "happy");
    options.labelPattern = "(?<style>[a-z";
    EXPECT_THROW(buildDataset(inputs, options), std::invalid_argument);
}
