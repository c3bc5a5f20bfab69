// anechoic inspect FILES... — what is in each BVH file, and what is wrong with it: skeleton,
// frames, frame rate, joint roles, gait cycles and located diagnostics, as text or --json.
#include "anatomy.hpp"
#include "bvh.hpp"
#include "command.hpp"
#include "dataset.hpp"
#include "inputs.hpp"
#include "labels_option.hpp"
#include "options.hpp"
#include "report_json.hpp"

#include <iostream>
#include <optional>
#include <stdexcept>

namespace anechoic::cli {
namespace {

struct Inspection {
    InputFile file;
    FileLabel label;
    BvhParseResult parsed;
    JointRoles roles;
    std::optional<GaitAnalysis> gait;
    std::string gaitError;  // when the gait analysis itself failed (missing roles are in gait.reason)
};

Inspection inspectFile(InputFile file, FileLabel label) {
    Inspection out;
    out.file = std::move(file);
    out.label = std::move(label);
    if (!out.file.error.empty()) return out;
    out.parsed = parseBvh(out.file.text, out.file.name);
    if (!out.parsed.ok()) return out;
    const Motion& m = *out.parsed.motion;
    out.roles = findJointRoles(m);
    try {
        const SkeletonTrack track = sampleSkeleton(m);
        out.gait = analyseGait(track, out.roles, computeJointAngles(m, track, out.roles, out.file.name));
    } catch (const std::exception& error) {
        out.gaitError = error.what();
    }
    return out;
}

void printText(const Inspection& in) {
    const Motion& m = *in.parsed.motion;
    std::cout << in.file.name << ": " << m.joints.size() << " joints, " << m.endSites.size() << " end sites, "
              << m.channelCount << " channels, " << m.frameCount << " frames at " << m.fps() << " fps ("
              << m.frameCount * m.frameTime << " s)\n";
    const TrialLabel& label = in.label.label;
    if (in.label.ok())
        std::cout << "  label: actor '" << label.actor << "', style '" << label.style << "', take '" << label.take
                  << "'\n";
    else
        std::cout << "  label: none: " << in.label.error << '\n';
    std::cout << "  roles:";
    for (int r = 0; r < kBodyRoleCount; ++r)
        std::cout << ' ' << roleName(roleAt(r)) << '='
                  << (in.roles.joint[r] >= 0 ? m.joints[static_cast<std::size_t>(in.roles.joint[r])].name
                                             : std::string("-"));
    std::cout << '\n';
    if (!in.gaitError.empty()) {
        std::cout << "  gait: not analysed: " << in.gaitError << '\n';
        return;
    }
    const GaitAnalysis& g = *in.gait;
    if (!g.usable) {
        std::cout << "  gait: unusable: " << g.reason << '\n';
        return;
    }
    std::cout << "  gait: " << cycleMethodName(g.method) << ", " << g.keptCycles << " of " << g.cycles.size()
              << " cycles kept, cycle " << g.cycleDuration << " s, cadence " << g.cadence << " steps/min, speed "
              << g.speed << " m/s\n";
    for (const GaitCycle& c : g.cycles)
        std::cout << "    frames " << c.startFrame << ".." << c.endFrame << "  " << c.duration << " s"
                  << (c.kept ? "" : "  dropped: " + c.rejection) << '\n';
    for (const std::string& note : g.notes) std::cout << "  note: " << note << '\n';
}

Json inspectionJson(const Inspection& in) {
    Json diagnostics = Json::array();
    if (!in.file.error.empty())
        diagnostics.push_back(diagnosticJson(Diagnostic{Severity::Error, in.file.name, 0, 0, in.file.error}));
    for (const Diagnostic& d : in.parsed.diagnostics) diagnostics.push_back(diagnosticJson(d));
    Json out = {{"file", in.file.name}, {"ok", in.parsed.ok()}, {"diagnostics", diagnostics}};
    if (!in.parsed.ok()) return out;
    const Motion& m = *in.parsed.motion;
    Json joints = Json::array();
    for (const Joint& j : m.joints) {
        std::vector<std::string> channels;
        for (ChannelType c : j.channels) channels.push_back(channelName(c));
        joints.push_back({{"name", j.name}, {"parent", j.parent}, {"channels", channels}});
    }
    out["skeleton"] = {{"joints", joints}, {"endSites", m.endSites.size()}, {"channels", m.channelCount}};
    out["frames"] = m.frameCount;
    out["frameTime"] = m.frameTime;
    out["fps"] = m.fps();
    out["duration"] = m.frameCount * m.frameTime;
    const TrialLabel& label = in.label.label;
    out["label"] = in.label.ok() ? Json{{"actor", label.actor}, {"style", label.style}, {"take", label.take}}
                                 : Json{{"error", in.label.error}};
    out["roles"] = rolesJson(m, in.roles);
    out["gait"] = in.gait ? gaitJson(*in.gait) : Json{{"usable", false}, {"reason", in.gaitError}};
    return out;
}

void writeJson(const std::vector<Inspection>& all) {
    int errors = 0, unusable = 0;
    Json files = Json::array();
    for (const Inspection& in : all) {
        files.push_back(inspectionJson(in));
        if (!in.parsed.ok())
            ++errors;
        else
            unusable += !in.gait || !in.gait->usable;
    }
    printDocument({{"schema", "anechoic-inspect"},
                   {"version", 1},
                   {"files", files},
                   {"summary", {{"files", all.size()}, {"errors", errors}, {"unusableForGait", unusable}}}});
}

int inspect(const std::vector<std::string>& args) {
    std::vector<std::string> patterns;
    bool asJson = false;
    LabelSource labelsFrom;
    OptionParser parser(
        "inspect", "usage: anechoic inspect [--json] [--labels RULE|FILE] FILES...",
        "FILES may be paths, folders (every .bvh inside, recursively), glob patterns, or - (standard input).\n"
        "Per file: joints, channels, frames, frame rate, label, joint-role mapping, gait cycles, diagnostics.\n"
        "Text goes to stdout and diagnostics to stderr.\n",
        "Exit codes: 0 every file parsed and labelled, 1 some file could not be read, had an error or\n"
        "no label, 2 wrong usage.\n");
    parser
        .flag("--json", asJson,
              "one JSON document on stdout instead of the text\n(schema \"anechoic-inspect\" version 1, docs/cli.md)")
        .custom(
            "--labels", "RULE|FILE",
            [&labelsFrom](const std::string& value) { labelsFrom = labelSourceArgument(value); },
            "how files are labelled, as for analyze (docs/cli.md); default: the file-name guess");
    try {
        if (!parser.parse(args, patterns)) {
            std::cout << parser.help();
            return kSuccess;
        }
        if (patterns.empty()) throw UsageError("no files given");
    } catch (const UsageError& error) {
        return reportUsageError(parser, error);
    }
    std::vector<Inspection> all;
    int status = kSuccess;
    std::vector<InputFile> files = collectInputs(patterns);
    std::vector<std::string> names;
    for (const InputFile& file : files) names.push_back(file.name);
    std::vector<FileLabel> labels;
    try {
        labels = labelInputs(labelsFrom, names);
    } catch (const std::invalid_argument& error) {
        std::cerr << "anechoic inspect: " << error.what() << '\n';
        return kInputError;
    }
    for (std::size_t f = 0; f < files.size(); ++f) {
        all.push_back(inspectFile(std::move(files[f]), labels[f]));
        const Inspection& in = all.back();
        if (!in.file.error.empty() || !in.parsed.ok() || !in.label.ok()) status = kInputError;
        if (asJson) continue;
        if (!in.file.error.empty()) std::cerr << in.file.name << ": error: " << in.file.error << '\n';
        for (const Diagnostic& d : in.parsed.diagnostics) std::cerr << d.toString() << '\n';
        if (in.parsed.ok()) printText(in);
    }
    if (asJson) writeJson(all);
    return status;
}

const RegisterCommand registered{
    {"inspect", "skeleton, frames, joint roles, gait cycles and diagnostics of BVH files", inspect}};

}  // namespace
}  // namespace anechoic::cli
