// anechoic inspect FILES... — what is in each BVH file, and what is wrong with it.
#include "bvh.hpp"
#include "command.hpp"

#include <iostream>

namespace anechoic::cli {
namespace {

const char* const kHelp =
    "usage: anechoic inspect FILES...   (- reads standard input)\n"
    "Prints joints, channels, frames and frame rate of each file, and its diagnostics on stderr.\n"
    "Exit code 1 when any file has an error.\n";

int inspect(const std::vector<std::string>& args) {
    std::vector<std::string> files;
    for (const std::string& arg : args) {
        if (arg == "--help" || arg == "-h") {
            std::cout << kHelp;
            return kSuccess;
        }
        files.push_back(arg);
    }
    if (files.empty()) {
        std::cerr << "anechoic inspect: no files given\n" << kHelp;
        return kUsageError;
    }
    int status = kSuccess;
    for (const std::string& path : files) {
        std::string text;
        if (!readInput(path, text)) {
            std::cerr << path << ": error: cannot read the file\n";
            status = kInputError;
            continue;
        }
        const BvhParseResult result = parseBvh(text, path);
        for (const Diagnostic& d : result.diagnostics) std::cerr << d.toString() << '\n';
        if (!result.ok()) {
            status = kInputError;
            continue;
        }
        const Motion& m = *result.motion;
        std::cout << path << ": " << m.joints.size() << " joints, " << m.channelCount << " channels, " << m.frameCount
                  << " frames at " << m.fps() << " fps (" << m.frameCount * m.frameTime << " s)\n";
    }
    return status;
}

const RegisterCommand registered{{"inspect", "skeleton, frames, frame rate and diagnostics of BVH files", inspect}};

}  // namespace
}  // namespace anechoic::cli
