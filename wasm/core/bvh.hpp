// BVH text in and out.
#pragma once

#include "diagnostics.hpp"
#include "motion.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace anechoic {

struct BvhLimits {
    std::size_t maxBytes = std::size_t(512) << 20;  // 512 MiB of text
    int maxJoints = 1000;
    std::size_t maxValues = std::size_t(64) << 20;  // channel values in all frames
};

struct BvhParseResult {
    std::optional<Motion> motion;          // empty when an error made the file unusable
    std::vector<Diagnostic> diagnostics;   // warnings (and the error, if any), in file order
    bool ok() const { return motion.has_value(); }
};

// Never throws on bad input: every problem becomes a located diagnostic.
BvhParseResult parseBvh(std::string_view text, const std::string& fileName = "", const BvhLimits& limits = {});

// Like parseBvh, but throws InputError with the first error.
Motion readBvh(std::string_view text, const std::string& fileName = "", const BvhLimits& limits = {});

// Round trip parse(write(m)) reproduces m to `precision` significant digits.
std::string writeBvh(const Motion& motion, int precision = 9);

}  // namespace anechoic
