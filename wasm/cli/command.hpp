// Subcommands register themselves here, so each lives in its own file.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace anechoic::cli {

// Exit codes that mean something to scripts.
enum ExitCode { kSuccess = 0, kInputError = 1, kUsageError = 2, kInternalError = 3 };

struct Command {
    std::string name;
    std::string summary;  // one line for the top-level --help
    std::function<int(const std::vector<std::string>& args)> run;
};

std::vector<Command>& commands();

struct RegisterCommand {
    explicit RegisterCommand(Command command) { commands().push_back(std::move(command)); }
};

// Reads a file (or standard input for "-"); false when it cannot be read.
bool readInput(const std::string& path, std::string& text);

}  // namespace anechoic::cli
