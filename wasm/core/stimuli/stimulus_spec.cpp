#include "stimulus_spec.hpp"

#include "diagnostics.hpp"
#include "json_read.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>

namespace anechoic {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
    throw std::invalid_argument(where + ": " + what);
}

// The scalar readers are the core's (json_read); their FieldError ("base.fps is not a number")
// becomes this module's std::invalid_argument.
template <class Read>
auto checked(Read read) {
    try {
        return read();
    } catch (const json_read::FieldError& error) {
        throw std::invalid_argument(error.what());
    }
}
double number(const json& v, const std::string& where) {
    const double x = checked([&] { return json_read::number(v, where); });
    if (!std::isfinite(x)) fail(where, "must be finite");
    return x;
}
bool flag(const json& v, const std::string& where) {
    return checked([&] { return json_read::flag(v, where); });
}
int integer(const json& v, const std::string& where, long long low, long long high) {
    return checked([&] { return json_read::integer(v, where, low, high); });
}
std::string text(const json& v, const std::string& where) {
    return checked([&] { return json_read::text(v, where); });
}
template <typename E>
E choice(const json& v, const std::string& where, std::initializer_list<std::pair<const char*, E>> options) {
    const std::string name = text(v, where);
    std::string all;
    for (const auto& [key, value] : options) {
        if (name == key) return value;
        all += (all.empty() ? "" : ", ") + std::string(key);
    }
    fail(where, "'" + name + "' is not one of " + all);
}
std::string colour(const json& v, const std::string& where) {
    const std::string c = text(v, where);
    bool ok = c.size() == 7 && c[0] == '#';
    for (std::size_t i = 1; ok && i < c.size(); ++i) ok = std::isxdigit(static_cast<unsigned char>(c[i])) != 0;
    if (!ok) fail(where, "must be a colour #rrggbb, not '" + c + "'");
    return c;
}
SizeUnit sizeUnit(const json& v, const std::string& where) {
    return choice<SizeUnit>(v, where, {{"px", SizeUnit::Pixels}, {"deg", SizeUnit::Degrees}});
}
const char* sizeUnitName(SizeUnit u) { return u == SizeUnit::Pixels ? "px" : "deg"; }

void setParameter(StimulusSpec& s, const std::string& key, const json& v, const std::string& where) {
    const std::string at = where + "." + key;
    if (key == "style") {
        if (!v.is_object()) fail(at, "must be an object {style: value}");
        s.style.clear();
        for (auto it = v.begin(); it != v.end(); ++it) s.style[it.key()] = number(it.value(), at + "." + it.key());
    } else if (key.rfind("style.", 0) == 0 && key.size() > 6) {
        s.style[key.substr(6)] = number(v, at);
    } else if (key == "dotSet") {
        s.dotSet = choice<DotSet>(v, at,
                                  {{"johansson13", DotSet::Johansson13},
                                   {"troje15", DotSet::Troje15},
                                   {"all", DotSet::AllJoints},
                                   {"custom", DotSet::Custom}});
    } else if (key == "customDots") {
        if (!v.is_array()) fail(at, "must be an array of role names");
        s.customDots.clear();
        for (std::size_t i = 0; i < v.size(); ++i)
            s.customDots.push_back(text(v[i], at + "[" + std::to_string(i) + "]"));
    } else if (key == "azimuthDeg") {
        s.azimuthDeg = number(v, at);
    } else if (key == "elevationDeg") {
        s.elevationDeg = number(v, at);
    } else if (key == "facingDeg") {
        s.facingDeg = number(v, at);
    } else if (key == "projection") {
        s.projection = choice<Projection>(
            v, at, {{"orthographic", Projection::Orthographic}, {"perspective", Projection::Perspective}});
    } else if (key == "fieldOfViewDeg") {
        s.fieldOfViewDeg = number(v, at);
    } else if (key == "walkerHeight") {
        s.walkerHeight = number(v, at);
    } else if (key == "walkerHeightUnit") {
        s.walkerHeightUnit = sizeUnit(v, at);
    } else if (key == "dotSize") {
        s.dotSize = number(v, at);
    } else if (key == "dotSizeUnit") {
        s.dotSizeUnit = sizeUnit(v, at);
    } else if (key == "dotColour") {
        s.dotColour = colour(v, at);
    } else if (key == "backgroundColour") {
        s.backgroundColour = colour(v, at);
    } else if (key == "translating") {
        s.translating = flag(v, at);
    } else if (key == "startPhase") {
        s.startPhase = number(v, at);
    } else if (key == "duration") {
        s.duration = number(v, at);
    } else if (key == "durationUnit") {
        s.durationUnit = choice<DurationUnit>(v, at, {{"cycles", DurationUnit::Cycles}, {"s", DurationUnit::Seconds}});
    } else if (key == "speed") {
        s.speed = number(v, at);
    } else if (key == "fps") {
        s.fps = number(v, at);
    } else if (key == "width") {
        s.width = integer(v, at, 16, 1 << 20);
    } else if (key == "height") {
        s.height = integer(v, at, 16, 1 << 20);
    } else if (key == "viewingDistanceCm") {
        s.viewingDistanceCm = number(v, at);
    } else if (key == "pixelsPerCm") {
        s.pixelsPerCm = number(v, at);
    } else if (key == "inverted") {
        s.inverted = flag(v, at);
    } else if (key == "mirrored") {
        s.mirrored = flag(v, at);
    } else if (key == "spatialScramble") {
        s.spatialScramble = flag(v, at);
    } else if (key == "phaseScramble") {
        s.phaseScramble = flag(v, at);
    } else if (key == "lifetimeDots") {
        s.lifetimeDots = integer(v, at, 0, 1 << 20);
    } else if (key == "lifetimeFrames") {
        s.lifetimeFrames = integer(v, at, 0, 1 << 30);
    } else if (key == "noiseDots") {
        s.noiseDots = integer(v, at, 0, 1 << 20);
    } else if (key == "noiseRegion") {
        if (!v.is_array() || v.size() != 3) fail(at, "must be [lateral, vertical, depth]");
        for (int a = 0; a < 3; ++a) s.noiseRegion[a] = number(v[a], at + "[" + std::to_string(a) + "]");
    } else if (key == "noisePhase") {
        s.noisePhase = flag(v, at);
    } else if (key == "display") {
        s.display = choice<StimulusDisplay>(
            v, at, {{"dots", StimulusDisplay::Dots}, {"mannequin", StimulusDisplay::Mannequin}});
    } else if (key == "seed") {
        if (!v.is_number_integer() || v.get<long long>() < 0 || v.get<std::uint64_t>() >= (1ull << 53))
            fail(at, "must be an integer in 0..2^53-1");
        s.seed = v.get<std::uint64_t>();
    } else {
        fail(at, "is not a stimulus parameter (docs/stimuli.md lists them)");
    }
}

void applyObject(StimulusSpec& s, const json& object, const std::string& where) {
    if (!object.is_object()) fail(where, "must be an object of parameters");
    for (auto it = object.begin(); it != object.end(); ++it) setParameter(s, it.key(), it.value(), where);
}

json parseJson(const std::string& text, const std::string& where) {
    try {
        return json::parse(text);
    } catch (const json::exception& error) {
        fail(where, std::string("not valid JSON: ") + error.what());
    }
}

}  // namespace

const char* dotSetName(DotSet set) {
    switch (set) {
        case DotSet::Johansson13:
            return "johansson13";
        case DotSet::Troje15:
            return "troje15";
        case DotSet::AllJoints:
            return "all";
        case DotSet::Custom:
            return "custom";
    }
    return "?";
}

StimulusSpec specFromJson(const std::string& objectJson, const StimulusSpec& base, const std::string& where) {
    StimulusSpec s = base;
    applyObject(s, parseJson(objectJson, where), where);
    return s;
}

std::string specToJson(const StimulusSpec& s) {
    json style = json::object();
    for (const auto& [name, value] : s.style) style[name] = value;
    json j = {{"style", style},
              {"dotSet", dotSetName(s.dotSet)},
              {"customDots", s.customDots},
              {"azimuthDeg", s.azimuthDeg},
              {"elevationDeg", s.elevationDeg},
              {"facingDeg", s.facingDeg},
              {"projection", s.projection == Projection::Orthographic ? "orthographic" : "perspective"},
              {"fieldOfViewDeg", s.fieldOfViewDeg},
              {"walkerHeight", s.walkerHeight},
              {"walkerHeightUnit", sizeUnitName(s.walkerHeightUnit)},
              {"dotSize", s.dotSize},
              {"dotSizeUnit", sizeUnitName(s.dotSizeUnit)},
              {"dotColour", s.dotColour},
              {"backgroundColour", s.backgroundColour},
              {"translating", s.translating},
              {"startPhase", s.startPhase},
              {"duration", s.duration},
              {"durationUnit", s.durationUnit == DurationUnit::Cycles ? "cycles" : "s"},
              {"speed", s.speed},
              {"fps", s.fps},
              {"width", s.width},
              {"height", s.height},
              {"viewingDistanceCm", s.viewingDistanceCm},
              {"pixelsPerCm", s.pixelsPerCm},
              {"inverted", s.inverted},
              {"mirrored", s.mirrored},
              {"spatialScramble", s.spatialScramble},
              {"phaseScramble", s.phaseScramble},
              {"lifetimeDots", s.lifetimeDots},
              {"lifetimeFrames", s.lifetimeFrames},
              {"noiseDots", s.noiseDots},
              {"noiseRegion", s.noiseRegion},
              {"noisePhase", s.noisePhase},
              {"seed", s.seed},
              {"display", s.display == StimulusDisplay::Dots ? "dots" : "mannequin"}};
    return j.dump();
}

void validateSpec(const StimulusSpec& s, const StimulusLimits& limits) {
    auto require = [](bool ok, const char* name, const char* range) {
        if (!ok) fail(name, std::string("must be ") + range);
    };
    require(s.fps > 0 && s.fps <= 1000, "fps", "in (0, 1000]");
    require(s.duration > 0 && s.duration <= 3600, "duration", "in (0, 3600]");
    require(s.speed > 0 && s.speed <= 100, "speed", "in (0, 100]");
    require(s.startPhase >= 0 && s.startPhase < 1, "startPhase", "in [0, 1) cycles");
    require(s.elevationDeg >= -90 && s.elevationDeg <= 90, "elevationDeg", "in [-90, 90]");
    require(std::fabs(s.azimuthDeg) <= 1e6 && std::fabs(s.facingDeg) <= 1e6, "azimuthDeg/facingDeg", "within 1e6");
    require(s.fieldOfViewDeg > 0 && s.fieldOfViewDeg < 180, "fieldOfViewDeg", "in (0, 180)");
    require(s.walkerHeight > 0 && s.walkerHeight <= 1e5, "walkerHeight", "in (0, 1e5]");
    require(s.walkerHeightUnit == SizeUnit::Pixels || s.walkerHeight < 180, "walkerHeight", "below 180 deg");
    require(s.dotSize > 0 && s.dotSize <= 1e4, "dotSize", "in (0, 1e4]");
    require(s.width >= 16 && s.width <= limits.maxImageSide, "width", "in 16..maxImageSide px");
    require(s.height >= 16 && s.height <= limits.maxImageSide, "height", "in 16..maxImageSide px");
    require(s.viewingDistanceCm > 0 && s.viewingDistanceCm <= 1e5, "viewingDistanceCm", "in (0, 1e5]");
    require(s.pixelsPerCm > 0 && s.pixelsPerCm <= 1e4, "pixelsPerCm", "in (0, 1e4]");
    require(s.lifetimeDots == 0 || s.lifetimeFrames >= 1, "lifetimeFrames", "at least 1 with lifetimeDots");
    for (double r : s.noiseRegion) require(r > 0 && r <= 100, "noiseRegion", "factors in (0, 100]");
    require(s.noiseDots + s.lifetimeDots <= limits.maxDots, "noiseDots + lifetimeDots", "at most maxDots");
    require(s.dotSet != DotSet::Custom || !s.customDots.empty(), "customDots", "non-empty for dotSet custom");
    require(static_cast<int>(s.customDots.size()) <= limits.maxDots, "customDots", "at most maxDots");
    require(s.seed < (1ull << 53), "seed", "below 2^53 (with the repetition added)");
    if (s.display == StimulusDisplay::Mannequin &&
        (s.spatialScramble || s.phaseScramble || s.lifetimeDots > 0 || s.noiseDots > 0))
        fail("display",
             "the mannequin shows the walker's body: spatialScramble, phaseScramble, lifetimeDots and noiseDots "
             "are dot-only manipulations (switch them off, or show dots)");
}

StimulusDesign designFromJson(const std::string& source, const std::string& fileName, const StimulusLimits& limits) {
    auto refuse = [&](const std::string& message, int line = 0, int column = 0) {
        return InputError({Severity::Error, fileName, line, column, message});
    };
    if (source.size() > limits.maxDocumentBytes)
        throw refuse("the document has " + std::to_string(source.size()) + " bytes, more than the " +
                     std::to_string(limits.maxDocumentBytes) + " a design or manifest may have");
    json doc;
    try {
        doc = json::parse(source);
    } catch (const json::parse_error& error) {
        // byte is 1-based position of the error; report line and column.
        int line = 1, column = 1;
        for (std::size_t i = 0; i + 1 < error.byte && i < source.size(); ++i) {
            column = source[i] == '\n' ? 1 : column + 1;
            line += source[i] == '\n';
        }
        throw refuse(std::string("not valid JSON: ") + error.what(), line, column);
    } catch (const json::exception& error) {  // e.g. out_of_range: a number beyond double (found by fuzzing)
        throw refuse(std::string("not valid JSON: ") + error.what());
    }
    try {
        if (!doc.is_object() || !doc.contains("format") || !doc["format"].is_string())
            fail("format", "missing: not an Anechoic Lab stimulus design or manifest");
        const std::string format = doc["format"].get<std::string>();
        if (format != kDesignFormat && format != kManifestFormat)
            fail("format", "'" + format + "' is not " + kDesignFormat + " or " + kManifestFormat);
        const int version = integer(doc.value("version", json()), "version", 1, 1 << 30);
        if (version > kStimulusFormatVersion)
            fail("version", "the file is version " + std::to_string(version) +
                                ", made by a newer Anechoic Lab; this one reads version " +
                                std::to_string(kStimulusFormatVersion));
        const json& body = format == kManifestFormat ? doc.value("design", json()) : doc;
        if (!body.is_object()) fail("design", "missing or not an object");
        StimulusDesign design;
        design.fromManifest = format == kManifestFormat;
        const json base = body.value("base", json::object());
        (void)specFromJson(base.dump(), {}, "base");  // refuse a bad base before expanding
        design.baseJson = base.dump();
        design.repetitions = integer(body.value("repetitions", json(1)), "repetitions", 1, limits.maxStimuli);
        const std::string feet = text(body.value("feet", json(design.fromManifest ? "free" : "locked")), "feet");
        if (feet != "locked" && feet != "free") fail("feet", "'" + feet + "' is not locked or free");
        design.lockFeet = feet == "locked";
        const json factors = body.value("factors", json::array());
        if (!factors.is_array()) fail("factors", "must be an array");
        if (static_cast<int>(factors.size()) > limits.maxFactors)
            fail("factors", "more than " + std::to_string(limits.maxFactors) + " factors");
        for (std::size_t f = 0; f < factors.size(); ++f) {
            const std::string at = "factors[" + std::to_string(f) + "]";
            const json& factor = factors[f];
            if (!factor.is_object()) fail(at, "must be an object {name, levels}");
            DesignFactor out;
            out.name = text(factor.value("name", json()), at + ".name");
            if (factor.contains("parameter")) out.parameter = text(factor["parameter"], at + ".parameter");
            const json& levels = factor.value("levels", json());
            if (!levels.is_array() || levels.empty()) fail(at + ".levels", "must be a non-empty array");
            if (static_cast<int>(levels.size()) > limits.maxLevels)
                fail(at + ".levels", "more than " + std::to_string(limits.maxLevels) + " levels");
            for (std::size_t l = 0; l < levels.size(); ++l) {
                const std::string lat = at + ".levels[" + std::to_string(l) + "]";
                StimulusSpec probe;  // every level must be a valid setting on its own
                if (out.parameter.empty())
                    applyObject(probe, levels[l], lat);
                else
                    setParameter(probe, out.parameter, levels[l], lat);
                out.levels.push_back(levels[l].dump());
            }
            design.factors.push_back(std::move(out));
        }
        (void)designCount(design, limits);
        return design;
    } catch (const std::invalid_argument& error) {
        throw refuse(error.what());
    }
}

std::string designToJson(const StimulusDesign& design) {
    json factors = json::array();
    for (const DesignFactor& f : design.factors) {
        json levels = json::array();
        for (const std::string& l : f.levels) levels.push_back(json::parse(l));
        json factor = {{"name", f.name}, {"levels", levels}};
        if (!f.parameter.empty()) factor["parameter"] = f.parameter;
        factors.push_back(factor);
    }
    return json({{"format", kDesignFormat},
                 {"version", kStimulusFormatVersion},
                 {"base", json::parse(design.baseJson)},
                 {"factors", factors},
                 {"repetitions", design.repetitions},
                 {"feet", design.lockFeet ? "locked" : "free"}})
        .dump(2);
}

long long designCount(const StimulusDesign& design, const StimulusLimits& limits) {
    long long count = design.repetitions;
    for (const DesignFactor& f : design.factors) {
        count *= static_cast<long long>(f.levels.size());
        if (count > limits.maxStimuli)
            fail("design", "expands to more than " + std::to_string(limits.maxStimuli) + " stimuli");
    }
    return count;
}

std::vector<DesignedStimulus> expandDesign(const StimulusDesign& design, const StimulusLimits& limits) {
    const long long count = designCount(design, limits);
    const StimulusSpec base = specFromJson(design.baseJson, {}, "base");
    const int digits = static_cast<int>(std::to_string(count).size());
    std::vector<DesignedStimulus> out;
    std::vector<int> index(design.factors.size(), 0);
    for (long long n = 0; n < count; ++n) {
        // Mixed-radix counter: repetitions fastest, then the last factor, ...
        long long rest = n;
        DesignedStimulus s;
        s.repetition = static_cast<int>(rest % design.repetitions);
        rest /= design.repetitions;
        for (std::size_t f = design.factors.size(); f-- > 0;) {
            const long long size = static_cast<long long>(design.factors[f].levels.size());
            index[f] = static_cast<int>(rest % size);
            rest /= size;
        }
        s.levels = index;
        s.spec = base;
        for (std::size_t f = 0; f < design.factors.size(); ++f) {
            const DesignFactor& factor = design.factors[f];
            const json level = json::parse(factor.levels[index[f]]);
            const std::string at = "factors[" + std::to_string(f) + "]";
            if (factor.parameter.empty())
                applyObject(s.spec, level, at);
            else
                setParameter(s.spec, factor.parameter, level, at);
        }
        s.spec.seed += static_cast<std::uint64_t>(s.repetition);
        validateSpec(s.spec, limits);
        std::string number = std::to_string(n + 1);
        s.id = "s" + std::string(static_cast<std::size_t>(std::max(3, digits)) - number.size(), '0') + number;
        out.push_back(std::move(s));
    }
    return out;
}

ManifestPromise manifestPromiseFromJson(const std::string& text, const std::string& fileName,
                                        const StimulusLimits& limits) {
    const StimulusDesign design = designFromJson(text, fileName, limits);  // format, version, size, design
    auto refuse = [&](const std::string& message) { return InputError({Severity::Error, fileName, 0, 0, message}); };
    const json doc = json::parse(text);
    if (doc.value("format", std::string()) != kManifestFormat)
        throw refuse("not a manifest (format " + std::string(kManifestFormat) + ")");
    ManifestPromise promise;
    const json& app = doc.value("app", json::object());
    const json& model = doc.value("model", json::object());
    if (!app.is_object() || !model.is_object()) throw refuse("app and model must be objects");
    const json version = app.value("version", json());
    const json sha = model.value("sha256", json());
    if (!version.is_string() || !sha.is_string()) throw refuse("app.version and model.sha256 must be strings");
    promise.appVersion = version.get<std::string>();
    promise.modelSha256 = sha.get<std::string>();
    const json& stimuli = doc.value("stimuli", json());
    if (!stimuli.is_array()) throw refuse("stimuli must be an array");
    std::vector<DesignedStimulus> expected;
    try {
        expected = expandDesign(design, limits);
    } catch (const std::invalid_argument& error) {
        throw refuse(error.what());
    }
    if (stimuli.size() != expected.size())
        throw refuse("stimuli lists " + std::to_string(stimuli.size()) + " stimuli, its design makes " +
                     std::to_string(expected.size()));
    for (std::size_t i = 0; i < stimuli.size(); ++i) {
        const std::string at = "stimuli[" + std::to_string(i) + "]";
        const json& s = stimuli[i];
        if (!s.is_object()) throw refuse(at + " must be an object");
        const json id = s.value("id", json()), parameters = s.value("parameters", json());
        const json hashes = s.value("sha256", json::object());
        if (!id.is_string() || id.get<std::string>() != expected[i].id)
            throw refuse(at + ".id must be '" + expected[i].id + "'");
        // The listed parameters must be what the design gives (a hand-edited list would not regenerate).
        // Version 1 manifests list no `display`: their stimuli are dots.
        json listed = parameters;
        if (listed.is_object() && !listed.contains("display")) listed["display"] = "dots";
        if (!listed.is_object() || listed != json::parse(specToJson(expected[i].spec)))
            throw refuse(at + ".parameters differ from what the manifest's design gives for " + expected[i].id);
        if (!hashes.is_object() || !hashes.value("csv", json()).is_string())
            throw refuse(at + ".sha256.csv must be a string");
        promise.csvSha256.emplace_back(expected[i].id, hashes["csv"].get<std::string>());
    }
    return promise;
}

}  // namespace anechoic
