// anechoic — command-line tool over the same core as the browser app.
#include "command.hpp"

#include <algorithm>
#include <exception>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>

namespace anechoic::cli {

std::vector<Command>& commands() {
    static std::vector<Command> all;
    return all;
}

bool readInput(const std::string& path, std::string& text) {
    if (path == "-") {
        text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
        return true;
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return false;
    std::ostringstream buffer;
    buffer << in.rdbuf();
    text = buffer.str();
    return true;
}

}  // namespace anechoic::cli

namespace {

void printUsage(std::ostream& out) {
    auto& all = anechoic::cli::commands();
    std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
    out << "usage: anechoic <command> [options]    (anechoic <command> --help for each)\n\ncommands:\n";
    for (const auto& command : all)
        out << "  " << command.name << std::string(12 - std::min<std::size_t>(11, command.name.size()), ' ')
            << command.summary << '\n';
    out << "\nexit codes: 0 success, 1 some input had errors, 2 wrong usage, 3 internal error\n";
}

}  // namespace

int main(int argc, char** argv) {
    using namespace anechoic::cli;
    std::vector<std::string> args(argv + 1, argv + argc);
    if (args.empty() || args[0] == "--help" || args[0] == "-h") {
        printUsage(args.empty() ? std::cerr : std::cout);
        return args.empty() ? kUsageError : kSuccess;
    }
    const std::string name = args[0];
    args.erase(args.begin());
    for (const Command& command : commands()) {
        if (command.name != name) continue;
        try {
            return command.run(args);
        } catch (const std::exception& error) {
            std::cerr << "anechoic " << name << ": " << error.what() << '\n';
            return kInternalError;
        }
    }
    std::cerr << "anechoic: unknown command '" << name << "'\n";
    printUsage(std::cerr);
    return kUsageError;
}
