#include "bvh.hpp"

#include <fast_float/fast_float.h>

#include <cctype>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace anechoic {
namespace {

struct Token {
    std::string_view text;
    int line = 0;
    int column = 0;
};

// Splits on any whitespace (space, tab, CR, LF in any mix) and tracks line/column.
// CR, LF and CRLF each end one line.
class Tokenizer {
public:
    explicit Tokenizer(std::string_view text) : text_(text) {
        if (text_.size() >= 3 && text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = 3;
    }

    bool next(Token& token) {
        skipSpace();
        if (pos_ >= text_.size()) return false;
        const std::size_t start = pos_;
        token.line = line_;
        token.column = static_cast<int>(pos_ - lineStart_) + 1;
        while (pos_ < text_.size() && !isSpace(text_[pos_])) ++pos_;
        token.text = text_.substr(start, pos_ - start);
        return true;
    }

    // The rest of the current line, trimmed (for names that may contain spaces).
    std::string_view restOfLine(int& column) {
        while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
        const std::size_t start = pos_;
        column = static_cast<int>(pos_ - lineStart_) + 1;
        while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
        std::size_t end = pos_;
        while (end > start && (text_[end - 1] == ' ' || text_[end - 1] == '\t')) --end;
        return text_.substr(start, end - start);
    }

    int line() const { return line_; }
    int column() const { return static_cast<int>(pos_ - lineStart_) + 1; }

private:
    static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

    void skipSpace() {
        while (pos_ < text_.size() && isSpace(text_[pos_])) {
            const char c = text_[pos_++];
            if (c == '\n' || (c == '\r' && (pos_ >= text_.size() || text_[pos_] != '\n'))) {
                ++line_;
                lineStart_ = pos_;
            }
        }
    }

    std::string_view text_;
    std::size_t pos_ = 0;
    std::size_t lineStart_ = 0;
    int line_ = 1;
};

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
    return true;
}

bool parseChannel(std::string_view name, ChannelType& type) {
    static const char* const names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    for (int i = 0; i < 6; ++i)
        if (equalsIgnoreCase(name, names[i])) {
            type = static_cast<ChannelType>(i);
            return true;
        }
    return false;
}

class Parser {
public:
    Parser(std::string_view text, const std::string& fileName, const BvhLimits& limits)
        : tokens_(text), file_(fileName), limits_(limits), size_(text.size()) {}

    BvhParseResult run() {
        BvhParseResult result;
        try {
            if (size_ > limits_.maxBytes)
                fail(0, 0, "file is " + std::to_string(size_) + " bytes; the limit is " +
                               std::to_string(limits_.maxBytes) + " bytes");
            parseHierarchy();
            parseMotion();
            result.motion = std::move(motion_);
        } catch (const InputError& error) {
            diagnostics_.push_back(error.diagnostic());
        }
        result.diagnostics = std::move(diagnostics_);
        return result;
    }

private:
    [[noreturn]] void fail(int line, int column, const std::string& message) {
        throw InputError(Diagnostic{Severity::Error, file_, line, column, message});
    }
    [[noreturn]] void fail(const Token& at, const std::string& message) { fail(at.line, at.column, message); }
    void warn(int line, int column, const std::string& message) {
        diagnostics_.push_back(Diagnostic{Severity::Warning, file_, line, column, message});
    }

    Token expectToken(const char* what) {
        Token token;
        if (!tokens_.next(token)) fail(tokens_.line(), tokens_.column(), std::string("file ends where ") + what + " was expected");
        return token;
    }

    void expectKeyword(const char* keyword) {
        const Token token = expectToken(keyword);
        if (!equalsIgnoreCase(token.text, keyword))
            fail(token, std::string("expected '") + keyword + "' but found '" + std::string(token.text) + "'");
    }

    double number(const Token& token, const char* what) {
        double value = 0;
        const char* begin = token.text.data();
        const char* end = begin + token.text.size();
        if (begin != end && *begin == '+') ++begin;  // fast_float rejects a leading '+'
        const auto parsed = fast_float::from_chars(begin, end, value);
        if (parsed.ec != std::errc() || parsed.ptr != end) {
            const std::string text(token.text);
            if (text.find(',') != std::string::npos && text.find_first_of("0123456789") != std::string::npos)
                fail(token, std::string(what) + " '" + text + "' uses a decimal comma; BVH needs a decimal point");
            fail(token, std::string(what) + " '" + text + "' is not a number");
        }
        if (!std::isfinite(value)) fail(token, std::string(what) + " '" + std::string(token.text) + "' is not a finite number");
        return value;
    }

    int integer(const Token& token, const char* what) {
        const double value = number(token, what);
        if (value < 0 || value != std::floor(value) || value > 2147483647.0)
            fail(token, std::string(what) + " '" + std::string(token.text) + "' is not a non-negative whole number");
        return static_cast<int>(value);
    }

    void parseHierarchy() {
        expectKeyword("HIERARCHY");
        Token token = expectToken("ROOT");
        bool sawRoot = false;
        while (equalsIgnoreCase(token.text, "ROOT")) {
            parseJoint(-1, token);
            sawRoot = true;
            if (!tokens_.next(token)) fail(tokens_.line(), tokens_.column(), "no MOTION section: the file ends after the hierarchy");
        }
        if (!sawRoot) fail(token, "expected 'ROOT' but found '" + std::string(token.text) + "'");
        if (!equalsIgnoreCase(token.text, "MOTION"))
            fail(token, "expected 'MOTION' or another 'ROOT' but found '" + std::string(token.text) + "'");
    }

    void parseJoint(int parent, const Token& keyword) {
        if (static_cast<int>(motion_.joints.size()) >= limits_.maxJoints)
            fail(keyword, "more than " + std::to_string(limits_.maxJoints) + " joints; the limit is " +
                              std::to_string(limits_.maxJoints));
        int nameColumn = 0;
        const std::string_view name = tokens_.restOfLine(nameColumn);
        if (name.empty()) fail(keyword, std::string(keyword.text) + " has no name");
        const int index = static_cast<int>(motion_.joints.size());
        motion_.joints.push_back(Joint{std::string(name), parent, Eigen::Vector3d::Zero(), {}, motion_.channelCount});

        expectKeyword("{");
        bool sawOffset = false, sawChannels = false;
        for (;;) {
            const Token token = expectToken("'}'");
            if (token.text == "}") break;
            if (equalsIgnoreCase(token.text, "OFFSET")) {
                Eigen::Vector3d offset;
                for (int k = 0; k < 3; ++k) offset[k] = number(expectToken("an OFFSET value"), "OFFSET value");
                motion_.joints[index].offset = offset;
                sawOffset = true;
            } else if (equalsIgnoreCase(token.text, "CHANNELS")) {
                const Token countToken = expectToken("a channel count");
                const int count = integer(countToken, "channel count");
                if (count > 64) fail(countToken, "channel count " + std::to_string(count) + " is absurd; the limit is 64");
                for (int c = 0; c < count; ++c) {
                    const Token channelToken = expectToken("a channel name");
                    ChannelType type;
                    if (!parseChannel(channelToken.text, type))
                        fail(channelToken, "unknown channel '" + std::string(channelToken.text) +
                                               "' (expected X/Y/Z position or rotation)");
                    motion_.joints[index].channels.push_back(type);
                }
                motion_.channelCount += count;
                sawChannels = true;
            } else if (equalsIgnoreCase(token.text, "JOINT")) {
                if (!sawChannels) warn(token.line, token.column, "joint '" + std::string(name) + "' has no CHANNELS line; it is treated as fixed");
                sawChannels = true;  // warn once
                parseJoint(index, token);
            } else if (equalsIgnoreCase(token.text, "End")) {
                const Token site = expectToken("'Site'");
                if (!equalsIgnoreCase(site.text, "Site")) fail(site, "expected 'Site' after 'End'");
                parseEndSite(index);
            } else if (equalsIgnoreCase(token.text, "MOTION")) {
                fail(token, "unbalanced braces: MOTION begins before joint '" + std::string(name) + "' is closed with '}'");
            } else {
                fail(token, "unexpected '" + std::string(token.text) + "' in joint '" + std::string(name) + "'");
            }
        }
        if (!sawOffset) warn(keyword.line, keyword.column, "joint '" + std::string(name) + "' has no OFFSET; using 0 0 0");
    }

    void parseEndSite(int parent) {
        expectKeyword("{");
        EndSite site;
        site.parent = parent;
        for (;;) {
            const Token token = expectToken("'}'");
            if (token.text == "}") break;
            if (!equalsIgnoreCase(token.text, "OFFSET")) fail(token, "unexpected '" + std::string(token.text) + "' in End Site");
            for (int k = 0; k < 3; ++k) site.offset[k] = number(expectToken("an OFFSET value"), "OFFSET value");
        }
        motion_.endSites.push_back(site);
    }

    void parseMotion() {
        const Token framesKey = expectToken("'Frames:'");
        Token countToken;
        if (equalsIgnoreCase(framesKey.text, "Frames:")) {
            countToken = expectToken("the frame count");
        } else if (equalsIgnoreCase(framesKey.text, "Frames")) {
            const Token colon = expectToken("':'");
            if (colon.text != ":") fail(colon, "expected ':' after 'Frames'");
            countToken = expectToken("the frame count");
        } else {
            fail(framesKey, "expected 'Frames:' but found '" + std::string(framesKey.text) + "'");
        }
        const int declared = integer(countToken, "frame count");

        const Token frameKey = expectToken("'Frame Time:'");
        if (!equalsIgnoreCase(frameKey.text, "Frame")) fail(frameKey, "expected 'Frame Time:' but found '" + std::string(frameKey.text) + "'");
        const Token timeKey = expectToken("'Time:'");
        if (!equalsIgnoreCase(timeKey.text, "Time:")) fail(timeKey, "expected 'Time:' after 'Frame'");
        const Token timeToken = expectToken("the frame time");
        motion_.frameTime = number(timeToken, "frame time");
        if (!(motion_.frameTime > 0)) fail(timeToken, "frame time must be positive");

        if (declared == 0) fail(countToken, "the file declares 0 frames: there is no motion to use");
        const std::size_t channels = static_cast<std::size_t>(motion_.channelCount);
        const std::size_t wanted = static_cast<std::size_t>(declared) * channels;
        if (wanted > limits_.maxValues)
            fail(countToken, std::to_string(declared) + " frames of " + std::to_string(channels) +
                                 " channels exceed the limit of " + std::to_string(limits_.maxValues) + " values");
        // Reserve no more than the text could hold (a value needs at least two bytes).
        motion_.frames.reserve(std::min(wanted, size_ / 2 + 1));

        Token token;
        Token lastComplete{};
        std::size_t read = 0;
        while (tokens_.next(token)) {
            if (read == wanted) {
                warn(token.line, token.column, "the file declares " + std::to_string(declared) +
                                                   " frames but holds more; the extra values are ignored");
                break;
            }
            motion_.frames.push_back(number(token, "channel value"));
            ++read;
            if (channels == 0 || read % channels == 0) lastComplete = token;
        }
        const std::size_t complete = channels == 0 ? static_cast<std::size_t>(declared) : read / channels;
        if (complete < static_cast<std::size_t>(declared)) {
            if (complete == 0) fail(tokens_.line(), tokens_.column(), "the file declares " + std::to_string(declared) + " frames but holds no complete frame");
            std::string message = "the file declares " + std::to_string(declared) + " frames but holds " + std::to_string(complete);
            if (read % channels != 0) message += " complete frames; the last frame is cut short and dropped";
            warn(tokens_.line(), tokens_.column(), message);
            motion_.frames.resize(complete * channels);
        }
        motion_.frameCount = static_cast<int>(complete);
    }

    Tokenizer tokens_;
    std::string file_;
    BvhLimits limits_;
    std::size_t size_;
    Motion motion_;
    std::vector<Diagnostic> diagnostics_;
};

}  // namespace

BvhParseResult parseBvh(std::string_view text, const std::string& fileName, const BvhLimits& limits) {
    return Parser(text, fileName, limits).run();
}

Motion readBvh(std::string_view text, const std::string& fileName, const BvhLimits& limits) {
    BvhParseResult result = parseBvh(text, fileName, limits);
    for (const Diagnostic& d : result.diagnostics)
        if (d.severity == Severity::Error) throw InputError(d);
    return std::move(*result.motion);
}

std::string writeBvh(const Motion& motion, int precision) {
    std::ostringstream out;
    out.precision(precision);
    std::vector<std::vector<int>> children(motion.joints.size());
    std::vector<std::vector<int>> sites(motion.joints.size());
    for (std::size_t j = 0; j < motion.joints.size(); ++j)
        if (motion.joints[j].parent >= 0) children[motion.joints[j].parent].push_back(static_cast<int>(j));
    for (std::size_t s = 0; s < motion.endSites.size(); ++s) sites[motion.endSites[s].parent].push_back(static_cast<int>(s));

    auto writeOffset = [&](const Eigen::Vector3d& o, const std::string& indent) {
        out << indent << "OFFSET " << o.x() << ' ' << o.y() << ' ' << o.z() << '\n';
    };
    auto writeJoint = [&](auto&& self, int j, int depth) -> void {
        const Joint& joint = motion.joints[j];
        const std::string indent(depth * 2, ' ');
        out << indent << (joint.parent < 0 ? "ROOT " : "JOINT ") << joint.name << '\n' << indent << "{\n";
        writeOffset(joint.offset, indent + "  ");
        out << indent << "  CHANNELS " << joint.channels.size();
        for (ChannelType c : joint.channels) out << ' ' << channelName(c);
        out << '\n';
        for (int child : children[j]) self(self, child, depth + 1);
        for (int s : sites[j]) {
            out << indent << "  End Site\n" << indent << "  {\n";
            writeOffset(motion.endSites[s].offset, indent + "    ");
            out << indent << "  }\n";
        }
        out << indent << "}\n";
    };
    out << "HIERARCHY\n";
    for (std::size_t j = 0; j < motion.joints.size(); ++j)
        if (motion.joints[j].parent < 0) writeJoint(writeJoint, static_cast<int>(j), 0);
    out << "MOTION\nFrames: " << motion.frameCount << "\nFrame Time: " << motion.frameTime << '\n';
    for (int f = 0; f < motion.frameCount; ++f) {
        const double* values = motion.frame(f);
        for (int c = 0; c < motion.channelCount; ++c) {
            if (c) out << ' ';
            out << (values[c] == 0.0 ? 0.0 : values[c]);  // no "-0" in our output
        }
        out << '\n';
    }
    return out.str();
}

}  // namespace anechoic
