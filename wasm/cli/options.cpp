#include "options.hpp"

#include "command.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace anechoic::cli {
namespace {

std::string number(double v) {
    std::ostringstream out;
    out << v;
    return out.str();
}

std::string realRange(double low, double high, bool lowOpen) {
    if (std::isinf(high)) return (lowOpen ? "> " : ">= ") + number(low);
    return (lowOpen ? "(" + number(low) + ", " : number(low) + "..") + number(high) + (lowOpen ? "]" : "");
}

std::string joined(const std::vector<std::string>& words, const std::string& separator) {
    std::string out;
    for (const std::string& w : words) out += (out.empty() ? "" : separator) + w;
    return out;
}

}  // namespace

OptionParser::OptionParser(std::string command, std::string usage, std::string description, std::string footer)
    : command_(std::move(command)),
      usage_(std::move(usage)),
      description_(std::move(description)),
      footer_(std::move(footer)) {}

std::string OptionParser::badValue(const std::string& name, const std::string& text, const std::string& reason) {
    return name + ": '" + text + "' " + reason;
}

OptionParser& OptionParser::add(Option option) {
    options_.push_back(std::move(option));
    return *this;
}

OptionParser& OptionParser::flag(const std::string& name, bool& target, const std::string& help) {
    return flag(
        name, [&target] { target = true; }, help);
}

OptionParser& OptionParser::flag(const std::string& name, std::function<void()> set, const std::string& help) {
    return add({name, "", help, "", [set = std::move(set)](const std::string&) { set(); }});
}

OptionParser& OptionParser::integer(const std::string& name, const std::string& value, long long low, long long high,
                                    std::function<void(long long)> set, const std::string& help) {
    // The help leaves out an upper bound no one would reach; an error names the real one.
    const std::string range = std::to_string(low) + ".." + std::to_string(high);
    const std::string shown = high >= std::numeric_limits<int>::max() ? ">= " + std::to_string(low) : range;
    return add({name, value, help, shown, [=](const std::string& text) {
                    errno = 0;
                    char* end = nullptr;
                    const long long v = std::strtoll(text.c_str(), &end, 10);
                    const bool digits = !text.empty() && (std::isdigit(static_cast<unsigned char>(text[0])) ||
                                                          (text[0] == '-' && text.size() > 1));
                    if (!digits || *end != '\0')
                        throw UsageError(badValue(name, text, "is not a whole number in " + range));
                    if (errno == ERANGE || v < low || v > high)
                        throw UsageError(badValue(name, text, "is out of range (" + range + ")"));
                    set(v);
                }});
}

OptionParser& OptionParser::integer(const std::string& name, const std::string& value, int& target, int low, int high,
                                    const std::string& help) {
    return integer(
        name, value, low, high, [&target](long long v) { target = static_cast<int>(v); }, help);
}

OptionParser& OptionParser::real(const std::string& name, const std::string& value, double& target, double low,
                                 double high, bool lowOpen, const std::string& help) {
    const std::string range = realRange(low, high, lowOpen);
    return add({name, value, help, range, [=, &target](const std::string& text) {
                    char* end = nullptr;
                    const double v = std::strtod(text.c_str(), &end);
                    const bool starts = !text.empty() && !std::isspace(static_cast<unsigned char>(text[0]));
                    if (!starts || *end != '\0' || !std::isfinite(v))
                        throw UsageError(badValue(name, text, "is not a number (" + range + ")"));
                    if (v < low || v > high || (lowOpen && v == low))
                        throw UsageError(badValue(name, text, "is out of range (" + range + ")"));
                    target = v;
                }});
}

OptionParser& OptionParser::text(const std::string& name, const std::string& value, std::string& target,
                                 const std::string& help) {
    return add({name, value, help, "", [&target](const std::string& text) { target = text; }});
}

OptionParser& OptionParser::choice(const std::string& name, const std::string& value,
                                   const std::vector<std::string>& choices, std::function<void(const std::string&)> set,
                                   const std::string& help) {
    return add({name, value, help, joined(choices, " | "), [=](const std::string& text) {
                    if (std::find(choices.begin(), choices.end(), text) == choices.end())
                        throw UsageError(badValue(name, text, "is not one of " + joined(choices, ", ")));
                    set(text);
                }});
}

OptionParser& OptionParser::custom(const std::string& name, const std::string& value,
                                   std::function<void(const std::string&)> parse, const std::string& help) {
    return add({name, value, help, "", [=](const std::string& text) {
                    try {
                        parse(text);
                    } catch (const UsageError& error) {
                        throw UsageError(badValue(name, text, error.what()));
                    }
                }});
}

bool OptionParser::parse(const std::vector<std::string>& args, std::vector<std::string>& positionals) const {
    for (const std::string& arg : args)
        if (arg == "--help" || arg == "-h") return false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (arg.size() < 2 || arg[0] != '-') {  // "-" is standard input
            positionals.push_back(arg);
            continue;
        }
        const auto option =
            std::find_if(options_.begin(), options_.end(), [&](const Option& o) { return o.name == arg; });
        if (option == options_.end()) throw UsageError("unknown option '" + arg + "'");
        if (option->value.empty()) {
            option->apply("");
            continue;
        }
        if (i + 1 >= args.size()) throw UsageError(arg + " needs a value (" + option->value + ")");
        option->apply(args[++i]);
    }
    return true;
}

std::string OptionParser::help() const {
    // The help texts start in one column; a longer name and value get a line of their own.
    std::size_t column = 0;
    for (const Option& o : options_)
        column = std::max(column, o.name.size() + (o.value.empty() ? 0 : 1 + o.value.size()));
    column = 2 + std::min<std::size_t>(column, 20) + 2;
    const std::string indent(column, ' ');
    std::string out = usage_ + "\n" + description_ + "options:\n";
    for (const Option& o : options_) {
        std::string head = "  " + o.name + (o.value.empty() ? "" : " " + o.value);
        head += head.size() + 2 <= column ? std::string(column - head.size(), ' ') : "\n" + indent;
        const std::string body = o.help + (o.range.empty() ? "" : " [" + o.range + "]");
        std::string indented;
        for (char c : body) indented += c == '\n' ? "\n" + indent : std::string(1, c);
        out += head + indented + '\n';
    }
    out += "  --help" + std::string(column - 8, ' ') + "this text\n";
    return out + footer_;
}

std::string OptionParser::shortUsage() const {
    return usage_.substr(0, usage_.find('\n')) + "\n(anechoic " + command_ + " --help lists every option)\n";
}

int reportUsageError(const OptionParser& parser, const UsageError& error) {
    std::cerr << "anechoic " << parser.command() << ": " << error.what() << '\n' << parser.shortUsage();
    return kUsageError;
}

}  // namespace anechoic::cli
