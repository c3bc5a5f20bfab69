// anechoic stimuli DESIGN.json|MANIFEST.json --model MODEL.json --out DIR [--no-bvh]
// Writes a stimulus set (per stimulus a CSV of dot positions and screen coordinates and a BVH, plus
// manifest.json and manifest.csv) exactly as the page does; from a manifest it regenerates the set
// and checks every CSV's SHA-256 against the manifest's.
#include "command.hpp"
#include "diagnostics.hpp"
#include "model_file.hpp"
#include "options.hpp"
#include "sha256.hpp"
#include "stimulus_set.hpp"

#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#ifndef ANECHOIC_APP_VERSION
#define ANECHOIC_APP_VERSION "unknown"
#endif

namespace anechoic::cli {
namespace {

void writeText(const std::filesystem::path& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(path.string() + ": cannot write the file");
}

int run(const std::string& designPath, const std::string& modelPath, const std::string& outDir, bool bvh) {
    std::string designText, modelText;
    if (!readInput(designPath, designText)) {
        std::cerr << designPath << ": error: cannot read the file\n";
        return kInputError;
    }
    if (!readInput(modelPath, modelText)) {
        std::cerr << modelPath << ": error: cannot read the file\n";
        return kInputError;
    }
    const StimulusDesign design = designFromJson(designText, designPath);
    const bool fromManifest = design.fromManifest;
    ManifestPromise promise;
    if (fromManifest) promise = manifestPromiseFromJson(designText, designPath);
    const std::string modelSha = sha256Hex(modelText);
    if (fromManifest && promise.modelSha256 != modelSha) {
        std::cerr << modelPath << ": error: this model's SHA-256 is " << modelSha << ", the manifest was made with "
                  << promise.modelSha256 << " (a different model file)\n";
        return kInputError;
    }
    SynthesisModel model = synthesisModelFromJson(modelText, modelPath);
    model.ground.lockFeet = design.lockFeet;
    const Synthesizer synthesizer(std::move(model));
    const std::vector<DesignedStimulus> stimuli = expandDesign(design);
    std::filesystem::create_directories(outDir);
    std::vector<StimulusRecord> records;
    int differing = 0;
    for (std::size_t i = 0; i < stimuli.size(); ++i) {
        StimulusRecord r = makeStimulusRecord(synthesizer, stimuli[i], bvh);
        const std::filesystem::path dir(outDir);
        writeText(dir / (r.stimulus.id + ".csv"), r.csv);
        if (bvh) writeText(dir / (r.stimulus.id + ".bvh"), r.bvh);
        if (fromManifest && promise.csvSha256[i].second != r.csvSha256) {
            ++differing;
            std::cerr << r.stimulus.id << ".csv: SHA-256 " << r.csvSha256 << " differs from the manifest's "
                      << promise.csvSha256[i].second << '\n';
        }
        r.csv.clear();  // written; the manifest needs only the hashes
        r.bvh.clear();
        records.push_back(std::move(r));
    }
    StimulusSetInfo info;
    info.appVersion = ANECHOIC_APP_VERSION;
    info.modelFile = std::filesystem::path(modelPath).filename().string();
    info.modelSha256 = modelSha;
    info.bvh = bvh;
    writeText(std::filesystem::path(outDir) / "manifest.json", stimulusManifestJson(design, records, info));
    writeText(std::filesystem::path(outDir) / "manifest.csv", stimulusManifestCsv(design, records));
    std::cout << outDir << ": " << records.size() << " stimuli (" << (bvh ? "CSV + BVH" : "CSV")
              << ") and manifest.json, manifest.csv";
    if (fromManifest)
        std::cout << "; " << records.size() - differing << " of " << records.size()
                  << " CSV SHA-256 equal to the manifest's";
    std::cout << '\n';
    return differing > 0 ? kInputError : kSuccess;
}

int stimuli(const std::vector<std::string>& args) {
    std::string model, out;
    bool noBvh = false;
    OptionParser parser(
        "stimuli",
        "usage: anechoic stimuli DESIGN.json --model MODEL.json --out DIR [--no-bvh]\n"
        "       anechoic stimuli MANIFEST.json --model MODEL.json --out DIR [--no-bvh]",
        "Makes every stimulus of a design (factors x levels, docs/stimuli.md): DIR/<id>.csv (dots' 3-D positions\n"
        "and 2-D screen coordinates per frame), DIR/<id>.bvh (the walk at the stimulus's frame times), and\n"
        "DIR/manifest.json + DIR/manifest.csv (every stimulus with all its parameters, the model's SHA-256, the app\n"
        "version, the seeds, frame counts and fps). Given a manifest, regenerates its set and compares the SHA-256\n"
        "of every CSV with the manifest's. No video: the page renders videos from the same CSV coordinates.\n",
        "Exit codes: 0 done (and every hash equal), 1 unreadable or invalid input, a different model or a hash that\n"
        "differs, 2 wrong usage.\n");
    parser.text("--model", "MODEL.json", model, "the synthesis model (anechoic-lab-model, docs/synthesis.md)")
        .text("--out", "DIR", out, "the folder to write")
        .flag("--no-bvh", noBvh, "CSV files only, no BVH");
    std::vector<std::string> positionals;
    try {
        if (!parser.parse(args, positionals)) {
            std::cout << parser.help();
            return kSuccess;
        }
        if (positionals.size() > 1)
            throw UsageError("one design or manifest only (got '" + positionals[0] + "' and '" + positionals[1] + "')");
        if (positionals.empty() || model.empty() || out.empty())
            throw UsageError("needs DESIGN.json, --model MODEL.json and --out DIR");
    } catch (const UsageError& error) {
        return reportUsageError(parser, error);
    }
    const std::string& design = positionals[0];
    const bool bvh = !noBvh;
    try {
        return run(design, model, out, bvh);
    } catch (const InputError& error) {
        std::cerr << error.diagnostic().toString() << '\n';
        return kInputError;
    } catch (const std::invalid_argument& error) {
        std::cerr << "anechoic stimuli: error: " << error.what() << '\n';
        return kInputError;
    }
}

const RegisterCommand registered{
    {"stimuli", "make a point-light stimulus set (CSV, BVH, manifest) from a design, or regenerate a manifest's",
     stimuli}};

}  // namespace
}  // namespace anechoic::cli
