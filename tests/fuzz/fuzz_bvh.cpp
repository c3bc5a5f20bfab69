// libFuzzer target: parseBvh on arbitrary bytes must never crash, hang or break its own
// invariants, and whatever it accepts must survive writeBvh -> parseBvh unchanged.
// Build and run: see docs/bvh.md ("Fuzzing").
#include "bvh.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

using namespace anechoic;

namespace {
void check(bool condition) {
    if (!condition) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    BvhLimits limits;
    limits.maxValues = std::size_t(1) << 20;  // keep each input cheap; the limit path is exercised too
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const BvhParseResult result = parseBvh(text, "fuzz.bvh", limits);
    int errors = 0;
    for (const Diagnostic& d : result.diagnostics) {
        errors += d.severity == Severity::Error;
        check(!d.message.empty());
    }
    check(errors <= 1);
    check(result.ok() == (errors == 0));
    if (!result.ok()) return 0;
    const Motion& m = *result.motion;
    check(m.frameCount > 0 && m.frameTime > 0);
    check(m.frames.size() == static_cast<std::size_t>(m.frameCount) * static_cast<std::size_t>(m.channelCount));
    for (double v : m.frames) check(std::isfinite(v));
    int channels = 0;
    for (std::size_t j = 0; j < m.joints.size(); ++j) {
        check(m.joints[j].parent < static_cast<int>(j));
        check(m.joints[j].firstChannel == channels);
        channels += static_cast<int>(m.joints[j].channels.size());
    }
    check(channels == m.channelCount);
    check(static_cast<double>(m.memoryBytes()) <= 1.2 * static_cast<double>(m.frames.size() * sizeof(double)) + 1e6);

    const BvhParseResult again = parseBvh(writeBvh(m, 17), "again.bvh", limits);
    check(again.ok());
    // Only a repeated joint name survives writing; every other warning is about the input text.
    for (const Diagnostic& d : again.diagnostics) check(d.message.find("is used again") != std::string::npos);
    const Motion& n = *again.motion;
    check(n.frames == m.frames && n.frameTime == m.frameTime && n.joints.size() == m.joints.size());
    for (std::size_t j = 0; j < m.joints.size(); ++j)
        check(n.joints[j].name == m.joints[j].name && n.joints[j].parent == m.joints[j].parent &&
              n.joints[j].channels == m.joints[j].channels && n.joints[j].offset == m.joints[j].offset);
    if (m.frameCount <= 4 && m.joints.size() <= 64) (void)allJointPositions(m);
    return 0;
}
