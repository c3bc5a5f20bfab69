// One declarative argument parser for every subcommand: each option is declared once with its
// name, value kind, range and help text; the parser validates every value (an error names the
// option and the value) and the subcommand's --help is generated from the same declarations.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace anechoic::cli {

// Wrong usage (exit code 2): an unknown option, a missing or bad value, missing arguments.
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

class OptionParser {
public:
    // usage: the "usage: ..." lines (without the trailing newline); description: the paragraph
    // under them; footer: what follows the option list (exit codes, where the schemas are).
    OptionParser(std::string command, std::string usage, std::string description, std::string footer = "");

    // An option without a value.
    OptionParser& flag(const std::string& name, bool& target, const std::string& help);
    OptionParser& flag(const std::string& name, std::function<void()> set, const std::string& help);
    // No upper bound for integer() (any bound from INT_MAX up is shown as ">= low" in --help).
    static constexpr long long kNoUpperBound = 1LL << 62;
    // A whole number in low..high.
    OptionParser& integer(const std::string& name, const std::string& value, long long low, long long high,
                          std::function<void(long long)> set, const std::string& help);
    OptionParser& integer(const std::string& name, const std::string& value, int& target, int low, int high,
                          const std::string& help);
    // A finite real number in low..high (low excluded when lowOpen: "positive").
    OptionParser& real(const std::string& name, const std::string& value, double& target, double low, double high,
                       bool lowOpen, const std::string& help);
    // Any text (a path, a pattern).
    OptionParser& text(const std::string& name, const std::string& value, std::string& target, const std::string& help);
    // One of a fixed list of words.
    OptionParser& choice(const std::string& name, const std::string& value, const std::vector<std::string>& choices,
                         std::function<void(const std::string&)> set, const std::string& help);
    // Any other value: parse throws UsageError with the reason (e.g. "is not NAME=VALUE"); the
    // parser prefixes the option and the value. Repeatable options use this.
    OptionParser& custom(const std::string& name, const std::string& value,
                         std::function<void(const std::string&)> parse, const std::string& help);

    // Parses args (positionals, including "-", go to positionals in order). False when --help or
    // -h was given (anywhere): then nothing else is parsed and the caller prints help(). Throws
    // UsageError on the first bad argument.
    bool parse(const std::vector<std::string>& args, std::vector<std::string>& positionals) const;

    // The generated --help text.
    std::string help() const;
    // The first usage line and where the full help is: printed after a usage error.
    std::string shortUsage() const;
    const std::string& command() const { return command_; }

    // "--sources: 'three' is not a whole number in 1..32" and the like, for checks after parsing.
    static std::string badValue(const std::string& name, const std::string& text, const std::string& reason);

private:
    struct Option {
        std::string name, value, help, range;  // value empty for a flag; range shown in --help
        std::function<void(const std::string&)> apply;
    };
    OptionParser& add(Option option);
    std::string command_, usage_, description_, footer_;
    std::vector<Option> options_;
};

// Prints the error and the short usage on stderr, returns the usage exit code.
int reportUsageError(const OptionParser& parser, const UsageError& error);

}  // namespace anechoic::cli
