// libFuzzer target: the stimulus design / manifest reader on arbitrary bytes must never crash, hang
// or let anything but its documented errors escape; what it accepts must expand within the limits
// and survive designToJson -> designFromJson unchanged. Build and run: docs/stimuli.md ("Fuzzing").
#include "diagnostics.hpp"
#include "stimulus_spec.hpp"

#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

using namespace anechoic;

namespace {
void check(bool condition) {
    if (!condition) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    StimulusLimits limits;
    limits.maxStimuli = 64;  // keep each input cheap; the limit path is exercised too
    limits.maxDocumentBytes = 1 << 16;
    const std::string text(reinterpret_cast<const char*>(data), size);
    StimulusDesign design;
    try {
        design = designFromJson(text, "fuzz.json", limits);
    } catch (const InputError& error) {
        check(!error.diagnostic().message.empty());
        return 0;
    }
    check(designCount(design, limits) <= limits.maxStimuli);
    try {
        const std::vector<DesignedStimulus> stimuli = expandDesign(design, limits);
        check(static_cast<long long>(stimuli.size()) == designCount(design, limits));
        for (const DesignedStimulus& s : stimuli) {
            validateSpec(s.spec, limits);
            check(specFromJson(specToJson(s.spec)).seed == s.spec.seed);
        }
    } catch (const std::invalid_argument& error) {
        check(error.what()[0] != '\0');  // an accepted design whose combination is out of range
    }
    const StimulusDesign again = designFromJson(designToJson(design), "again.json", limits);
    check(again.baseJson == design.baseJson && again.repetitions == design.repetitions &&
          again.factors.size() == design.factors.size());
    for (std::size_t f = 0; f < design.factors.size(); ++f)
        check(again.factors[f].levels == design.factors[f].levels && again.factors[f].name == design.factors[f].name &&
              again.factors[f].parameter == design.factors[f].parameter);
    if (design.fromManifest) {
        try {
            const ManifestPromise promise = manifestPromiseFromJson(text, "fuzz.json", limits);
            check(static_cast<long long>(promise.csvSha256.size()) == designCount(design, limits));
        } catch (const InputError& error) {
            check(!error.diagnostic().message.empty());
        }
    }
    return 0;
}
