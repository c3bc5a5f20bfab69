// BVH text in and out. The accepted grammar, every diagnostic (error or warning, and
// why) and the limits are documented in docs/bvh.md.
#pragma once

#include "diagnostics.hpp"
#include "motion.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace anechoic {

// Bounds that keep hostile or corrupt input from exhausting memory; exceeding one is an
// error whose message states the limit.
struct BvhLimits {
    std::size_t maxBytes = std::size_t(512) << 20;  // 512 MiB of text
    int maxJoints = 1000;                           // JOINTs + ROOTs, and separately End Sites
    int maxChannelsPerJoint = 64;
    std::size_t maxValues = std::size_t(64) << 20;  // channel values in all frames (512 MiB as doubles)
};

struct BvhParseResult {
    std::optional<Motion> motion;         // empty when an error made the file unusable
    std::vector<Diagnostic> diagnostics;  // warnings in the order found, then the error if any
    bool ok() const { return motion.has_value(); }
};

// Never throws on bad input: every problem becomes a located diagnostic. A result holds at
// most one error, and then no motion.
BvhParseResult parseBvh(std::string_view text, const std::string& fileName = "", const BvhLimits& limits = {});

// Like parseBvh, but throws InputError with the error; warnings are dropped.
Motion readBvh(std::string_view text, const std::string& fileName = "", const BvhLimits& limits = {});

// BVH text (LF line ends, two-space indent, "C" number format) that this parser, three.js
// BVHLoader and Blender read. Values are printed with `precision` significant digits (1..17;
// 17 reproduces every double exactly), so parse(write(m)) equals m to that precision.
std::string writeBvh(const Motion& motion, int precision = 9);

}  // namespace anechoic
