// BVH writer: joints in depth-first file order, numbers as printf's "%.<precision>g" in the
// "C" locale writes them (NumberWriter); the motion is checked first (names, channel layout, finite values).
#include "bvh.hpp"

#include "detail/bvh_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <locale>
#include <sstream>
#include <stdexcept>

namespace anechoic {
namespace {

// Joints in depth-first file order, as a writer must emit them for columns to line up.
void depthFirst(const std::vector<std::vector<int>>& children, int joint, std::vector<int>& order) {
    std::vector<int> stack{joint};
    while (!stack.empty()) {
        const int j = stack.back();
        stack.pop_back();
        order.push_back(j);
        for (auto child = children[j].rbegin(); child != children[j].rend(); ++child) stack.push_back(*child);
    }
}

void checkWritable(const Motion& motion) {
    const int jointCount = static_cast<int>(motion.joints.size());
    if (jointCount == 0) throw std::invalid_argument("writeBvh: the motion has no joints");
    for (int j = 0; j < jointCount; ++j) {
        const Joint& joint = motion.joints[j];
        if (joint.parent >= j)
            throw std::invalid_argument("writeBvh: joint " + std::to_string(j) + " comes before its parent");
        const std::string& name = joint.name;
        // The name is the rest of its line, so it must not hold a line end, start or end with
        // space, or end in a lone '{' (which would be read as the joint's opening brace).
        const bool endsInBrace =
            !name.empty() && name.back() == '{' && (name.size() == 1 || isSpace(name[name.size() - 2]));
        if (name.empty() || name.find_first_of("\r\n") != std::string::npos || isSpace(name.front()) ||
            isSpace(name.back()) || endsInBrace)
            throw std::invalid_argument("writeBvh: joint name '" + joint.name + "' cannot be written to BVH");
        if (joint.firstChannel < 0 ||
            joint.firstChannel + static_cast<int>(joint.channels.size()) > motion.channelCount)
            throw std::invalid_argument("writeBvh: the channels of joint '" + joint.name + "' lie outside the frame");
    }
    for (const EndSite& site : motion.endSites)
        if (site.parent < 0 || site.parent >= jointCount)
            throw std::invalid_argument("writeBvh: an End Site has no joint");
    for (const Joint& joint : motion.joints)
        if (!joint.offset.allFinite())
            throw std::invalid_argument("writeBvh: the offset of joint '" + joint.name + "' is not finite");
    for (const EndSite& site : motion.endSites)
        if (!site.offset.allFinite())
            throw std::invalid_argument("writeBvh: the End Site offset of joint '" + motion.joints[site.parent].name +
                                        "' is not finite");
    if (motion.frameCount <= 0 || !(motion.frameTime > 0) || !std::isfinite(motion.frameTime))
        throw std::invalid_argument("writeBvh: the motion needs at least one frame and a positive, finite frame time");
    if (motion.frames.size() != static_cast<std::size_t>(motion.frameCount) * motion.channelCount)
        throw std::invalid_argument("writeBvh: frames holds " + std::to_string(motion.frames.size()) + " values, not " +
                                    std::to_string(motion.frameCount) + " x " + std::to_string(motion.channelCount));
    for (std::size_t i = 0; i < motion.frames.size(); ++i)
        if (!std::isfinite(motion.frames[i]))
            throw std::invalid_argument("writeBvh: value " + std::to_string(i % motion.channelCount) + " of frame " +
                                        std::to_string(i / motion.channelCount) + " is not finite");
}

// Appends numbers as printf's "%.<precision>g" writes them in the "C" locale (so the text is
// what iostreams wrote before), without their cost: musl formats through long double, which
// wasm emulates in software, and the demo corpus took seconds to write. Most numbers take the
// exact integer path below; the rest (more than 15 digits, magnitudes outside 1e-22..1e22 of
// the digit window, or a value too close to a rounding tie to decide) go through an iostream.
class NumberWriter {
public:
    explicit NumberWriter(int precision) : precision_(std::clamp(precision, 1, 17)) {
        fallback_.imbue(std::locale::classic());
        fallback_.precision(precision_);
    }

    void append(std::string& out, double v) {
        if (!std::isfinite(v)) throw std::invalid_argument("writeBvh: cannot write a number that is not finite");
        if (v == 0.0) {  // also -0: no "-0" in our output
            out += '0';
            return;
        }
        if (appendFast(out, v)) return;
        fallback_.str(std::string());
        fallback_ << v;
        out += fallback_.str();
    }

private:
    // Correctly rounded when it returns true: |v| x 10^s is computed with one IEEE rounding
    // (10^s is exact for |s| <= 22), so its error is below scaled x 2^-53, and the nearest
    // integer is taken only when the fraction is farther than that from one half.
    bool appendFast(std::string& out, double v) {
        static constexpr double kPowersOfTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                                  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                                  1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
        const int p = precision_;
        if (p > 15) return false;  // the scaled value must stay well inside the 53-bit integers
        const double magnitude = std::fabs(v);
        int exponent = static_cast<int>(std::floor(std::log10(magnitude)));  // a guess, checked below
        for (int attempt = 0; attempt < 3; ++attempt) {
            const int shift = p - 1 - exponent;
            if (shift > 22 || shift < -22) return false;
            const double scaled = shift >= 0 ? magnitude * kPowersOfTen[shift] : magnitude / kPowersOfTen[-shift];
            if (scaled < kPowersOfTen[p - 1]) {
                --exponent;
                continue;
            }
            if (scaled >= kPowersOfTen[p]) {
                ++exponent;
                continue;
            }
            const double whole = std::floor(scaled);
            const double fraction = scaled - whole;  // exact
            if (std::fabs(fraction - 0.5) <= scaled * 0x1p-52) return false;
            auto digits = static_cast<std::uint64_t>(whole) + (fraction > 0.5 ? 1 : 0);
            if (digits == static_cast<std::uint64_t>(kPowersOfTen[p])) {
                digits /= 10;
                ++exponent;
            }
            writeDigits(out, v < 0, digits, exponent);
            return true;
        }
        return false;
    }

    // `digits` holds exactly `precision_` decimal digits d0.d1d2... x 10^exponent.
    void writeDigits(std::string& out, bool negative, std::uint64_t digits, int exponent) const {
        const int p = precision_;
        char d[17];
        for (int i = p - 1; i >= 0; --i, digits /= 10) d[i] = static_cast<char>('0' + digits % 10);
        int kept = p;  // %g drops trailing zeros
        while (kept > 1 && d[kept - 1] == '0') --kept;
        if (negative) out += '-';
        if (exponent >= -4 && exponent < p) {
            if (exponent >= 0) {
                const int whole = exponent + 1;
                out.append(d, static_cast<std::size_t>(std::min(kept, whole)));
                if (kept < whole) out.append(static_cast<std::size_t>(whole - kept), '0');
                if (kept > whole) {
                    out += '.';
                    out.append(d + whole, static_cast<std::size_t>(kept - whole));
                }
            } else {
                out += "0.";
                out.append(static_cast<std::size_t>(-exponent - 1), '0');
                out.append(d, static_cast<std::size_t>(kept));
            }
            return;
        }
        out += d[0];
        if (kept > 1) {
            out += '.';
            out.append(d + 1, static_cast<std::size_t>(kept - 1));
        }
        out += exponent < 0 ? "e-" : "e+";
        const int e = std::abs(exponent);
        if (e < 10) out += '0';
        out += std::to_string(e);
    }

    int precision_;
    std::ostringstream fallback_;
};

}  // namespace

std::string writeBvh(const Motion& motion, int precision) {
    checkWritable(motion);
    NumberWriter numbers(precision);
    std::string out;
    out.reserve(256 * motion.joints.size() + 12 * motion.frames.size());
    const auto number = [&](double v) { numbers.append(out, v); };

    std::vector<std::vector<int>> children(motion.joints.size());
    std::vector<std::vector<int>> sites(motion.joints.size());
    for (std::size_t j = 0; j < motion.joints.size(); ++j)
        if (motion.joints[j].parent >= 0) children[motion.joints[j].parent].push_back(static_cast<int>(j));
    for (std::size_t s = 0; s < motion.endSites.size(); ++s)
        sites[motion.endSites[s].parent].push_back(static_cast<int>(s));

    const auto offsetLine = [&](const std::string& indent, const Eigen::Vector3d& o) {
        out += indent;
        out += "OFFSET ";
        number(o.x());
        out += ' ';
        number(o.y());
        out += ' ';
        number(o.z());
        out += '\n';
    };
    std::vector<int> order;  // joints in the order they are written; frame columns follow it
    out += "HIERARCHY\n";
    for (std::size_t root = 0; root < motion.joints.size(); ++root) {
        if (motion.joints[root].parent >= 0) continue;
        const std::size_t first = order.size();
        depthFirst(children, static_cast<int>(root), order);
        // Write the tree: open each joint, and close joints when the walk leaves them.
        std::vector<int> path;
        for (std::size_t k = first; k < order.size(); ++k) {
            const int j = order[k];
            const Joint& joint = motion.joints[j];
            auto closeUntil = [&](int parent) {
                while (!path.empty() && path.back() != parent) {
                    const int done = path.back();
                    const std::string indent(2 * (path.size() - 1), ' ');
                    for (int s : sites[done]) {
                        out += indent + "  End Site\n" + indent + "  {\n";
                        offsetLine(indent + "    ", motion.endSites[s].offset);
                        out += indent + "  }\n";
                    }
                    out += indent + "}\n";
                    path.pop_back();
                }
            };
            closeUntil(joint.parent);
            const std::string indent(2 * path.size(), ' ');
            out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + '\n' + indent + "{\n";
            offsetLine(indent + "  ", joint.offset);
            out += indent + "  CHANNELS " + std::to_string(joint.channels.size());
            for (ChannelType c : joint.channels) {
                out += ' ';
                out += channelName(c);
            }
            out += '\n';
            path.push_back(j);
            if (k + 1 == order.size()) closeUntil(-2);
        }
    }
    out += "MOTION\nFrames: " + std::to_string(motion.frameCount) + "\nFrame Time: ";
    number(motion.frameTime);
    out += '\n';
    for (int f = 0; f < motion.frameCount; ++f) {
        const double* values = motion.frame(f);
        bool firstValue = true;
        for (int j : order) {
            const Joint& joint = motion.joints[j];
            for (std::size_t c = 0; c < joint.channels.size(); ++c) {
                if (!firstValue) out += ' ';
                number(values[joint.firstChannel + c]);
                firstValue = false;
            }
        }
        out += '\n';
    }
    return out;
}

}  // namespace anechoic
