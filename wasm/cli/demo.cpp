// anechoic demo --out DIR — writes the built-in synthetic demo corpus as BVH files.
#include "command.hpp"
#include "demo_corpus.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace anechoic::cli {
namespace {

const char* const kHelp =
    "usage: anechoic demo --out DIR [--seed S] [--actors N] [--takes N] [--fps 60|120]\n"
    "Writes the synthetic emotional-walking corpus: N actors x 5 styles (neutral, happy, angry,\n"
    "sad, fearful) x N takes, named <actor>_<style>_<take>.bvh. Defaults: seed 2007, 13 actors,\n"
    "3 takes, 60 fps (195 files). The same options always give the same bytes.\n"
    "docs/demo-corpus.md lists the designed emotion effects (the ground truth).\n";

bool parseNumber(const std::string& text, long long& value) {
    if (text.empty() || text.size() > 18 || text.find_first_not_of("0123456789") != std::string::npos) return false;
    value = std::stoll(text);
    return true;
}

int demo(const std::vector<std::string>& args) {
    DemoCorpusOptions options;
    std::string out;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (arg == "--help" || arg == "-h") {
            std::cout << kHelp;
            return kSuccess;
        }
        if (arg != "--out" && arg != "--seed" && arg != "--actors" && arg != "--takes" && arg != "--fps") {
            std::cerr << "anechoic demo: unknown option '" << arg << "'\n" << kHelp;
            return kUsageError;
        }
        if (i + 1 >= args.size()) {
            std::cerr << "anechoic demo: " << arg << " needs a value\n";
            return kUsageError;
        }
        const std::string& value = args[++i];
        if (arg == "--out") {
            out = value;
            continue;
        }
        long long number = 0;
        if (!parseNumber(value, number)) {
            std::cerr << "anechoic demo: " << arg << " needs a whole non-negative number, not '" << value << "'\n";
            return kUsageError;
        }
        if (arg == "--seed")
            options.seed = static_cast<std::uint64_t>(number);
        else if (number > 1000) {
            std::cerr << "anechoic demo: " << arg << " " << value << " is out of range\n";
            return kUsageError;
        } else if (arg == "--actors")
            options.actors = static_cast<int>(number);
        else if (arg == "--takes")
            options.takes = static_cast<int>(number);
        else
            options.fps = static_cast<int>(number);
    }
    if (out.empty()) {
        std::cerr << "anechoic demo: --out DIR is required\n" << kHelp;
        return kUsageError;
    }
    try {
        validateDemoOptions(options);
    } catch (const std::invalid_argument& error) {
        std::cerr << "anechoic " << error.what() << '\n';
        return kUsageError;
    }
    std::error_code error;
    std::filesystem::create_directories(out, error);
    if (error) {
        std::cerr << out << ": error: cannot create the folder: " << error.message() << '\n';
        return kInputError;
    }
    const auto start = std::chrono::steady_clock::now();
    std::size_t bytes = 0, files = 0;
    for (const DemoTrialId& id : demoCorpusLayout(options)) {
        const DemoFile file = generateDemoFile(options, id);
        const std::filesystem::path path = std::filesystem::path(out) / file.name;
        std::ofstream stream(path, std::ios::binary);
        stream << file.text;
        if (!stream) {
            std::cerr << path.string() << ": error: cannot write the file\n";
            return kInputError;
        }
        bytes += file.text.size();
        ++files;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "wrote " << files << " synthetic demo files (" << bytes / 1000 << " kB) to " << out << " in "
              << seconds << " s (seed " << options.seed << ", " << options.fps << " fps)\n";
    return kSuccess;
}

const RegisterCommand registered{{"demo", "write the synthetic emotional-walking demo corpus as BVH files", demo}};

}  // namespace
}  // namespace anechoic::cli
