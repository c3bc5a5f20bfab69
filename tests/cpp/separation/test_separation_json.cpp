// SourceSignals' one JSON form (separation_json.hpp): save -> load gives the same bits, and every
// broken field is a json_read::FieldError naming its path, never an exception of nlohmann::json.
#include "separation_json.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace anechoic;
using nlohmann::json;

namespace {

SourceSignals someSources() {
    SourceSignals s;
    s.period = 100;
    s.coefficients = Eigen::MatrixXcd::Zero(3, 8);
    for (int j = 0; j < 3; ++j)
        for (int k = 1; k < 8; ++k) s.coefficients(j, k) = {std::sin(1.0 + j * k), std::cos(0.3 * k - j) / 3.0};
    return s;
}

std::string errorOf(const json& j) {
    try {
        json_read::read<SourceSignals>(j, "sources");
    } catch (const json_read::FieldError& error) {
        return error.what();
    }
    return "";
}

}  // namespace

TEST(SeparationJson, SourcesRoundTripExactlyInTheModelFileForm) {
    const SourceSignals s = someSources();
    const json j = s;
    EXPECT_EQ(j["period"], 100);
    EXPECT_EQ(j["bandLimit"], 7);
    ASSERT_EQ(j["coefficients"].size(), 3u);
    ASSERT_EQ(j["coefficients"][1].size(), 16u);  // re, im of k = 0..7
    EXPECT_EQ(j["coefficients"][1][3].get<double>(), s.coefficients(1, 1).imag());
    const SourceSignals back = json::parse(j.dump()).get<SourceSignals>();
    EXPECT_EQ(back.period, s.period);
    EXPECT_TRUE(back.coefficients == s.coefficients);  // every bit: dump writes round-trip digits
}

TEST(SeparationJson, BrokenFieldsAreNamedWithTheirPath) {
    const json good = someSources();
    json j = good;
    j.erase("period");
    EXPECT_EQ(errorOf(j), "sources has no field 'period'");
    j = good;
    j["period"] = "100";
    EXPECT_EQ(errorOf(j), "sources.period is not an integer");
    j = good;
    j["period"] = 4294967296LL;  // would wrap to 0 as an int
    EXPECT_EQ(errorOf(j), "sources.period is 4294967296, outside 2..1048576");
    j = good;
    j["bandLimit"] = 51;
    EXPECT_EQ(errorOf(j), "sources.bandLimit is 51, outside 0..50");
    j = good;
    j["coefficients"][2][5] = nullptr;
    EXPECT_EQ(errorOf(j), "sources.coefficients[2][5] is not a number");
    j = good;
    j["coefficients"][1].erase(0);
    EXPECT_EQ(errorOf(j), "sources.coefficients[1] has 15 values, expected 16");
    j = good;
    j["coefficients"] = json::array();
    EXPECT_EQ(errorOf(j), "sources.coefficients must be a non-empty array (one row per source)");
    EXPECT_EQ(errorOf(json::array()), "sources is not an object");
}
