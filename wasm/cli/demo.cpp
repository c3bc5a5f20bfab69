// anechoic demo --out DIR — writes the built-in synthetic demo corpus as BVH files.
#include "command.hpp"
#include "demo_corpus.hpp"
#include "options.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace anechoic::cli {
namespace {

int demo(const std::vector<std::string>& args) {
    DemoCorpusOptions options;
    constexpr DemoCorpusLimits limits = demoCorpusLimits();
    std::string out;
    OptionParser parser("demo", "usage: anechoic demo --out DIR [--seed S] [--actors N] [--takes N] [--fps 60|120]",
                        "Writes the synthetic emotional-walking corpus: N actors x 5 styles (neutral, happy, angry,\n"
                        "sad, fearful) x N takes, named <actor>_<style>_<take>.bvh. Defaults: seed 2007, 13 actors,\n"
                        "3 takes, 60 fps (195 files). The same options always give the same bytes.\n"
                        "docs/demo-corpus.md lists the designed emotion effects (the ground truth).\n");
    parser.text("--out", "DIR", out, "the folder to write (created when missing)")
        .integer(
            "--seed", "S", 0, OptionParser::kNoUpperBound,
            [&options](long long v) { options.seed = static_cast<std::uint64_t>(v); },
            "seed of the corpus (default 2007)")
        .integer("--actors", "N", options.actors, limits.minActors, limits.maxActors, "actors (default 13)")
        .integer("--takes", "N", options.takes, limits.minTakes, limits.maxTakes,
                 "takes per actor and style (default 3)")
        .choice(
            "--fps", "F", {std::to_string(limits.fps[0]), std::to_string(limits.fps[1])},
            [&options](const std::string& v) { options.fps = std::stoi(v); }, "frame rate (default 60)");
    std::vector<std::string> positionals;
    try {
        if (!parser.parse(args, positionals)) {
            std::cout << parser.help();
            return kSuccess;
        }
        if (!positionals.empty()) throw UsageError("unexpected argument '" + positionals[0] + "'");
        if (out.empty()) throw UsageError("--out DIR is required");
        validateDemoOptions(options);
    } catch (const UsageError& error) {
        return reportUsageError(parser, error);
    } catch (const std::invalid_argument& error) {
        return reportUsageError(parser, UsageError(error.what()));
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
