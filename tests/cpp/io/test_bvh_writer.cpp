// The BVH writer's number text: the same characters as printf("%.<precision>g") in the "C"
// locale for every precision, magnitude, rounding tie and digit-window boundary, and values
// that read back within the written precision. (The writer formats numbers itself because
// iostreams and printf are slow in wasm; see NumberWriter in wasm/core/io/bvh.cpp.)
#include "bvh.hpp"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

using namespace anechoic;

namespace {

// One joint with one channel, one value per frame, so each frame line is one number.
Motion columnOf(const std::vector<double>& values) {
    Motion m;
    m.joints = {Joint{"root", -1, Eigen::Vector3d(0, 0, 0), {ChannelType::Xposition}, 0}};
    m.endSites = {EndSite{0, Eigen::Vector3d(0, 1, 0)}};
    m.channelCount = 1;
    m.frameCount = static_cast<int>(values.size());
    m.frameTime = 1.0 / 120.0;
    m.frames = values;
    return m;
}

std::vector<std::string> frameLines(const std::string& text) {
    std::istringstream in(text.substr(text.find("Frame Time:")));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> lines;
    while (std::getline(in, line)) lines.push_back(line);
    return lines;
}

std::string printfG(double v, int precision) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, v == 0.0 ? 0.0 : v);
    return buffer;
}

// Values that test every path: random magnitudes 1e-30..1e30, exact decimal ties, numbers a
// hair either side of a rounding tie or of a power of ten, integers, extremes.
std::vector<double> testValues() {
    std::vector<double> values = {
        0.5,      1.5,       2.5,        0.125,          0.375,   1e-5,     1e-4,    9.5e-5,   99.5,
        999999.5, 9.9999995, 9.99999949, 0.000099999995, 123456,  1234567,  360,     -180,     1e15,
        1e16,     1e22,      1e23,       DBL_MAX,        DBL_MIN, 4.9e-324, 1.0 / 3, -2.0 / 7, 0.1,
        0.2,      0.3,       1e-7,       170.99999999};
    for (double v : {1.0, 10.0, 100.0, 1e5, 1e6, 1e9, 1e-3}) {
        values.push_back(std::nextafter(v, 0.0));
        values.push_back(std::nextafter(v, 2 * v));
    }
    std::mt19937_64 random(8);
    for (int i = 0; i < 20000; ++i) {
        const double mantissa = static_cast<double>(random() >> 11) * 0x1.0p-53;  // [0, 1)
        const int decade = static_cast<int>(random() % 61) - 30;
        values.push_back((random() & 1 ? -1.0 : 1.0) * mantissa * std::pow(10.0, decade));
    }
    // Short decimals as a motion-capture file holds them: ties at every written precision.
    for (int i = 0; i < 5000; ++i)
        values.push_back(static_cast<double>(static_cast<int>(random() % 2000001) - 1000000) / 1000.0);
    std::vector<double> both = values;
    for (double v : values) both.push_back(-v);
    return both;
}

}  // namespace

TEST(BvhWriterNumbers, SameTextAsPrintfAtEveryPrecision) {
    const std::vector<double> values = testValues();
    const Motion m = columnOf(values);
    for (int precision = 1; precision <= 17; ++precision) {
        SCOPED_TRACE("precision " + std::to_string(precision));
        const std::vector<std::string> lines = frameLines(writeBvh(m, precision));
        ASSERT_EQ(lines.size(), values.size());
        for (std::size_t i = 0; i < values.size(); ++i)
            ASSERT_EQ(lines[i], printfG(values[i], precision)) << "value " << i << " = " << printfG(values[i], 17);
    }
}

TEST(BvhWriterNumbers, OffsetsAndFrameTimeUseTheSameFormat) {
    Motion m = columnOf({1.0});
    m.joints[0].offset = Eigen::Vector3d(-1.0 / 3.0, 1e-7, 12345678.9);
    m.endSites[0].offset = Eigen::Vector3d(0.1, -0.0, 2.5);
    const std::string text = writeBvh(m, 6);
    EXPECT_NE(text.find("  OFFSET -0.333333 1e-07 1.23457e+07\n"), std::string::npos) << text;
    EXPECT_NE(text.find("    OFFSET 0.1 0 2.5\n"), std::string::npos) << text;
    EXPECT_NE(text.find("Frame Time: 0.00833333\n"), std::string::npos) << text;
}

TEST(BvhWriterNumbers, ValuesReadBackWithinTheWrittenPrecision) {
    std::vector<double> values;  // DBL_MAX rounded to few digits is beyond the doubles
    for (double v : testValues())
        if (std::fabs(v) < 1e300) values.push_back(v);
    const Motion m = columnOf(values);
    for (int precision : {1, 3, 6, 9, 12, 15, 16, 17}) {
        SCOPED_TRACE("precision " + std::to_string(precision));
        const Motion again = readBvh(writeBvh(m, precision));
        ASSERT_EQ(again.frames.size(), values.size());
        // Half a unit in the last written digit, relative to the value (and the parser's own
        // correctly rounded reading adds at most half an ulp).
        const double relative = 0.5 * std::pow(10.0, 1 - precision) + DBL_EPSILON;
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (std::fabs(values[i]) < DBL_MIN) continue;  // subnormals hold fewer digits than asked
            ASSERT_LE(std::fabs(again.frames[i] - values[i]), relative * std::fabs(values[i]))
                << printfG(values[i], 17);
        }
        if (precision == 17) {
            EXPECT_EQ(again.frames, m.frames);
        }
    }
}

TEST(BvhWriterNumbers, NegativeZeroIsZeroAndNonFiniteNumbersAreRefused) {
    EXPECT_EQ(frameLines(writeBvh(columnOf({-0.0, 0.0})))[0], "0");
    Motion m = columnOf({1.0});
    m.frames[0] = INFINITY;
    EXPECT_THROW(writeBvh(m), std::invalid_argument);
    m = columnOf({1.0});
    m.joints[0].offset.y() = NAN;
    EXPECT_THROW(writeBvh(m), std::invalid_argument);
    m = columnOf({1.0});
    m.endSites[0].offset.x() = -INFINITY;
    EXPECT_THROW(writeBvh(m), std::invalid_argument);
    m = columnOf({1.0});
    m.frameTime = INFINITY;
    EXPECT_THROW(writeBvh(m), std::invalid_argument);
}
