// anechoic synth MODEL.json --style angry=1 [--style sad=0.5] [--cycles 4] [--fps 60] --out walk.bvh [--points
// walk.csv] anechoic synth --fit FILES... --model-out MODEL.json [--sources N] [--seed S] [--mean-skeleton] Synthesises
// an emotional walk from a saved model (BVH on the model's reference skeleton, and optionally a CSV of 3-D joint
// positions per frame), or fits a model to BVH files and saves it.
#include "analysis.hpp"
#include "bvh.hpp"
#include "command.hpp"
#include "diagnostics.hpp"
#include "inputs.hpp"
#include "model_file.hpp"
#include "synthesis.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <thread>

namespace anechoic::cli {
namespace {

const char* const kHelp =
    "usage: anechoic synth MODEL.json [--style NAME=VALUE]... [--cycles C] [--fps F] [--keep-data-stride]\n"
    "                      [--lock-feet] --out WALK.bvh\n"
    "                      [--points WALK.csv]\n"
    "       anechoic synth --fit FILES... --model-out MODEL.json [--sources N] [--seed S] [--reference I] [--mean-skeleton]\n"
    "Synthesis: style values are one number per non-neutral style (unlisted = 0, all 0 = neutral), any real:\n"
    "blends (--style angry=0.5 --style sad=0.5) and exaggerations (--style angry=2) are allowed.\n"
    "  --cycles C   gait cycles to write (default 4)      --fps F   frame rate (default 60)\n"
    "  --out FILE   the BVH walk                          --points FILE   CSV of joint positions per frame\n"
    "  --keep-data-stride   a cycle travels the data's mean stride (default: the stride the legs make, feet planted)\n"
    "  --lock-feet          stance feet locked by a leg IK, swing feet clear the ground (hip and knee flexions\n"
    "                       then leave the model's values)\n"
    "  --mean-skeleton      the model's skeleton: bone offsets averaged over the trials (default: the reference trial's)\n"
    "Fitting: runs the analysis (positive weights, CV gamma) on FILES (paths, folders, globs) and writes the\n"
    "model as an anechoic-lab-model version 1 JSON document (docs/synthesis.md).\n"
    "Exit codes: 0 done, 1 unreadable input or a model that cannot be used, 2 wrong usage.\n";

struct Usage : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

double number(const std::string& option, const std::string& text) {
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != text.size() || text.empty() || !std::isfinite(v))
        throw Usage(option + " needs a number, not '" + text + "'");
    return v;
}

void writeText(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(path + ": cannot write the file");
}

int fit(const std::vector<std::string>& files, const std::string& modelOut, const AnalysisOptions& options,
        const SynthesisOptions& synthesis) {
    std::vector<std::unique_ptr<Motion>> motions;
    std::vector<TrialInput> inputs;
    int failures = 0;
    for (InputFile& file : collectInputs(files)) {
        if (!file.error.empty()) {
            std::cerr << file.name << ": error: " << file.error << '\n';
            ++failures;
            continue;
        }
        BvhParseResult parsed = parseBvh(file.text, file.name);
        for (const Diagnostic& d : parsed.diagnostics) std::cerr << d.toString() << '\n';
        if (!parsed.ok()) {
            ++failures;
            continue;
        }
        motions.push_back(std::make_unique<Motion>(std::move(*parsed.motion)));
        inputs.push_back(TrialInput{file.name, motions.back().get(), std::nullopt, std::nullopt});
    }
    const AnalysisResult analysis = analyse(inputs, options);
    const SynthesisModel model = buildSynthesisModel(analysis, inputs, synthesis);
    writeText(modelOut, synthesisModelToJson(model));
    std::cout << modelOut << ": model of " << inputs.size() << " files, reference '" << model.referenceTrial << "'"
              << (model.skeletonTrials > 0 ? ", mean skeleton of " + std::to_string(model.skeletonTrials) + " trials"
                                           : std::string())
              << ", styles";
    for (const std::string& s : model.styles) std::cout << ' ' << s;
    std::cout << " (neutral " << model.neutral << "), VAF " << model.vaf << '\n';
    for (const std::string& note : model.notes) std::cout << "  note: " << note << '\n';
    return failures > 0 ? kInputError : kSuccess;
}

int synth(const std::vector<std::string>& args) {
    std::string modelPath, out, points, modelOut;
    std::vector<std::string> fitFiles;
    std::vector<std::pair<std::string, double>> styles;
    double cycles = 4, fps = 60;
    bool fitting = false, keepDataStride = false, lockFeet = false;
    AnalysisOptions analysis;
    analysis.maxMatrixValues = 0;
    analysis.separation.positive = true;
    analysis.separation.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    SynthesisOptions synthesis;
    try {
        for (std::size_t i = 0; i < args.size(); ++i) {
            const std::string& arg = args[i];
            auto next = [&]() -> const std::string& {
                if (i + 1 >= args.size()) throw Usage(arg + " needs a value");
                return args[++i];
            };
            if (arg == "--help" || arg == "-h") {
                std::cout << kHelp;
                return kSuccess;
            } else if (arg == "--style") {
                const std::string& v = next();
                const std::size_t eq = v.find('=');
                if (eq == std::string::npos || eq == 0) throw Usage("--style needs NAME=VALUE, not '" + v + "'");
                styles.emplace_back(v.substr(0, eq), number("--style " + v.substr(0, eq), v.substr(eq + 1)));
            } else if (arg == "--cycles") {
                cycles = number(arg, next());
            } else if (arg == "--fps") {
                fps = number(arg, next());
            } else if (arg == "--out") {
                out = next();
            } else if (arg == "--points") {
                points = next();
            } else if (arg == "--fit") {
                fitting = true;
            } else if (arg == "--model-out") {
                modelOut = next();
            } else if (arg == "--sources") {
                analysis.separation.sources = static_cast<int>(number(arg, next()));
            } else if (arg == "--seed") {
                analysis.separation.seed = static_cast<std::uint64_t>(number(arg, next()));
            } else if (arg == "--reference") {
                synthesis.referenceTrial = static_cast<int>(number(arg, next()));
            } else if (arg == "--mean-skeleton") {
                synthesis.meanSkeleton = true;
            } else if (arg == "--keep-data-stride") {
                keepDataStride = true;
            } else if (arg == "--lock-feet") {
                lockFeet = true;
            } else if (!arg.empty() && arg[0] == '-' && arg != "-") {
                throw Usage("unknown option " + arg);
            } else if (fitting) {
                fitFiles.push_back(arg);
            } else if (modelPath.empty()) {
                modelPath = arg;
            } else {
                throw Usage("one model file only (got '" + modelPath + "' and '" + arg + "')");
            }
        }
        if (fitting) {
            if (fitFiles.empty() || modelOut.empty()) throw Usage("--fit needs FILES and --model-out MODEL.json");
        } else {
            if (modelPath.empty()) throw Usage("no model file given");
            if (out.empty() && points.empty())
                throw Usage("nothing to write: give --out WALK.bvh and/or --points WALK.csv");
            if (!(cycles > 0) || !(fps > 0)) throw Usage("--cycles and --fps must be positive");
        }
    } catch (const Usage& error) {
        std::cerr << "anechoic synth: " << error.what() << "\n" << kHelp;
        return kUsageError;
    }
    try {
        if (fitting) return fit(fitFiles, modelOut, analysis, synthesis);
        std::string text;
        if (!readInput(modelPath, text)) {
            std::cerr << modelPath << ": error: cannot read the file\n";
            return kInputError;
        }
        SynthesisModel model = synthesisModelFromJson(text, modelPath);
        if (keepDataStride) model.ground.keepDataStride = true;
        if (lockFeet) model.ground.lockFeet = true;
        const Synthesizer synthesizer(std::move(model));
        const Eigen::VectorXd e = styleValuesFrom(synthesizer.model(), styles);
        if (!out.empty()) writeText(out, synthesisBvh(synthesizer, e, cycles, fps));
        if (!points.empty()) writeText(points, synthesisPointsCsv(synthesizer, e, cycles, fps));
        std::cout << (out.empty() ? points : out) << ": " << cycles << " cycles of " << synthesizer.cycleSeconds(e)
                  << " s at " << fps << " fps on '" << synthesizer.model().referenceTrial << "'\n";
        return kSuccess;
    } catch (const InputError& error) {
        std::cerr << error.diagnostic().toString() << '\n';
        return kInputError;
    } catch (const std::invalid_argument& error) {
        std::cerr << "anechoic synth: error: " << error.what() << '\n';
        return kInputError;
    }
}

const RegisterCommand registered{
    {"synth", "synthesise an emotional walk (BVH, CSV) from a model file, or fit and save a model", synth}};

}  // namespace
}  // namespace anechoic::cli
