// anechoic analyze FILES... — the whole pipeline (analysis.hpp) over a corpus: the VAF table,
// the emotion model in words, the model file, CSV exports, or one --json document.
#include "analysis.hpp"
#include "baselines.hpp"
#include "bvh.hpp"
#include "command.hpp"
#include "full_body_report.hpp"
#include "inputs.hpp"
#include "labels_option.hpp"
#include "model_file.hpp"
#include "options.hpp"
#include "report_json.hpp"
#include "separation_json.hpp"
#include "synthesis.hpp"
#include "validation_report.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <thread>

namespace anechoic::cli {
namespace {

struct Settings {
    std::vector<std::string> patterns;
    AnalysisOptions analysis;
    std::string dofSpec = "paper";
    std::string out, csv;
    LabelSource labels;
    SynthesisOptions synthesis;
    bool json = false, quiet = false;
    bool sweep = true;       // the full VAF table: PCA, FastICA, anechoic with and without positivity, n = 1..8
    bool coldSweep = false;  // the table's anechoic cells from cold restarts, not warm-started n -> n + 1
    // The table's fits: the page's Fig. 1 options (web/sweep-pool.js sweepOptions), so the CLI's table
    // is the page's. On the 195 demo walks they cost 88 s of CPU where the main fit's 3 x 100 cost
    // about 249 s, every cell within 0.0015 of those (bench/RESULTS.md).
    int sweepRestarts = 1;
    int sweepIterations = 30;
    bool validate = false;  // leave-one-actor-out validation (pipeline/validation.hpp)
    int validateMax = 8;
    std::string validateBy = "actor";
};

// The validation's result and how long it took.
struct ValidationRun {
    ActorValidation result;
    double seconds = 0;
};

// Every option of analyze, bound to the settings it fills (defaults are s's initial values).
OptionParser analyzeOptions(Settings& s) {
    AnalysisOptions& a = s.analysis;
    OptionParser p(
        "analyze", "usage: anechoic analyze FILES... [options]",
        "FILES may be paths, folders (every .bvh inside, recursively), glob patterns, or - (standard input).\n"
        "Runs parse -> gait cycles -> X -> anechoic fit -> PCA with the same n -> emotion model, and prints\n"
        "the VAF table (1 - ||X - X^||^2 / ||X - row means||^2), VAF per DoF, the emotion effects in words and\n"
        "the delay statistics.\n",
        "docs/cli.md documents both JSON schemas.\n"
        "Exit codes: 0 every file analysed; 1 some input had an error or was unusable (the others are still\n"
        "analysed and written; nothing is written when no file was usable or the data is too large);\n"
        "2 wrong usage; 3 internal error.\n");
    const SeparationLimits fit = separationLimits();
    p.integer("--sources", "N", a.separation.sources, fit.minSources, fit.maxSources,
              "sources of the anechoic model (default 3)")
        .flag("--positive", a.separation.positive, "non-negative weights (the paper's preferred variant)")
        .text("--dofs", "SPEC", s.dofSpec,
              "paper (default) | \"all flexion\" | \"all angles\" | \"hip_l.flexion, knee_r, ...\"")
        .integer("--samples", "N", a.dataset.samples, datasetLimits().minSamples, datasetLimits().maxSamples,
                 "samples per cycle (default 100)")
        .choice(
            "--cycles", "MODE", {"middle", "mean", "every", "whole"},
            [&a](const std::string& mode) {
                cycleSelectionFromName(mode == "whole" ? "whole clip" : mode, a.dataset.selection);
            },
            "the cycles of each file used (default middle)")
        .flag("--loops", a.dataset.gait.useLoopingClips,
              "use a clip that loops (one right-foot contact, last frame runs into the first)\n"
              "as one cycle; without it such a clip has no full cycle and is unusable")
        .text("--neutral", "STYLE", a.dataset.neutralStyle,
              "the neutral style (default: normal or neutral when present)")
        .custom(
            "--labels", "RULE|FILE",
            [&s](const std::string& value) {
                s.labels = labelSourceArgument(value);
                s.analysis.dataset.labelPattern = s.labels.rule;
            },
            "how files are labelled (docs/cli.md): style_actor_take, actor_style_take, folder\n"
            "(the style is the file's folder), a template such as \"{actor}-{style}-T{take}\",\n"
            "a regular expression with (?<style>...), (?<actor>...), (?<take>...) groups, or a\n"
            "label file (.csv with a header file,style[,actor,take], or .json); default: the\n"
            "name's <actor>_<style>_<take> (Bandai: dataset-1_walk_<style>_<take>). A file the\n"
            "rule does not match, or that the label file does not name, is unusable")
        .integer("--restarts", "R", a.separation.restarts, 1, 1000, "independent starts of the fit (default 3)")
        .integer("--iterations", "I", a.separation.maxIterations, 1, 100000, "iteration limit per start (default 100)")
        .integer(
            "--seed", "S", 0, OptionParser::kNoUpperBound,
            [&a](long long v) { a.separation.seed = static_cast<std::uint64_t>(v); },
            "seed of the restarts (default 1); same seed, same result")
        .integer("--threads", "T", a.separation.threads, 1, 256,
                 "threads (default: all cores); the result is identical for any T")
        .real("--gamma", "G", a.emotion.gamma, 0, std::numeric_limits<double>::infinity(), false,
              "L1 penalty of the emotion model (default: chosen by cross-validation)")
        .flag(
            "--one-se", [&a] { a.emotion.selection = GammaSelection::OneStandardError; },
            "the sparser one-standard-error gamma instead of the minimum CV error")
        .flag("--actor-offsets", a.emotion.actorOffsets,
              "per-actor offsets in the emotion model (needs actors in the file names)")
        .flag(
            "--no-emotion", [&a] { a.fitEmotions = false; }, "skip the emotion model")
        .flag(
            "--no-sweep", [&s] { s.sweep = false; },
            "VAF table of PCA (n = 1.." + std::to_string(fit.sweepSources) +
                ") and the fitted model only, without refitting every n")
        .flag(
            "--cold-sweep", [&s] { s.coldSweep = true; },
            "refit each n of the VAF table from its restarts (slower) instead of\n"
            "warm-starting n + 1 sources from the n-source fit")
        .integer("--sweep-restarts", "R", s.sweepRestarts, 1, 1000,
                 "starts of each cold fit of the VAF table (default 1, as the app's Fig. 1)")
        .integer("--sweep-iterations", "I", s.sweepIterations, 1, 100000,
                 "iteration limit of each fit of the VAF table (default 30, as the app's Fig. 1)")
        .integer(
            "--max-values", "V", 0, OptionParser::kNoUpperBound,
            [&a](long long v) { a.maxMatrixValues = static_cast<std::size_t>(v); },
            "refuse an X with more than V values (rows x samples); default 0 = no limit\n"
            "(the browser's limit is " +
                std::to_string(kBrowserMatrixValueLimit) + ")")
        .text("--out", "FILE", s.out,
              "write the synthesis model (anechoic-lab-model v1, docs/synthesis.md): the file\n"
              "`anechoic synth` reads and the app loads; needs the emotion model and cycles")
        .integer("--reference", "I", s.synthesis.referenceTrial, 0, std::numeric_limits<int>::max(),
                 "the trial (index among the files, from 0) whose skeleton the model walks on\n"
                 "(default: the first usable neutral trial)")
        .flag("--mean-skeleton", s.synthesis.meanSkeleton,
              "the model walks on bone offsets averaged over the trials with that skeleton")
        .flag("--full-body", s.synthesis.fullBody,
              "with --out: fit the full-body model (every moving joint's rotation vector as rows of\n"
              "X, docs/synthesis.md) and make the styles' rotations from it; prints its VAF per DoF")
        .text("--csv", "DIR", s.csv, "write X.csv, sources.csv, weights.csv, delays.csv, emotion.csv")
        .flag("--validate", s.validate,
              "leave-one-actor-out validation (docs/emotion-model.md): held-out VAF per n for the\n"
              "anechoic model, PCA and FastICA, the smallest n within 0.5 points of the best, and\n"
              "the style classified from the held-out weights (confusion matrix, accuracy, chance);\n"
              "refits every method once per actor and n: slow (minutes on the demo corpus)")
        .integer("--validate-max", "N", s.validateMax, 1, 32, "largest n of the validation (default 8)")
        .choice(
            "--validate-by", "GROUP", {"actor", "take", "file"}, [&s](const std::string& by) { s.validateBy = by; },
            "what a fold of --validate holds out: actor (default), take (new recordings of the\n"
            "same actors, e.g. Bandai's single actor) or file")
        .flag("--json", s.json, "one JSON document on stdout instead of the tables (schema anechoic-analyze v1)")
        .flag("--quiet", s.quiet, "no progress on stderr");
    return p;
}

// False when --help was asked for (s is then only defaulted).
bool parseArguments(const OptionParser& parser, const std::vector<std::string>& args, Settings& s) {
    if (!parser.parse(args, s.patterns)) return false;
    if (s.patterns.empty()) throw UsageError("no files given");
    try {
        s.analysis.dataset.dofs = parseDegreesOfFreedom(s.dofSpec);
    } catch (const std::invalid_argument& error) {
        throw UsageError(std::string("--dofs: ") + error.what());  // the message names the value
    }
    return true;
}

// A progress line on stderr: rewritten in place on a terminal, at most one line a second otherwise.
class ProgressLine {
public:
    explicit ProgressLine(bool enabled) : enabled_(enabled), terminal_(isatty(STDERR_FILENO) != 0) {}
    void show(const std::string& text, bool always = false) {
        if (!enabled_) return;
        const auto now = std::chrono::steady_clock::now();
        if (!always && !terminal_ && now - last_ < std::chrono::seconds(1)) return;
        last_ = now;
        if (terminal_)
            std::cerr << "\r\033[K" << text << std::flush;
        else
            std::cerr << text << '\n';
        open_ = terminal_;
    }
    void finish() {
        if (open_) std::cerr << '\n';
        open_ = false;
    }

private:
    bool enabled_, terminal_, open_ = false;
    std::chrono::steady_clock::time_point last_{};
};

std::string fixed(double v, int digits = 4) {
    if (!std::isfinite(v)) return "-";
    std::ostringstream out;
    out << std::fixed << std::setprecision(digits) << v;
    return out.str();
}

// PCA's VAF for every n from one SVD: the share of the centred energy in the first n singular values.
std::vector<double> pcaVafSweep(const PcaResult& p, int upTo) {
    const double total = p.singularValues.squaredNorm();
    std::vector<double> out;
    double sum = 0;
    for (int k = 0; k < std::min<int>(upTo, static_cast<int>(p.singularValues.size())); ++k) {
        sum += p.singularValues[k] * p.singularValues[k];
        out.push_back(total > 0 ? sum / total : 1.0);
    }
    return out;
}
constexpr int kSweep = separationLimits().sweepSources;

// The VAF table of every method and n. With --no-sweep: PCA from the one SVD and the fitted
// model at its own n (the other cells NaN); otherwise every method refitted for every n.
// The sweep's cells run in parallel on --threads threads; progress names the cells finished and
// the fit in progress.
SweepResult vafTable(const AnalysisResult& r, const Settings& s, ProgressLine& progress) {
    const int upTo = std::max(kSweep, r.separation.sources.count());
    if (s.sweep && !r.cancelled) {
        SweepOptions o;
        o.maxSources = std::min<int>(upTo, static_cast<int>(std::min(r.dataset.X.rows(), r.dataset.X.cols())));
        o.separation = s.analysis.separation;
        o.separation.restarts = s.sweepRestarts;
        o.separation.maxIterations = s.sweepIterations;
        o.separation.progress = nullptr;
        o.warmStart = !s.coldSweep;
        const auto started = std::chrono::steady_clock::now();
        o.progress = [&](const SweepProgress& p) {
            const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
            progress.show("analyze: VAF table, " + std::to_string(p.cell) + " of " + std::to_string(p.cells) +
                              " cells done, " + fixed(seconds, 0) + " s; " + baselineMethodName(p.method) +
                              " n = " + std::to_string(p.sources) +
                              (p.iteration >= 0 ? ", iteration " + std::to_string(p.iteration) : " done"),
                          p.cell == p.cells && p.iteration < 0);
            return true;
        };
        SweepResult table = baselineSweep(r.dataset.X, o);
        progress.finish();
        return table;
    }
    SweepResult t;
    const std::vector<double> pca = pcaVafSweep(r.pca, upTo);
    for (int n = 1; n <= static_cast<int>(pca.size()); ++n) t.sources.push_back(n);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const BaselineMethod fitted =
        s.analysis.separation.positive ? BaselineMethod::AnechoicPositive : BaselineMethod::Anechoic;
    t.methods = {BaselineMethod::Pca, fitted};
    t.vaf = {pca, std::vector<double>(pca.size(), nan)};
    const std::size_t n = static_cast<std::size_t>(r.separation.sources.count());
    if (n >= 1 && n <= pca.size()) t.vaf[1][n - 1] = r.separation.vaf;
    return t;
}

struct Parsed {
    InputFile file;
    BvhParseResult result;
};

// One line per matrix row: the prefix (row labels), then ",value" per column.
void writeCsvMatrix(const std::filesystem::path& path, const std::string& header,
                    const std::function<void(std::ostream&, Eigen::Index)>& prefix, const Eigen::MatrixXd& m) {
    std::ofstream out(path);
    out << header << '\n' << std::setprecision(17);
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
        prefix(out, i);
        for (Eigen::Index j = 0; j < m.cols(); ++j) out << ',' << m(i, j);
        out << '\n';
    }
    if (!out) throw std::runtime_error(path.string() + ": cannot write the file");
}

// RFC 4180: quoted when it holds a comma, quote or line break.
std::string csvField(const std::string& text) {
    if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
    std::string out = "\"";
    for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
    return out + "\"";
}

std::string columns(const std::string& stem, Eigen::Index count) {
    std::string out;
    for (Eigen::Index j = 0; j < count; ++j) out += "," + stem + std::to_string(j + 1);
    return out;
}

void writeCsv(const std::string& dir, const AnalysisResult& r) {
    std::filesystem::create_directories(dir);
    const Dataset& d = r.dataset;
    const std::vector<std::string> dofNames = r.dofNames();
    const auto rowLabels = [&](std::ostream& out, Eigen::Index i) {
        const RowLabel& l = d.rows[static_cast<std::size_t>(i)];
        out << l.sample << ',' << csvField(d.trials[static_cast<std::size_t>(l.trial)].name) << ',' << l.cycle << ','
            << dofNames[static_cast<std::size_t>(l.dof)];
    };
    const std::string rowHeader = "sample,file,cycle,dof";
    const std::filesystem::path folder(dir);
    writeCsvMatrix(folder / "X.csv", rowHeader + columns("t", d.X.cols()), rowLabels, d.X);
    writeCsvMatrix(folder / "weights.csv", rowHeader + columns("source", r.separation.weights.cols()), rowLabels,
                   r.separation.weights);
    writeCsvMatrix(folder / "delays.csv", rowHeader + columns("source", r.separation.delays.cols()), rowLabels,
                   r.separation.delays);
    const Eigen::MatrixXd sources = r.separation.sources.sample(r.separation.sources.period).transpose();
    writeCsvMatrix(
        folder / "sources.csv", "t" + columns("source", sources.cols()),
        [](std::ostream& out, Eigen::Index i) { out << i; }, sources);
    if (!r.emotionFitted) return;
    const EmotionModel& m = r.emotion.model;
    Eigen::MatrixXd emotion(m.features(), 1 + m.styleEffects.cols());
    emotion << m.neutralWeights, m.styleEffects;
    std::string header = "dof,source,neutral";
    for (const std::string& style : m.styles) header += "," + style;
    writeCsvMatrix(
        folder / "emotion.csv", header,
        [&](std::ostream& out, Eigen::Index p) {
            out << dofNames[static_cast<std::size_t>(p / m.sources)] << ',' << p % m.sources + 1;
        },
        emotion);
}

// The core's one JSON form of the sources (separation_json.hpp: period, bandLimit, coefficients as
// rows of re, im pairs), with the count and the sampled signals beside it.
Json sourcesJson(const SourceSignals& s) {
    const nlohmann::json core = s;
    Json out = {{"count", s.count()}};
    for (const char* key : {"period", "bandLimit", "coefficients"}) out[key] = Json(core.at(key));
    out["samples"] = matrixJson(s.sample(s.period));
    return out;
}

// Per style, per DoF: the mean of the rows' temporal means (posture) in degrees.
Json styleMeansJson(const AnalysisResult& r) {
    std::vector<std::string> seen;
    for (const std::string& style : r.emotionTrials.styles)
        if (std::find(seen.begin(), seen.end(), style) == seen.end()) seen.push_back(style);
    const int dofs = static_cast<int>(r.dataset.dofs.size());
    Json out = Json::array();
    for (const std::string& style : seen) {
        std::vector<double> mean(static_cast<std::size_t>(dofs), 0.0);
        int count = 0;
        for (int sample = 0; sample < r.dataset.sampleCount(); ++sample) {
            if (r.emotionTrials.styles[static_cast<std::size_t>(sample)] != style) continue;
            ++count;
            for (int dof = 0; dof < dofs; ++dof)
                mean[static_cast<std::size_t>(dof)] += r.dataset.rowMeans[r.dataset.row(sample, dof)];
        }
        for (double& v : mean) v /= count;
        out.push_back({{"style", style}, {"samples", count}, {"rowMeans", mean}});
    }
    return out;
}

// The "model" member of --json: the fitted primitives and emotion model as plain numbers.
Json modelJson(const AnalysisResult& r, const AnalysisOptions& o) {
    Json emotion;
    if (!r.emotionFitted) {
        emotion = {{"fitted", false}, {"reason", r.emotionReason}};
    } else {
        const EmotionModel& m = r.emotion.model;
        Json delays = Json::array();
        for (const StyleDelays& s : r.delays.styles)
            delays.push_back({{"style", s.style},
                              {"trials", s.trials},
                              {"mean", vectorJson(s.mean)},
                              {"spread", vectorJson(s.spread)}});
        emotion = {{"fitted", true},
                   {"neutral", m.neutral},
                   {"styles", m.styles},
                   {"gamma", m.gamma},
                   {"neutralWeights", vectorJson(m.neutralWeights)},
                   {"styleEffects", matrixJson(m.styleEffects)},
                   {"actors", m.actors},
                   {"actorOffsets", matrixJson(m.actorOffsets)},
                   {"nonZeroCount", m.nonZeroCount()},
                   {"delays", delays}};
    }
    return {{"schema", "anechoic-model"},
            {"version", 2},
            {"dofs", r.dofNames()},
            {"samples", r.dataset.samples},
            {"positive", o.separation.positive},
            {"vafDefinition", "1 - ||X - X^||^2 / ||X - row means||^2"},
            {"vaf", r.separation.vaf},
            {"sources", sourcesJson(r.separation.sources)},
            {"styleMeans", styleMeansJson(r)},
            {"emotion", emotion}};
}

// One entry per input file: its diagnostics and, when it became a trial, its label, VAF and gait.
Json filesJson(const std::vector<Parsed>& parsed, const std::vector<int>& trialOfFile, const AnalysisResult* r) {
    Json files = Json::array();
    for (std::size_t f = 0; f < parsed.size(); ++f) {
        const Parsed& p = parsed[f];
        Json diagnostics = Json::array();
        if (!p.file.error.empty())
            diagnostics.push_back(diagnosticJson(Diagnostic{Severity::Error, p.file.name, 0, 0, p.file.error}));
        for (const Diagnostic& d : p.result.diagnostics) diagnostics.push_back(diagnosticJson(d));
        Json file = {{"file", p.file.name}, {"ok", p.result.ok()}, {"diagnostics", diagnostics}};
        const int t = trialOfFile[f];
        if (r && t >= 0) {
            const TrialSummary& trial = r->dataset.trials[static_cast<std::size_t>(t)];
            file["usable"] = trial.usable;
            file["reason"] = trial.reason;
            file["notes"] = trial.notes;
            file["label"] = {{"actor", trial.label.actor}, {"style", trial.label.style}, {"take", trial.label.take}};
            file["firstSample"] = trial.firstSample;
            file["sampleCount"] = trial.sampleCount;
            if (!r->cancelled) {
                file["vaf"] = r->vafPerTrial[static_cast<std::size_t>(t)];
                file["pcaVaf"] = r->pcaVafPerTrial[static_cast<std::size_t>(t)];
            }
            file["gait"] = gaitJson(trial.gait);
        }
        files.push_back(std::move(file));
    }
    return files;
}

// The emotion model: whether it was fitted (and why not), its features per style, the delay statistics.
Json emotionJson(const AnalysisResult& r, const std::vector<std::string>& names) {
    Json out = {{"fitted", r.emotionFitted}, {"reason", r.emotionReason}};
    if (!r.emotionFitted) return out;
    Json features = Json::array();
    for (const StyleFeatures& f : r.features) {
        Json dofs = Json::array();
        for (const DofEffect& e : f.dofs)
            dofs.push_back({{"dof", names[static_cast<std::size_t>(e.dof)]},
                            {"neutralAmplitude", e.neutralAmplitude},
                            {"styleAmplitude", e.styleAmplitude},
                            {"changeDegrees", e.changeDegrees},
                            {"changePercent", e.changePercent},
                            {"measuredChangePercent", e.measuredChangePercent},
                            {"zero", e.zero}});
        features.push_back({{"style", f.style}, {"warnings", f.warnings}, {"dofs", dofs}});
    }
    out["gamma"] = r.emotion.model.gamma;
    out["crossValidated"] = r.emotion.crossValidated;
    out["nonZeroCount"] = r.emotion.model.nonZeroCount();
    out["description"] = r.featureDescription;
    out["warnings"] = r.emotionWarnings;
    out["features"] = features;
    out["delays"] = {{"summary", r.delays.summary},
                     {"styleIndependent", r.delays.styleIndependent},
                     {"medianRatio", r.delays.medianRatio},
                     {"largestBetweenSpread", r.delays.largestBetweenSpread}};
    return out;
}

// The dataset, the fit, the VAF table and per DoF, the emotion model and the model: after an analysis.
void addResults(Json& doc, const AnalysisResult& r, const AnalysisOptions& o, const SweepResult& table,
                const ValidationRun* validation) {
    const Dataset& d = r.dataset;
    int usable = 0;
    for (const TrialSummary& t : d.trials) usable += t.usable;
    doc["dataset"] = {{"rows", static_cast<long long>(d.X.rows())},
                      {"cols", static_cast<long long>(d.X.cols())},
                      {"samples", d.sampleCount()},
                      {"usableFiles", usable},
                      {"dofs", r.dofNames()},
                      {"neutralStyle", d.neutralStyle},
                      {"cycles", cycleSelectionName(d.selection)}};
    const SeparationResult& sep = r.separation;
    doc["separation"] = {{"vaf", sep.vaf},
                         {"cost", sep.cost},
                         {"stopReason", stopReasonName(sep.stopReason)},
                         {"iterations", static_cast<long long>(sep.history.size()) - 1},
                         {"restartUsed", sep.restartUsed},
                         {"restartCosts", sep.restartCosts},
                         {"bandLimit", sep.bandLimit},
                         {"period", sep.period}};
    Json vaf = Json::array();
    for (std::size_t m = 0; m < table.methods.size(); ++m)
        for (std::size_t k = 0; k < table.sources.size(); ++k)
            if (std::isfinite(table.vaf[m][k]))
                vaf.push_back({{"method", baselineMethodName(table.methods[m])},
                               {"n", table.sources[k]},
                               {"vaf", table.vaf[m][k]}});
    doc["vaf"] = vaf;
    Json perDof = Json::array();
    const std::vector<std::string> names = r.dofNames();
    for (std::size_t k = 0; k < names.size() && !r.cancelled; ++k)
        perDof.push_back({{"dof", names[k]}, {"anechoic", r.vafPerDof[k]}, {"pca", r.pcaVafPerDof[k]}});
    doc["vafPerDof"] = perDof;
    doc["emotion"] = emotionJson(r, names);
    if (validation) doc["validation"] = validationJson(validation->result, validation->seconds);
    if (!r.cancelled) doc["model"] = modelJson(r, o);
}

void writeDocument(const std::vector<Parsed>& parsed, const std::vector<int>& trialOfFile, const AnalysisResult* r,
                   const std::string& failure, const Settings& s, const SweepResult& table,
                   const ValidationRun* validation = nullptr, const SynthesisModel* model = nullptr) {
    const AnalysisOptions& o = s.analysis;
    Json doc = {{"schema", "anechoic-analyze"}, {"version", 1}};
    doc["options"] = {{"sources", o.separation.sources},
                      {"positive", o.separation.positive},
                      {"dofs", s.dofSpec},
                      {"samples", o.dataset.samples},
                      {"cycles", cycleSelectionName(o.dataset.selection)},
                      {"restarts", o.separation.restarts},
                      {"maxIterations", o.separation.maxIterations},
                      {"seed", o.separation.seed},
                      {"threads", o.separation.threads},
                      {"sweepRestarts", s.sweepRestarts},
                      {"sweepIterations", s.sweepIterations},
                      {"warmSweep", !s.coldSweep}};
    doc["analysed"] = r != nullptr;
    doc["error"] = failure;
    doc["vafDefinition"] = "1 - ||X - X^||^2 / ||X - row means||^2 (row means = each row's temporal mean)";
    doc["files"] = filesJson(parsed, trialOfFile, r);
    if (r) addResults(doc, *r, o, table, validation);
    if (model && model->fullBody.fitted) doc["fullBody"] = fullBodyJson(model->fullBody);
    printDocument(doc);
}

// Leave-one-actor-out for n = 1..--validate-max (and the fitted n), with the analysis's fit options.
std::unique_ptr<ValidationRun> validate(const AnalysisResult& r, const Settings& s, ProgressLine& progress) {
    ActorValidationOptions o;
    o.groupBy = s.validateBy;
    o.maxSources = s.validateMax;
    o.classifySources = r.separation.sources.count();
    o.positive = s.analysis.separation.positive;
    o.separation = s.analysis.separation;
    o.separation.progress = nullptr;
    const auto started = std::chrono::steady_clock::now();
    o.progress = [&](const GroupValidationProgress& p) {
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
        progress.show("analyze: leave-one-" + s.validateBy + "-out, " + std::to_string(p.cell) + " of " +
                          std::to_string(p.cells) + " fits done, " + fixed(seconds, 0) + " s",
                      p.cell == p.cells);
        return true;
    };
    auto run = std::make_unique<ValidationRun>();
    run->result = validateAcrossActors(r.dataset, o);
    run->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    progress.finish();
    return run;
}

void printTables(const AnalysisResult& r, const SweepResult& table) {
    const Dataset& d = r.dataset;
    int usable = 0;
    for (const TrialSummary& t : d.trials) usable += t.usable;
    std::cout << "data: " << usable << " usable of " << d.trials.size() << " files, X = " << d.X.rows() << " x "
              << d.X.cols() << " (" << d.dofs.size() << " DoFs, " << cycleSelectionName(d.selection)
              << " cycle), neutral style '" << d.neutralStyle << "'\n";
    for (const TrialSummary& t : d.trials)
        if (!t.usable) std::cout << "  unusable: " << t.name << ": " << t.reason << '\n';
    std::cout << "\nVAF = 1 - ||X - X^||^2 / ||X - row means||^2\n" << std::left << std::setw(20) << "method";
    for (int n : table.sources) std::cout << std::setw(8) << ("n=" + std::to_string(n));
    for (std::size_t m = 0; m < table.methods.size(); ++m) {
        static const char* const labels[] = {"PCA", "FastICA", "anechoic", "anechoic, positive"};
        std::cout << '\n' << std::setw(20) << labels[static_cast<int>(table.methods[m])];
        for (double v : table.vaf[m]) std::cout << std::setw(8) << (std::isfinite(v) ? fixed(v) : "");
    }
    const int n = r.separation.sources.count();
    std::cout << "\n(fitted model, n = " << n << ": VAF " << fixed(r.separation.vaf) << "; "
              << stopReasonName(r.separation.stopReason) << " after " << r.separation.history.size() - 1
              << " iterations, restart " << r.separation.restartUsed + 1 << " of " << r.separation.restartCosts.size()
              << ")\n";
    if (r.cancelled) return;
    std::cout << "\nVAF per DoF (n = " << n << ")\n"
              << std::setw(22) << "dof" << std::setw(10) << "anechoic"
              << "PCA\n";
    const std::vector<std::string> names = r.dofNames();
    for (std::size_t k = 0; k < names.size(); ++k)
        std::cout << std::setw(22) << names[k] << std::setw(10) << fixed(r.vafPerDof[k]) << fixed(r.pcaVafPerDof[k])
                  << '\n';
    std::cout << std::right;
    if (!r.emotionFitted) {
        std::cout << "\nemotion model: not fitted: " << r.emotionReason << '\n';
        return;
    }
    std::cout << "\nemotion model: gamma " << r.emotion.model.gamma
              << (r.emotion.crossValidated ? " (cross-validated)" : "") << ", " << r.emotion.model.nonZeroCount()
              << " non-zero effects of " << r.emotion.model.styleEffects.size() << '\n';
    for (const std::string& line : r.featureDescription) std::cout << "  " << line << '\n';
    for (const std::string& warning : r.emotionWarnings) std::cout << "  warning: " << warning << '\n';
    std::cout << "delays: " << r.delays.summary << '\n';
}

// Every file read and parsed, its problems printed (unless --json); `status` becomes kInputError
// when one could not be read or parsed.
std::vector<Parsed> readInputs(const Settings& s, ProgressLine& progress, int& status) {
    std::vector<Parsed> parsed;
    for (InputFile& file : collectInputs(s.patterns)) {
        progress.show("analyze: reading " + file.name);
        Parsed p{std::move(file), {}};
        if (p.file.error.empty()) p.result = parseBvh(p.file.text, p.file.name);
        p.file.text.clear();
        p.file.text.shrink_to_fit();
        if (!p.file.error.empty() || !p.result.ok()) status = kInputError;
        if (!s.json) {
            if (!p.file.error.empty()) std::cerr << p.file.name << ": error: " << p.file.error << '\n';
            for (const Diagnostic& d : p.result.diagnostics) std::cerr << d.toString() << '\n';
        }
        parsed.push_back(std::move(p));
    }
    return parsed;
}

// The parsed files as the analysis's trials, with the label file's labels; trialOfFile[f] is file
// f's trial (-1: not parsed). Throws std::invalid_argument when a label file's row names no file.
std::vector<TrialInput> trialInputs(const std::vector<Parsed>& parsed, const LabelSource& labelsFrom,
                                    std::vector<int>& trialOfFile) {
    std::vector<FileLabel> labels;
    if (labelsFrom.fromFile()) {
        std::vector<std::string> names;
        for (const Parsed& p : parsed) names.push_back(p.file.name);
        labels = labelInputs(labelsFrom, names);
    }
    std::vector<TrialInput> inputs;
    for (std::size_t f = 0; f < parsed.size(); ++f) {
        const Parsed& p = parsed[f];
        trialOfFile.push_back(p.result.ok() ? static_cast<int>(inputs.size()) : -1);
        if (!p.result.ok()) continue;
        TrialInput input{p.file.name, &*p.result.motion};
        if (!labels.empty()) {
            input.label = labels[f].label;
            input.labelError = labels[f].error;
        }
        inputs.push_back(input);
    }
    return inputs;
}

// The analysis with progress lines; null with `failure` saying why when it could not run.
std::unique_ptr<AnalysisResult> runAnalysis(const std::vector<TrialInput>& inputs, Settings& s, ProgressLine& progress,
                                            std::string& failure) {
    s.analysis.stage = [&](AnalysisStage stage) {
        progress.show(std::string("analyze: ") + analysisStageName(stage), true);
    };
    s.analysis.separation.progress = [&](const FitProgress& p) {
        progress.show("analyze: separation, start " + std::to_string(p.restart + 1) + " of " +
                      std::to_string(s.analysis.separation.restarts) + ", iteration " + std::to_string(p.iteration) +
                      ", VAF " + fixed(p.vaf, 5));
        return true;
    };
    std::unique_ptr<AnalysisResult> result;
    if (inputs.empty()) {
        failure = "no file could be read and parsed";
    } else {
        try {
            s.analysis.emotion.threads = s.analysis.separation.threads;  // the CV folds too
            result = std::make_unique<AnalysisResult>(analyse(inputs, s.analysis));
        } catch (const AnalysisTooLarge& error) {
            failure = error.what();
        } catch (const std::invalid_argument& error) {
            failure = error.what();
        }
    }
    progress.finish();
    return result;
}

// The synthesis model of --out (with its full-body fit), how long it took, or why there is none.
struct ModelRun {
    std::unique_ptr<SynthesisModel> model;
    double seconds = 0;
    std::string error;
};

ModelRun buildModel(const AnalysisResult& result, const std::vector<TrialInput>& inputs, const Settings& s) {
    ModelRun run;
    if (s.out.empty() || result.cancelled) return run;
    const auto started = std::chrono::steady_clock::now();
    try {
        run.model = std::make_unique<SynthesisModel>(buildSynthesisModel(result, inputs, s.synthesis));
    } catch (const std::invalid_argument& error) {
        run.error = error.what();
    }
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return run;
}

// --out (the synthesis model) and --csv; kInputError with a message when one cannot be written.
int writeOutputFiles(const AnalysisResult& result, const ModelRun& model, const Settings& s) {
    if (!s.out.empty()) {
        if (!model.model) {
            std::cerr << s.out << ": error: no synthesis model to write: " << model.error << '\n';
            return kInputError;
        }
        std::ofstream out(s.out, std::ios::binary);
        out << synthesisModelToJson(*model.model);
        if (!out) {
            std::cerr << s.out << ": error: cannot write the model file\n";
            return kInputError;
        }
    }
    if (!s.csv.empty()) {
        try {
            writeCsv(s.csv, result);
        } catch (const std::exception& error) {
            std::cerr << s.csv << ": error: " << error.what() << '\n';
            return kInputError;
        }
    }
    return kSuccess;
}

int analyze(const std::vector<std::string>& args) {
    Settings s;
    s.analysis.maxMatrixValues = 0;
    s.analysis.separation.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const OptionParser parser = analyzeOptions(s);
    try {
        if (!parseArguments(parser, args, s)) {
            std::cout << parser.help();
            return kSuccess;
        }
    } catch (const UsageError& error) {
        return reportUsageError(parser, error);
    }
    ProgressLine progress(!s.quiet);
    int status = kSuccess;
    const std::vector<Parsed> parsed = readInputs(s, progress, status);
    std::vector<int> trialOfFile;
    std::vector<TrialInput> inputs;
    try {
        inputs = trialInputs(parsed, s.labels, trialOfFile);
    } catch (const std::invalid_argument& error) {
        std::cerr << "anechoic analyze: " << error.what() << '\n';
        return kInputError;
    }

    const auto started = std::chrono::steady_clock::now();
    std::string failure;
    const std::unique_ptr<AnalysisResult> result = runAnalysis(inputs, s, progress, failure);
    if (!result) {
        if (s.json) writeDocument(parsed, trialOfFile, nullptr, failure, s, SweepResult{});
        std::cerr << "anechoic analyze: " << failure << '\n';
        return kInputError;
    }
    for (const TrialSummary& t : result->dataset.trials)
        if (!t.usable) {
            status = kInputError;
            if (!s.json) std::cerr << t.name << ": unusable: " << t.reason << '\n';
        }
    if (!s.quiet && s.sweep)
        std::cerr << "analyze: VAF table: refitting every method for n = 1.." << kSweep << " on "
                  << s.analysis.separation.threads << " thread(s), each fit at most " << s.sweepIterations
                  << " iterations, " << s.sweepRestarts << " start(s) for a cold one\n";
    const SweepResult table = vafTable(*result, s, progress);
    std::unique_ptr<ValidationRun> validation;
    if (s.validate && !result->cancelled) validation = validate(*result, s, progress);
    s.synthesis.fullBodyThreads = s.analysis.separation.threads;
    const ModelRun model = buildModel(*result, inputs, s);
    if (s.json) {
        writeDocument(parsed, trialOfFile, result.get(), "", s, table, validation.get(), model.model.get());
    } else {
        printTables(*result, table);
        if (validation) printValidation(validation->result, validation->seconds);
        if (model.model && model.model->fullBody.fitted) {
            std::cout << '\n';
            printFullBody(std::cout, model.model->fullBody, model.seconds);
        }
    }
    if (writeOutputFiles(*result, model, s) != kSuccess) return kInputError;
    if (!s.quiet)
        std::cerr << "analyze: done in "
                  << fixed(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), 1) << " s"
                  << (s.out.empty() ? "" : ", model written to " + s.out)
                  << (s.csv.empty() ? "" : ", CSV written to " + s.csv) << '\n';
    return status;
}

const RegisterCommand registered{
    {"analyze", "the whole pipeline over a corpus: VAF table, emotion model, model file, CSV", analyze}};

}  // namespace
}  // namespace anechoic::cli
