// BVH reader: a scanner over the text, a parser of HIERARCHY and MOTION that reports every
// problem as a located diagnostic, within the limits of BvhLimits.
#include "bvh.hpp"

#include "detail/bvh_text.hpp"

#include <fast_float/fast_float.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <stdexcept>

namespace anechoic {
namespace {

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (lower(a[i]) != lower(b[i])) return false;
    return true;
}

bool startsWithIgnoreCase(std::string_view text, std::string_view prefix) {
    return text.size() >= prefix.size() && equalsIgnoreCase(text.substr(0, prefix.size()), prefix);
}

bool containsIgnoreCase(std::string_view text, std::string_view part) {
    for (std::size_t i = 0; i + part.size() <= text.size(); ++i)
        if (equalsIgnoreCase(text.substr(i, part.size()), part)) return true;
    return false;
}

bool parseChannel(std::string_view name, ChannelType& type) {
    for (int i = 0; i < 6; ++i)
        if (equalsIgnoreCase(name, channelName(static_cast<ChannelType>(i)))) {
            type = static_cast<ChannelType>(i);
            return true;
        }
    return false;
}

bool isStructureKeyword(std::string_view word) {
    for (const char* keyword : {"ROOT", "JOINT", "End", "OFFSET", "CHANNELS", "MOTION", "{", "}"})
        if (equalsIgnoreCase(word, keyword)) return true;
    return false;
}

// A token as it may appear in a message: quoted, at most 40 bytes, control bytes shown as '?',
// so a corrupt or binary file cannot flood or garble the diagnostic.
std::string quoted(std::string_view token) {
    constexpr std::size_t maxShown = 40;
    std::string out = "'";
    for (std::size_t i = 0; i < token.size() && i < maxShown; ++i) {
        const unsigned char c = static_cast<unsigned char>(token[i]);
        out += (c < 0x20 || c == 0x7f) ? '?' : static_cast<char>(c);
    }
    if (token.size() > maxShown) out += "...";
    return out + "'";
}

// Why `token` is not a usable number, in plain words.
std::string whyNotANumber(std::string_view token) {
    const std::string shown = quoted(token);
    const std::size_t comma = token.find(',');
    if (comma != std::string_view::npos) {
        bool digitsAround = comma > 0 && comma + 1 < token.size();
        for (std::size_t i = 0; i < token.size(); ++i) {
            const char c = token[i];
            if (i == comma) continue;
            if (!((c >= '0' && c <= '9') || (i == 0 && (c == '-' || c == '+')))) digitsAround = false;
        }
        if (digitsAround) {
            std::string fixed(token);
            fixed[comma] = '.';
            return shown + " uses a decimal comma; BVH needs a decimal point (" + fixed + ")";
        }
        return shown + " holds a comma; BVH separates values with spaces and uses a decimal point";
    }
    if (containsIgnoreCase(token, "nan") || containsIgnoreCase(token, "#ind"))
        return shown + " is NaN (not a number); every value must be a finite number";
    if (containsIgnoreCase(token, "inf")) return shown + " is infinite; every value must be a finite number";
    double value;
    const char* begin = token.data() + (!token.empty() && token[0] == '+' ? 1 : 0);
    const auto parsed = fast_float::from_chars(begin, token.data() + token.size(), value);
    if ((parsed.ec == std::errc() || parsed.ec == std::errc::result_out_of_range) &&
        parsed.ptr == token.data() + token.size())
        return shown + " is too large for a double (beyond 1.8e308)";
    return shown + " is not a number";
}

// Words that end the frame data (a footer some tools append) rather than corrupt a value.
bool isTrailingText(std::string_view token) {
    if (containsIgnoreCase(token, "nan") || containsIgnoreCase(token, "inf")) return false;
    return std::none_of(token.begin(), token.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// "1 frame", "2 frames".
std::string count(std::size_t n, const char* noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

struct Token {
    std::string_view text;
    int line = 0;
    int column = 0;
};

// Reads whitespace-separated tokens (space, tab, CR, LF in any mix; CR, LF and CRLF each end
// one line) and knows the line and column of each. A UTF-8 byte-order mark is skipped.
class Scanner {
public:
    explicit Scanner(std::string_view text) : p_(text.data()), end_(text.data() + text.size()), lineStart_(p_) {
        if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") p_ = lineStart_ = p_ + 3;
    }

    void skipSpace() {
        while (p_ < end_) {
            const char c = *p_;
            if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
                ++p_;
            } else if (c == '\n' || c == '\r') {
                if (c == '\r' && p_ + 1 < end_ && p_[1] == '\n') ++p_;
                lineStart_ = ++p_;
                ++line_;
            } else {
                break;
            }
        }
    }

    // False at the end of the text.
    bool next(Token& token) {
        skipSpace();
        if (p_ == end_) return false;
        token.line = line_;
        token.column = column();
        const char* start = p_;
        while (p_ < end_ && !isSpace(*p_)) ++p_;
        token.text = std::string_view(start, static_cast<std::size_t>(p_ - start));
        return true;
    }

    // The rest of the current line, trimmed: joint names may contain spaces. A '{' that ends
    // the line ("ROOT Hips {") is left to be read as the next token.
    Token restOfLine() {
        while (p_ < end_ && (*p_ == ' ' || *p_ == '\t' || *p_ == '\f' || *p_ == '\v')) ++p_;
        Token token{{}, line_, column()};
        const char* start = p_;
        while (p_ < end_ && *p_ != '\n' && *p_ != '\r') ++p_;
        const char* stop = p_;
        while (stop > start && (stop[-1] == ' ' || stop[-1] == '\t' || stop[-1] == '\f' || stop[-1] == '\v')) --stop;
        if (stop > start && stop[-1] == '{' && (stop - 1 == start || isSpace(stop[-2]))) {
            p_ = --stop;
            while (stop > start && isSpace(stop[-1])) --stop;
        }
        token.text = std::string_view(start, static_cast<std::size_t>(stop - start));
        return token;
    }

    int line() const { return line_; }
    int column() const { return static_cast<int>(p_ - lineStart_) + 1; }
    std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }

    // The frame section is most of a file: it is read by one tight loop over these.
    const char*& cursor() { return p_; }
    const char* end() const { return end_; }
    const char*& lineStart() { return lineStart_; }
    int& lineNumber() { return line_; }

private:
    const char* p_;
    const char* end_;
    const char* lineStart_;
    int line_ = 1;
};

// A JOINT, ROOT or End Site whose '}' has not been read yet.
struct OpenBlock {
    int joint = -1;  // index into Motion::joints; for an End Site, the index into Motion::endSites
    bool endSite = false;
    Token keyword;
    bool sawOffset = false;
    bool sawChannels = false;
    bool sawChild = false;
};

class Parser {
public:
    Parser(std::string_view text, const std::string& fileName, const BvhLimits& limits)
        : scanner_(text), file_(fileName), limits_(limits), size_(text.size()) {}

    BvhParseResult run() {
        BvhParseResult result;
        try {
            if (size_ > limits_.maxBytes)
                fail(0, 0,
                     "the file is " + std::to_string(size_) + " bytes; the limit is " +
                         std::to_string(limits_.maxBytes) + " bytes");
            parseHierarchy();
            parseMotion();
            motion_.joints.shrink_to_fit();
            motion_.endSites.shrink_to_fit();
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
    void warn(const Token& at, const std::string& message) { warn(at.line, at.column, message); }

    std::string describe(const OpenBlock& block) const {
        if (block.endSite) return "the End Site on line " + std::to_string(block.keyword.line);
        return "joint '" + motion_.joints[block.joint].name + "' (line " + std::to_string(block.keyword.line) + ")";
    }

    Token expectToken(const std::string& what) {
        Token token;
        if (!scanner_.next(token))
            fail(scanner_.line(), scanner_.column(), "the file ends where " + what + " was expected");
        return token;
    }

    double number(const Token& token, const std::string& what) {
        double value = 0;
        const char* begin = token.text.data();
        const char* end = begin + token.text.size();
        if (begin != end && *begin == '+' && begin + 1 != end && begin[1] != '-') ++begin;  // fast_float rejects '+'
        const auto parsed = fast_float::from_chars(begin, end, value);
        if (parsed.ec != std::errc() || parsed.ptr != end || !std::isfinite(value))
            fail(token, what + " " + whyNotANumber(token.text));
        return value;
    }

    // A non-negative whole number below `limit`, or an error saying which rule it breaks.
    long long wholeNumber(const Token& token, const std::string& what, long long limit) {
        const double value = number(token, what);
        if (value < 0 || value != std::floor(value))
            fail(token, what + " " + quoted(token.text) + " is not a whole number of at least 0");
        if (value > static_cast<double>(limit))
            fail(token, what + " " + quoted(token.text) + " is absurd; the limit is " + std::to_string(limit));
        return static_cast<long long>(value);
    }

    // ---- HIERARCHY --------------------------------------------------------------------

    void parseHierarchy() {
        Token token;
        if (!scanner_.next(token)) fail(1, 1, "the file is empty; a BVH file starts with 'HIERARCHY'");
        if (!equalsIgnoreCase(token.text, "HIERARCHY"))
            fail(token, "expected 'HIERARCHY' at the start of the file but found " + quoted(token.text));
        std::vector<OpenBlock> open;  // an explicit stack: deep nesting cannot overflow the call stack
        for (;;) {
            if (!scanner_.next(token)) {
                if (!open.empty())
                    fail(scanner_.line(), scanner_.column(),
                         "unbalanced braces: the file ends inside " + describe(open.back()) + "; a '}' is missing");
                if (motion_.joints.empty()) fail(scanner_.line(), scanner_.column(), "the hierarchy has no ROOT");
                fail(scanner_.line(), scanner_.column(), "no MOTION section: the file ends after the hierarchy");
            }
            if (open.empty()) {
                if (equalsIgnoreCase(token.text, "ROOT")) {
                    open.push_back(openJoint(-1, token));
                } else if (equalsIgnoreCase(token.text, "MOTION")) {
                    if (motion_.joints.empty()) fail(token, "the hierarchy has no ROOT before MOTION");
                    return;
                } else if (token.text == "}") {
                    fail(token, "unbalanced braces: this '}' closes nothing");
                } else {
                    fail(token, std::string("expected ") + (motion_.joints.empty() ? "'ROOT'" : "'ROOT' or 'MOTION'") +
                                    " but found " + quoted(token.text));
                }
                continue;
            }
            OpenBlock& block = open.back();
            if (token.text == "}") {
                closeBlock(block);
                open.pop_back();
            } else if (equalsIgnoreCase(token.text, "OFFSET")) {
                if (block.sawOffset) fail(token, describe(block) + " has a second OFFSET");
                Eigen::Vector3d offset;
                for (int k = 0; k < 3; ++k) {
                    const Token value = expectToken("an OFFSET value");
                    if (isStructureKeyword(value.text))
                        fail(value,
                             "the OFFSET of " + describe(block) + " has " + std::to_string(k) + " values; it needs 3");
                    offset[k] = number(value, "OFFSET value");
                }
                (block.endSite ? motion_.endSites[block.joint].offset : motion_.joints[block.joint].offset) = offset;
                block.sawOffset = true;
            } else if (equalsIgnoreCase(token.text, "CHANNELS")) {
                if (block.endSite)
                    fail(token, "an End Site has no CHANNELS (line " + std::to_string(block.keyword.line) + ")");
                if (block.sawChannels) fail(token, describe(block) + " has a second CHANNELS line");
                if (block.sawChild)
                    fail(token,
                         "the CHANNELS of " + describe(block) + " come after its children; they must come before");
                readChannels(block);
            } else if (equalsIgnoreCase(token.text, "JOINT")) {
                if (block.endSite)
                    fail(token, "unbalanced braces: JOINT inside " + describe(block) + "; a '}' is missing");
                block.sawChild = true;
                const int parent = block.joint;
                open.push_back(openJoint(parent, token));  // invalidates `block`
            } else if (equalsIgnoreCase(token.text, "End") || equalsIgnoreCase(token.text, "EndSite")) {
                if (block.endSite)
                    fail(token, "unbalanced braces: End Site inside " + describe(block) + "; a '}' is missing");
                if (!equalsIgnoreCase(token.text, "EndSite")) {
                    const Token site = expectToken("'Site'");
                    if (!equalsIgnoreCase(site.text, "Site"))
                        fail(site, "expected 'Site' after 'End' but found " + quoted(site.text));
                }
                block.sawChild = true;
                open.push_back(openEndSite(block.joint, token));
            } else if (equalsIgnoreCase(token.text, "ROOT") || equalsIgnoreCase(token.text, "MOTION")) {
                fail(token, "unbalanced braces: " + std::string(token.text) + " appears inside " + describe(block) +
                                "; a '}' is missing");
            } else {
                ChannelType type;
                if (!block.endSite && block.sawChannels && parseChannel(token.text, type))
                    fail(token, "the CHANNELS line of " + describe(block) +
                                    " lists more channel names than its count " +
                                    std::to_string(motion_.joints[block.joint].channels.size()));
                fail(token, "unexpected " + quoted(token.text) + " in " + describe(block));
            }
        }
    }

    OpenBlock openJoint(int parent, const Token& keyword) {
        if (static_cast<int>(motion_.joints.size()) >= limits_.maxJoints)
            fail(keyword, "more than " + std::to_string(limits_.maxJoints) + " joints; the limit is " +
                              std::to_string(limits_.maxJoints));
        Token name = scanner_.restOfLine();
        if (name.text.empty()) {  // the name may stand on the next line
            name = expectToken("the name of the " + std::string(keyword.text));
            if (name.text == "{") fail(keyword, std::string(keyword.text) + " has no name");
        }
        const std::string_view n = name.text;
        if (n.size() >= 2 && n.back() == '{' && isSpace(n[n.size() - 2]))  // "JOINT A { {"
            fail(name, "the name " + quoted(n) + " ends in '{'; a joint opens with one '{'");
        const auto [previous, fresh] = namesSeen_.emplace(std::string(name.text), keyword.line);
        if (!fresh)
            warn(name, "joint name " + quoted(name.text) + " is used again (first on line " +
                           std::to_string(previous->second) + "); looking it up by name finds the first");
        Joint joint;
        joint.name = std::string(name.text);
        joint.parent = parent;
        joint.firstChannel = motion_.channelCount;
        motion_.joints.push_back(std::move(joint));
        expectOpeningBrace(keyword);
        OpenBlock block;
        block.joint = static_cast<int>(motion_.joints.size()) - 1;
        block.keyword = keyword;
        return block;
    }

    OpenBlock openEndSite(int parent, const Token& keyword) {
        if (static_cast<int>(motion_.endSites.size()) >= limits_.maxJoints)
            fail(keyword, "more than " + std::to_string(limits_.maxJoints) + " End Sites; the limit is " +
                              std::to_string(limits_.maxJoints));
        EndSite site;
        site.parent = parent;
        motion_.endSites.push_back(site);
        expectOpeningBrace(keyword);
        OpenBlock block;
        block.joint = static_cast<int>(motion_.endSites.size()) - 1;
        block.endSite = true;
        block.keyword = keyword;
        return block;
    }

    void expectOpeningBrace(const Token& keyword) {
        const Token brace = expectToken("'{'");
        if (brace.text != "{")
            fail(brace, "expected '{' after " + std::string(keyword.text) + " on line " + std::to_string(keyword.line) +
                            " but found " + quoted(brace.text));
    }

    void readChannels(OpenBlock& block) {
        Joint& joint = motion_.joints[block.joint];
        const Token countToken = expectToken("a channel count");
        const int count = static_cast<int>(wholeNumber(countToken, "channel count", limits_.maxChannelsPerJoint));
        for (int c = 0; c < count; ++c) {
            const Token name = expectToken("a channel name");
            ChannelType type;
            if (!parseChannel(name.text, type)) {
                if (isStructureKeyword(name.text))
                    fail(name, "the CHANNELS line of " + describe(block) + " declares " + std::to_string(count) +
                                   " channels but lists " + std::to_string(c));
                fail(name, "unknown channel " + quoted(name.text) + " in " + describe(block) +
                               " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
            }
            joint.channels.push_back(type);
        }
        joint.firstChannel = motion_.channelCount;
        motion_.channelCount += count;
        block.sawChannels = true;
    }

    void closeBlock(const OpenBlock& block) {
        if (!block.sawOffset) warn(block.keyword, describe(block) + " has no OFFSET; 0 0 0 is used");
        if (!block.endSite && !block.sawChannels)
            warn(block.keyword, describe(block) + " has no CHANNELS line; it is treated as fixed (0 channels)");
    }

    // ---- MOTION -----------------------------------------------------------------------

    // Reads "<label>: <value>" in any spacing ("Frames: 2", "Frames:2", "Frames : 2") and
    // returns the value token.
    Token labelledValue(const Token& first, std::string_view label, const std::string& what) {
        std::string_view rest = first.text.substr(label.size());
        Token at = first;
        at.column += static_cast<int>(label.size());
        if (rest.empty()) {
            at = expectToken("':' after '" + std::string(label) + "'");
            rest = at.text;
        }
        if (rest.front() != ':') fail(at, "expected ':' after '" + std::string(label) + "' but found " + quoted(rest));
        rest.remove_prefix(1);
        if (rest.empty()) return expectToken(what);
        return Token{rest, at.line, at.column + 1};
    }

    void parseMotion() {
        const Token framesKey = expectToken("'Frames:'");
        if (!startsWithIgnoreCase(framesKey.text, "Frames"))
            fail(framesKey, "expected 'Frames:' after MOTION but found " + quoted(framesKey.text));
        const Token countToken = labelledValue(framesKey, "Frames", "the frame count");
        const long long declared = wholeNumber(countToken, "frame count", std::numeric_limits<int>::max());

        Token timeKey = expectToken("'Frame Time:'");
        std::string_view timeLabel = "FrameTime";
        if (equalsIgnoreCase(timeKey.text, "Frame")) {
            timeKey = expectToken("'Time:'");
            timeLabel = "Time";
        }
        if (!startsWithIgnoreCase(timeKey.text, timeLabel))
            fail(timeKey, "expected 'Frame Time:' after the frame count but found " + quoted(timeKey.text));
        const Token timeToken = labelledValue(timeKey, timeLabel, "the frame time");
        motion_.frameTime = number(timeToken, "frame time");
        if (!(motion_.frameTime > 0))
            fail(timeToken, "the frame time " + quoted(timeToken.text) + " must be more than 0 seconds");

        if (motion_.channelCount == 0)
            fail(countToken, "no joint has channels, so the frames hold no values: there is no motion to use");
        readFrames(countToken, declared);
    }

    // The channel (joint and name) of a column, for messages.
    std::string channelLabel(std::size_t column) const {
        for (const Joint& joint : motion_.joints)
            if (column >= static_cast<std::size_t>(joint.firstChannel) &&
                column < static_cast<std::size_t>(joint.firstChannel) + joint.channels.size())
                return std::string(channelName(joint.channels[column - joint.firstChannel])) + " of joint '" +
                       joint.name + "'";
        return "channel " + std::to_string(column + 1);
    }

    void readFrames(const Token& countToken, long long declared) {
        const std::size_t channels = static_cast<std::size_t>(motion_.channelCount);
        std::vector<double>& values = motion_.frames;
        // Reserve what the header promises, but never more than the text could hold (a value
        // takes at least two bytes) nor the limit; a lying header costs no memory.
        const std::size_t promised = static_cast<std::size_t>(declared) * channels;
        values.reserve(std::min({promised, scanner_.remaining() / 2 + 1, limits_.maxValues}));

        // Lines normally hold one frame each; frames may also wrap or share lines (values are
        // counted, not lines). When some line holds whole frames, a line before the last that
        // does not is reported: the frames after it are misaligned.
        std::size_t valuesOnLine = 0;
        bool sawWholeFramesLine = false;
        int pendingLine = 0, firstIrregularLine = 0;  // a line not holding whole frames
        std::size_t pendingCount = 0, firstIrregularCount = 0;
        auto endOfLine = [&](int line) {
            if (valuesOnLine == 0) return;
            if (pendingLine > 0 && firstIrregularLine == 0) {  // the pending line was not the last
                firstIrregularLine = pendingLine;
                firstIrregularCount = pendingCount;
            }
            pendingLine = 0;
            if (valuesOnLine % channels == 0) {
                sawWholeFramesLine = true;
            } else {
                pendingLine = line;
                pendingCount = valuesOnLine;
            }
            valuesOnLine = 0;
        };

        const char*& p = scanner_.cursor();
        const char* const end = scanner_.end();
        const char*& lineStart = scanner_.lineStart();
        int& line = scanner_.lineNumber();
        int lastValueLine = countToken.line;
        bool trailingText = false;
        for (;;) {
            while (p < end) {
                const char c = *p;
                if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
                    ++p;
                } else if (c == '\n' || c == '\r') {
                    if (c == '\r' && p + 1 < end && p[1] == '\n') ++p;
                    endOfLine(line);
                    lineStart = ++p;
                    ++line;
                } else {
                    break;
                }
            }
            if (p == end) break;
            const char* start = p;
            if (*start == '+' && start + 1 < end && start[1] != '-') ++start;
            double value;
            const auto parsed = fast_float::from_chars(start, end, value);
            if (parsed.ec != std::errc() || (parsed.ptr != end && !isSpace(*parsed.ptr)) || !std::isfinite(value)) {
                Token token;
                scanner_.next(token);
                const std::size_t complete = values.size() / channels;
                if (values.size() % channels == 0 && complete > 0 && complete >= static_cast<std::size_t>(declared) &&
                    isTrailingText(token.text)) {
                    warn(token, "text after the last frame is ignored, from " + quoted(token.text));
                    trailingText = true;
                    break;
                }
                fail(token, "frame " + std::to_string(complete + 1) + ", " + channelLabel(values.size() % channels) +
                                ": " + whyNotANumber(token.text));
            }
            if (values.size() == limits_.maxValues)
                fail(line, static_cast<int>(p - lineStart) + 1,
                     "more than " + std::to_string(limits_.maxValues) + " channel values; the limit is " +
                         std::to_string(limits_.maxValues));
            values.push_back(value);
            ++valuesOnLine;
            lastValueLine = line;
            p = parsed.ptr;
        }
        if (!trailingText) endOfLine(line);
        if (sawWholeFramesLine && firstIrregularLine > 0)
            warn(firstIrregularLine, 1,
                 "this line holds " + std::to_string(firstIrregularCount) + " values but a frame has " +
                     std::to_string(channels) + " channels; the frames after it may be misaligned");

        const std::size_t complete = values.size() / channels;
        const std::size_t cut = values.size() % channels;
        if (complete == 0) {
            if (values.empty())
                fail(countToken, declared == 0
                                     ? "the file declares 0 frames and holds none: there is no motion to use"
                                     : "the file declares " + count(declared, "frame") + " but holds no frame data");
            fail(lastValueLine, 1,
                 "the only frame is cut short: it holds " + std::to_string(cut) + " of " + std::to_string(channels) +
                     " values");
        }
        if (cut != 0)
            warn(lastValueLine, 1,
                 "the last frame is cut short on this line: it holds " + std::to_string(cut) + " of " +
                     std::to_string(channels) + " values and is dropped; " + count(complete, "complete frame") +
                     " kept");
        const bool explainedByCut = cut != 0 && static_cast<std::size_t>(declared) == complete + 1;
        if (complete != static_cast<std::size_t>(declared) && !explainedByCut)
            warn(countToken, "the file declares " + count(declared, "frame") + " but holds " +
                                 std::to_string(complete) + "; the " + std::to_string(complete) + " present are used");
        values.resize(complete * channels);
        // A header that promised more than the file holds left spare capacity: give it back.
        if (values.capacity() > values.size() + values.size() / 8) values.shrink_to_fit();
        motion_.frameCount = static_cast<int>(complete);
    }

    Scanner scanner_;
    std::string file_;
    BvhLimits limits_;
    std::size_t size_;
    Motion motion_;
    std::map<std::string, int> namesSeen_;  // joint name -> line of its first use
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

}  // namespace anechoic
