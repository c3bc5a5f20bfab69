// anechoic synth MODEL.json --style angry=1 [--style sad=0.5] [--cycles 4] [--fps 60] --out walk.bvh [--points
// walk.csv] anechoic synth --fit FILES... --model-out MODEL.json [--sources N] [--seed S] [--mean-skeleton] Synthesises
// an emotional walk from a saved model (BVH on the model's reference skeleton, and optionally a CSV of 3-D joint
// positions per frame), or fits a model to BVH files and saves it.
#include "analysis.hpp"
#include "bvh.hpp"
#include "command.hpp"
#include "diagnostics.hpp"
#include "full_body_report.hpp"
#include "inputs.hpp"
#include "labels_option.hpp"
#include "model_file.hpp"
#include "options.hpp"
#include "plausibility.hpp"
#include "report_json.hpp"
#include "synthesis.hpp"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <thread>

namespace anechoic::cli {
namespace {

void writeText(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(path + ": cannot write the file");
}

int fit(const std::vector<std::string>& files, const std::string& modelOut, const AnalysisOptions& options,
        const SynthesisOptions& synthesis, const LabelSource& labelsFrom) {
    std::vector<std::unique_ptr<Motion>> motions;
    std::vector<TrialInput> inputs;
    int failures = 0;
    std::vector<InputFile> collected = collectInputs(files);
    std::vector<std::string> names;
    for (const InputFile& file : collected) names.push_back(file.name);
    const std::vector<FileLabel> labels = labelInputs(labelsFrom, names);  // a bad label file throws
    for (std::size_t f = 0; f < collected.size(); ++f) {
        InputFile& file = collected[f];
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
        inputs.push_back(TrialInput{file.name, motions.back().get(), std::nullopt, labels[f].label, labels[f].error});
    }
    const AnalysisResult analysis = analyse(inputs, options);
    const auto started = std::chrono::steady_clock::now();
    SynthesisOptions withThreads = synthesis;
    withThreads.fullBodyThreads = options.separation.threads;
    const SynthesisModel model = buildSynthesisModel(analysis, inputs, withThreads);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    writeText(modelOut, synthesisModelToJson(model));
    std::cout << modelOut << ": model of " << inputs.size() << " files, reference '" << model.referenceTrial << "'"
              << (model.skeletonTrials > 0 ? ", mean skeleton of " + std::to_string(model.skeletonTrials) + " trials"
                                           : std::string())
              << ", styles";
    for (const std::string& s : model.styles) std::cout << ' ' << s;
    std::cout << " (neutral " << model.neutral << "), VAF " << model.vaf << '\n';
    for (const std::string& note : model.notes) std::cout << "  note: " << note << '\n';
    if (model.fullBody.fitted) printFullBody(std::cout, model.fullBody, seconds);
    return failures > 0 ? kInputError : kSuccess;
}

struct Settings {
    std::string out, points, modelOut;
    std::vector<std::pair<std::string, double>> styles;
    double cycles = synthesisLimits().defaultCycles, fps = synthesisLimits().defaultFps;
    bool fitting = false, keepDataStride = false, lockFeet = false, freeFeet = false, report = false, json = false;
    AnalysisOptions analysis;
    SynthesisOptions synthesis;
    LabelSource labels;
};

// Every option of synth, bound to the settings it fills.
OptionParser synthOptions(Settings& s) {
    OptionParser parser(
        "synth",
        "usage: anechoic synth MODEL.json [--style NAME=VALUE]... [--cycles C] [--fps F] [--keep-data-stride]\n"
        "                      [--free-feet] [--report] [--json] --out WALK.bvh\n"
        "                      [--points WALK.csv]\n"
        "       anechoic synth --fit FILES... --model-out MODEL.json [--sources N] [--seed S] [--reference I] "
        "[--mean-skeleton]",
        "Synthesis: style values are one number per non-neutral style (unlisted = 0, all 0 = neutral), any real:\n"
        "blends (--style angry=0.5 --style sad=0.5) and exaggerations (--style angry=2) are allowed.\n"
        "Fitting: runs the analysis (positive weights, CV gamma) on FILES (paths, folders, globs) and writes the\n"
        "model as an anechoic-lab-model version 1 JSON document (docs/synthesis.md).\n",
        "Exit codes: 0 done, 1 unreadable input or a model that cannot be used, 2 wrong usage.\n");
    constexpr SynthesisLimits walk = synthesisLimits();
    parser
        .custom(
            "--style", "NAME=VALUE",
            [&s](const std::string& v) {
                const std::size_t eq = v.find('=');
                if (eq == std::string::npos || eq == 0) throw UsageError("is not NAME=VALUE");
                const std::string value = v.substr(eq + 1);
                char* end = nullptr;
                const double number = std::strtod(value.c_str(), &end);
                if (value.empty() || *end != '\0' || !std::isfinite(number))
                    throw UsageError("has no number after '='");
                s.styles.emplace_back(v.substr(0, eq), number);
            },
            "a style's value (repeatable); any real number")
        .real("--cycles", "C", s.cycles, walk.minCycles, walk.maxCycles, false, "gait cycles to write (default 4)")
        .real("--fps", "F", s.fps, walk.minFps, walk.maxFps, false, "frame rate (default 60)")
        .text("--out", "FILE", s.out, "the BVH walk")
        .text("--points", "FILE", s.points, "CSV of joint positions per frame")
        .flag("--keep-data-stride", s.keepDataStride,
              "a cycle travels the data's mean stride (default: the stride the legs make, feet planted)")
        .flag("--lock-feet", s.lockFeet,
              "the default: stance feet locked by a leg IK, flat on the ground, swing feet clear it\n"
              "(hip and knee flexions then leave the model's values a little)")
        .flag("--free-feet", s.freeFeet,
              "no foot lock: hip and knee follow the model's values exactly and the feet may slide\n"
              "(the ground contact still carries the body with the planted foot)")
        .flag("--report", s.report,
              "print the walk's plausibility report: foot slip, penetration, swing clearance, step\n"
              "symmetry, stride and speed against the data, joints outside the styles' range\n"
              "(green / amber / red with the reason; docs/synthesis.md)")
        .flag("--json", s.json, "one JSON document on stdout instead of the text lines, with the report")
        .flag("--fit", s.fitting, "fit a model to FILES instead of synthesising")
        .text("--model-out", "FILE", s.modelOut, "with --fit: where the model is written")
        .integer("--sources", "N", s.analysis.separation.sources, separationLimits().minSources,
                 separationLimits().maxSources, "with --fit: sources (default 3)")
        .custom(
            "--labels", "RULE|FILE", [&s](const std::string& value) { s.labels = labelSourceArgument(value); },
            "with --fit: how files are labelled, as for analyze (docs/cli.md)")
        .integer(
            "--seed", "S", 0, OptionParser::kNoUpperBound,
            [&s](long long v) { s.analysis.separation.seed = static_cast<std::uint64_t>(v); },
            "with --fit: seed of the restarts (default 1)")
        .integer("--reference", "I", s.synthesis.referenceTrial, 0, std::numeric_limits<int>::max(),
                 "with --fit: the trial (index among the files, from 0) whose skeleton the model\n"
                 "walks on (default: the first usable neutral trial)")
        .flag("--full-body", s.synthesis.fullBody,
              "with --fit: fit the full-body model (docs/synthesis.md) and make the styles' rotations from it")
        .flag("--mean-skeleton", s.synthesis.meanSkeleton,
              "with --fit: bone offsets averaged over the trials (default: the reference trial's)");
    return parser;
}

void printReport(const PlausibilityReport& report) {
    std::cout << "plausibility: " << gradeName(report.grade) << ": " << report.summary << '\n';
    for (const PlausibilityCheck& c : report.checks)
        std::cout << "  " << gradeName(c.grade) << "\t" << c.name << ": " << c.reason << '\n';
    for (const RangeExcursion& x : report.outsideRange)
        std::cout << "  outside the " << (report.rangeOfRecordings ? "recorded" : "styles' means'")
                  << " range: " << x.joint << " about " << x.axis << ' ' << x.value << " deg from its mean pose (range "
                  << x.low << ".." << x.high << ")\n";
}

// {schema, version, out, points, cycles, fps, frames, cycleSeconds, referenceTrial, styles {name: value},
// plausibility {...}}: docs/cli.md.
Json synthJson(const Settings& s, const Synthesizer& synthesizer, const Eigen::VectorXd& e, const Motion& walk,
               const PlausibilityReport& report) {
    Json styles = Json::object();
    for (int k = 0; k < e.size(); ++k) styles[synthesizer.model().styles[k]] = e[k];
    Json out;
    out["schema"] = "anechoic-synth";
    out["version"] = 2;
    out["out"] = s.out.empty() ? Json() : Json(s.out);
    out["points"] = s.points.empty() ? Json() : Json(s.points);
    out["cycles"] = s.cycles;
    out["fps"] = s.fps;
    out["frames"] = walk.frameCount;
    out["cycleSeconds"] = synthesizer.cycleSeconds(e);
    out["referenceTrial"] = synthesizer.model().referenceTrial;
    out["styles"] = styles;
    out["plausibility"] = Json::parse(plausibilityJson(report));
    return out;
}

int synth(const std::vector<std::string>& args) {
    Settings s;
    s.analysis.maxMatrixValues = 0;
    s.analysis.separation.positive = true;
    s.analysis.separation.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const OptionParser parser = synthOptions(s);
    std::vector<std::string> positionals;
    try {
        if (!parser.parse(args, positionals)) {
            std::cout << parser.help();
            return kSuccess;
        }
        if (s.fitting) {
            if (positionals.empty() || s.modelOut.empty())
                throw UsageError("--fit needs FILES and --model-out MODEL.json");
        } else {
            if (positionals.empty()) throw UsageError("no model file given");
            if (s.lockFeet && s.freeFeet) throw UsageError("--lock-feet and --free-feet contradict each other");
            if (positionals.size() > 1)
                throw UsageError("one model file only (got '" + positionals[0] + "' and '" + positionals[1] + "')");
            if (s.out.empty() && s.points.empty())
                throw UsageError("nothing to write: give --out WALK.bvh and/or --points WALK.csv");
        }
    } catch (const UsageError& error) {
        return reportUsageError(parser, error);
    }
    const std::string modelPath = s.fitting ? std::string() : positionals[0];
    try {
        if (s.fitting) return fit(positionals, s.modelOut, s.analysis, s.synthesis, s.labels);
        std::string text;
        if (!readInput(modelPath, text)) {
            std::cerr << modelPath << ": error: cannot read the file\n";
            return kInputError;
        }
        SynthesisModel model = synthesisModelFromJson(text, modelPath);
        if (s.keepDataStride) model.ground.keepDataStride = true;
        model.ground.lockFeet = !s.freeFeet;
        const Synthesizer synthesizer(std::move(model));
        const Eigen::VectorXd e = styleValuesFrom(synthesizer.model(), s.styles);
        const Motion walk = synthesizer.motion(e, s.cycles, s.fps);
        if (!s.out.empty()) writeText(s.out, writeBvh(walk));
        if (!s.points.empty()) writeText(s.points, synthesisPointsCsv(synthesizer, e, s.cycles, s.fps));
        const bool reported = s.report || s.json;
        const PlausibilityReport report = reported ? plausibilityReport(synthesizer, e, walk) : PlausibilityReport{};
        if (s.json) {
            printDocument(synthJson(s, synthesizer, e, walk, report));
            return kSuccess;
        }
        std::cout << (s.out.empty() ? s.points : s.out) << ": " << s.cycles << " cycles of "
                  << synthesizer.cycleSeconds(e) << " s at " << s.fps << " fps on '"
                  << synthesizer.model().referenceTrial << "'\n";
        if (s.report) printReport(report);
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
