#include "model_file.hpp"

#include "diagnostics.hpp"
#include "motion_json.hpp"
#include "separation_json.hpp"

#include <stdexcept>

namespace anechoic {

using json_read::FieldError;
using json_read::indexPath;
using nlohmann::json;

namespace {

// The largest harmonic count a model may hold (its tables are channels x (harmonics + 1)).
constexpr int kMaxHarmonics = 100000;

const json& at(const json& object, const char* name) { return json_read::field(object, name, ""); }

void expectLength(const std::string& where, Eigen::Index length, Eigen::Index want, const char* what) {
    if (length != want)
        throw FieldError(
            where, "has " + std::to_string(length) + " values, expected " + std::to_string(want) + " (" + what + ")");
}

void expectShape(const std::string& where, const Eigen::MatrixXcd& m, Eigen::Index rows, Eigen::Index cols,
                 const char* what) {
    if (m.rows() != rows || m.cols() != cols)
        throw FieldError(where, "is " + std::to_string(m.rows()) + " x " + std::to_string(m.cols()) +
                                    " complex values, expected " + std::to_string(rows) + " x " + std::to_string(cols) +
                                    " (" + what + ")");
}

}  // namespace

// ---- the parts of a model, each with its own to_json / from_json (found by nlohmann through ADL) ----

void to_json(json& j, const FootPoint& p) {
    j = {{"joint", p.joint}, {"endSite", p.endSite}, {"plantedHeight", p.plantedHeight}};
}

void from_json(const json& j, FootPoint& p) {
    p.joint = json_read::integer(at(j, "joint"), "joint", 0);
    p.endSite = json_read::integer(at(j, "endSite"), "endSite", -1);
    p.plantedHeight = json_read::number(at(j, "plantedHeight"), "plantedHeight");
}

void to_json(json& j, const GroundContact& g) {
    j = {{"available", g.available},
         {"verticalAxis", g.verticalAxis},
         {"legLength", g.legLength},
         {"keepDataStride", g.keepDataStride},
         {"feet", g.feet}};
}

void from_json(const json& j, GroundContact& g) {
    g.available = json_read::flag(at(j, "available"), "available");
    g.verticalAxis = json_read::integer(at(j, "verticalAxis"), "verticalAxis");
    g.legLength = json_read::number(at(j, "legLength"), "legLength");
    // Optional: files written before it keep the legs' stride.
    if (json_read::hasField(j, "keepDataStride"))
        g.keepDataStride = json_read::flag(j["keepDataStride"], "keepDataStride");
    const json& feet = at(j, "feet");
    if (!feet.is_array() || feet.size() != 2) throw FieldError("feet", "must hold two feet (left, right)");
    for (std::size_t side = 0; side < 2; ++side) {
        g.feet[side] = json_read::readArray<FootPoint>(feet[side], indexPath("feet", side));
    }
}

void to_json(json& j, const SynthesisDof& d) {
    j = {{"name", d.dof.name()},
         {"applied", d.applied},
         {"available", d.frames.available},
         {"parentJoint", d.frames.parentJoint},
         {"childJoint", d.frames.childJoint},
         {"parentLocal", json_read::matrixJson(d.frames.parentLocal)},
         {"childLocal", json_read::matrixJson(d.frames.childLocal)},
         {"side", d.frames.side}};
}

void from_json(const json& j, SynthesisDof& d) {
    const std::string name = json_read::text(at(j, "name"), "name");
    try {
        const std::vector<DegreeOfFreedom> parsed = parseDegreesOfFreedom(name);
        if (parsed.size() != 1) throw std::invalid_argument("not one DoF");
        d.dof = parsed[0];
    } catch (const std::invalid_argument&) {
        throw FieldError("name", "is an unknown degree of freedom '" + name + "'");
    }
    d.applied = json_read::flag(at(j, "applied"), "applied");
    d.frames.available = json_read::flag(at(j, "available"), "available");
    d.frames.parentJoint = json_read::integer(at(j, "parentJoint"), "parentJoint", -1);
    d.frames.childJoint = json_read::integer(at(j, "childJoint"), "childJoint", -1);
    d.frames.parentLocal = json_read::matrix(at(j, "parentLocal"), "parentLocal", 3, 3);
    d.frames.childLocal = json_read::matrix(at(j, "childLocal"), "childLocal", 3, 3);
    d.frames.side = json_read::number(at(j, "side"), "side");
}

void to_json(json& j, const StyleTables& t) {
    j = {{"delays", json_read::vectorJson(t.delays)},
         {"weights", json_read::vectorJson(t.weights)},
         {"dofMeans", json_read::vectorJson(t.dofMeans)},
         {"cycleSeconds", t.cycleSeconds},
         {"cyclesAveraged", t.cyclesAveraged},
         {"strideRange", t.strideRange},
         {"speedRange", t.speedRange},
         {"channelDisplacement", json_read::vectorJson(t.channelDisplacement)},
         {"channelCycles", json_read::complexRowsJson(t.channelCycles)},
         {"flexionCalibration", json_read::complexRowsJson(t.flexionCalibration)}};
}

void from_json(const json& j, StyleTables& t) {
    t.delays = json_read::vector(at(j, "delays"), "delays");
    t.dofMeans = json_read::vector(at(j, "dofMeans"), "dofMeans");
    t.cycleSeconds = json_read::number(at(j, "cycleSeconds"), "cycleSeconds");
    t.cyclesAveraged = json_read::integer(at(j, "cyclesAveraged"), "cyclesAveraged", 0);
    // Optional (files written before the styles' own weights: a_0 + C e_k stands for them).
    if (json_read::hasField(j, "weights")) t.weights = json_read::vector(j["weights"], "weights");
    t.channelDisplacement = json_read::vector(at(j, "channelDisplacement"), "channelDisplacement");
    // Optional (files written before the recorded cycles' spread).
    for (const auto& [key, range] : {std::pair{"strideRange", &t.strideRange}, std::pair{"speedRange", &t.speedRange}})
        if (json_read::hasField(j, key)) {
            const Eigen::VectorXd v = json_read::vector(j[key], key, 2);
            if (!(v[0] >= 0 && v[1] >= v[0]))
                throw json_read::FieldError(key, "must be [low, high] with 0 <= low <= high");
            *range = {{v[0], v[1]}};
        }
    const json& cycles = at(j, "channelCycles");
    t.channelCycles = json_read::complexRows(cycles, "channelCycles", cycles.is_array() ? cycles.size() : 0, -1);
    const json& calibration = at(j, "flexionCalibration");
    t.flexionCalibration =
        json_read::complexRows(calibration, "flexionCalibration", calibration.is_array() ? calibration.size() : 0, -1);
}

namespace {

// Every table of style `where` against the model's DoFs, sources, channels and harmonics.
void checkStyleTables(const StyleTables& t, const SynthesisModel& m, const std::string& where) {
    const Eigen::Index dofs = static_cast<Eigen::Index>(m.dofs.size()), features = dofs * m.sources.count();
    const Eigen::Index columns = m.harmonics + 1;
    expectLength(where + ".delays", t.delays.size(), features, "DoFs x sources");
    if (t.weights.size() > 0) expectLength(where + ".weights", t.weights.size(), features, "DoFs x sources");
    expectLength(where + ".dofMeans", t.dofMeans.size(), dofs, "one per DoF");
    expectLength(where + ".channelDisplacement", t.channelDisplacement.size(), m.channelCount(), "one per channel");
    expectShape(where + ".channelCycles", t.channelCycles, m.channelCount(), columns, "channels x harmonics + 1");
    expectShape(where + ".flexionCalibration", t.flexionCalibration, dofs, columns, "DoFs x harmonics + 1");
    if (!(t.cycleSeconds > 0)) throw FieldError(where + ".cycleSeconds", "must be positive");
}

void readSkeleton(const json& skeleton, SynthesisModel& m) {
    m.skeleton = skeletonFromJson(at(skeleton, "joints"), at(skeleton, "endSites"));
    m.referenceTrial = json_read::text(at(skeleton, "referenceTrial"), "referenceTrial");
    m.skeleton.frameTime = json_read::number(at(skeleton, "frameTime"), "frameTime");
    m.positionsReplaceOffsets = json_read::flag(at(skeleton, "positionsReplaceOffsets"), "positionsReplaceOffsets");
    // Optional (files written before ground contact): the root carries the body.
    const int joints = static_cast<int>(m.skeleton.joints.size());
    if (json_read::hasField(skeleton, "translationJoint"))
        m.translationJoint = json_read::integer(skeleton["translationJoint"], "translationJoint", 0, joints - 1);
    // 0: the reference trial's skeleton, else the number of trials averaged.
    if (json_read::hasField(skeleton, "skeletonTrials"))
        m.skeletonTrials = json_read::integer(skeleton["skeletonTrials"], "skeletonTrials", 0);
}

}  // namespace

void to_json(json& j, const FullBodySummary& f) {
    j = {{"sources", f.sources},     {"samples", f.samples}, {"dofs", f.dofs},
         {"vafPerDof", f.vafPerDof}, {"vaf", f.vaf},         {"gamma", f.gamma}};
}

void from_json(const json& j, FullBodySummary& f) {
    f.fitted = true;
    f.sources = json_read::integer(at(j, "sources"), "sources", 1);
    f.samples = json_read::integer(at(j, "samples"), "samples", 1);
    f.dofs = json_read::strings(at(j, "dofs"), "dofs");
    const Eigen::VectorXd vaf =
        json_read::vector(at(j, "vafPerDof"), "vafPerDof", static_cast<Eigen::Index>(f.dofs.size()));
    f.vafPerDof.assign(vaf.data(), vaf.data() + vaf.size());
    f.vaf = json_read::number(at(j, "vaf"), "vaf");
    f.gamma = json_read::number(at(j, "gamma"), "gamma");
}

void to_json(json& j, const SynthesisModel& m) {
    j = json::object();
    j["skeleton"] = {{"referenceTrial", m.referenceTrial},
                     {"frameTime", m.skeleton.frameTime},
                     {"positionsReplaceOffsets", m.positionsReplaceOffsets},
                     {"translationJoint", m.translationJoint},
                     {"skeletonTrials", m.skeletonTrials},
                     {"joints", m.skeleton.joints},
                     {"endSites", m.skeleton.endSites}};
    j["ground"] = m.ground;
    j["neutral"] = m.neutral;
    j["styles"] = m.styles;
    j["dofs"] = m.dofs;
    j["sources"] = m.sources;
    j["emotion"] = {{"neutralWeights", json_read::vectorJson(m.neutralWeights)},
                    {"styleEffects", json_read::matrixJson(m.styleEffects)}};
    json perStyle = json::array();
    for (int s = 0; s <= m.styleCount(); ++s) {
        json style = m.perStyle[s];
        style["style"] = s == 0 ? m.neutral : m.styles[s - 1];
        perStyle.push_back(style);
    }
    j["perStyle"] = perStyle;
    j["preprocessing"] = {
        {"samples", m.samples}, {"cycleSelection", m.cycleSelection}, {"harmonics", m.harmonics}, {"vaf", m.vaf}};
    if (m.fullBody.fitted) j["fullBody"] = m.fullBody;
    if (m.jointRange.rows() > 0) j["jointRange"] = json_read::matrixJson(m.jointRange);
    j["notes"] = m.notes;
}

void from_json(const json& j, SynthesisModel& m) {
    m = SynthesisModel();
    const json& skeleton = at(j, "skeleton");
    try {
        readSkeleton(skeleton, m);
    } catch (const FieldError& error) {
        throw error.within("skeleton");
    }
    // Optional (files written before ground contact): no ground contact, constant speed.
    if (json_read::hasField(j, "ground")) m.ground = json_read::read<GroundContact>(j["ground"], "ground");
    m.neutral = json_read::text(at(j, "neutral"), "neutral");
    m.styles = json_read::strings(at(j, "styles"), "styles");
    m.dofs = json_read::readArray<SynthesisDof>(at(j, "dofs"), "dofs");
    m.sources = json_read::read<SourceSignals>(at(j, "sources"), "sources");
    const Eigen::Index features = static_cast<Eigen::Index>(m.dofs.size()) * m.sources.count();
    const json& emotion = at(j, "emotion");
    m.neutralWeights =
        json_read::vector(json_read::field(emotion, "neutralWeights", "emotion"), "emotion.neutralWeights", features);
    m.styleEffects = json_read::matrix(json_read::field(emotion, "styleEffects", "emotion"), "emotion.styleEffects",
                                       features, m.styleCount());
    const json& preprocessing = at(j, "preprocessing");
    const auto setting = [&](const char* name) -> const json& {
        return json_read::field(preprocessing, name, "preprocessing");
    };
    m.samples = json_read::integer(setting("samples"), "preprocessing.samples");
    m.cycleSelection = json_read::text(setting("cycleSelection"), "preprocessing.cycleSelection");
    m.harmonics = json_read::integer(setting("harmonics"), "preprocessing.harmonics", 1, kMaxHarmonics);
    m.vaf = json_read::number(setting("vaf"), "preprocessing.vaf");
    const json& perStyle = at(j, "perStyle");
    if (!perStyle.is_array() || static_cast<int>(perStyle.size()) != m.styleCount() + 1)
        throw FieldError("perStyle",
                         "must hold one entry per style, neutral first (" + std::to_string(m.styleCount() + 1) + ")");
    for (std::size_t s = 0; s < perStyle.size(); ++s) {
        const std::string where = indexPath("perStyle", s);
        const std::string style = json_read::text(json_read::field(perStyle[s], "style", where), where + ".style");
        if (style != (s == 0 ? m.neutral : m.styles[s - 1]))
            throw FieldError(where + ".style", "'" + style + "' is not in the order of styles");
        m.perStyle.push_back(json_read::read<StyleTables>(perStyle[s], where));
        checkStyleTables(m.perStyle.back(), m, where);
    }
    // The styles' own weights come for every style or for none (then a_0 + C e_k stands for them).
    for (std::size_t s = 0; s < m.perStyle.size(); ++s)
        if (m.perStyle[s].weights.size() == 0 && m.perStyle[(s + 1) % m.perStyle.size()].weights.size() > 0)
            throw FieldError(indexPath("perStyle", s), "has no field 'weights' (the other styles have theirs)");
    // Optional (files written before the full-body model, or without it): rotations follow the mean cycles.
    if (json_read::hasField(j, "fullBody")) m.fullBody = json_read::read<FullBodySummary>(j["fullBody"], "fullBody");
    // Optional (files written before it): the range check uses the styles' mean cycles.
    if (json_read::hasField(j, "jointRange")) {
        const Eigen::Index joints = static_cast<Eigen::Index>(m.skeleton.joints.size());
        m.jointRange = json_read::matrix(j["jointRange"], "jointRange", joints, 6);
        for (Eigen::Index r = 0; r < joints; ++r)
            if (!(m.jointRange.row(r).head(3).array() <= m.jointRange.row(r).tail(3).array()).all())
                throw FieldError(indexPath("jointRange", static_cast<std::size_t>(r)),
                                 "must be [lowest x, y, z, highest x, y, z] with each lowest <= its highest");
    }
    if (json_read::hasField(j, "notes")) m.notes = json_read::strings(j["notes"], "notes");
}

std::string synthesisModelToJson(const SynthesisModel& m) {
    json doc = m;
    doc["format"] = kModelFormat;
    doc["version"] = kModelVersion;
    return doc.dump(1);
}

SynthesisModel synthesisModelFromJson(const std::string& source, const std::string& fileName) {
    const json doc = json_read::parseDocument(source, fileName);
    const auto fail = [&](const std::string& message) {
        return InputError({Severity::Error, fileName, 0, 0, message});
    };
    const json* format = doc.is_object() && doc.contains("format") ? &doc["format"] : nullptr;
    if (!format || *format != kModelFormat)
        throw fail(std::string("not an Anechoic Lab model: the document's \"format\" must be \"") + kModelFormat +
                   "\"" + (format ? " (it is " + format->dump() + ")" : ""));
    if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<long long>() < 1)
        throw fail("model file: \"version\" must be a positive integer");
    const long long version = doc["version"].get<long long>();
    if (version > kModelVersion)
        throw fail("model file version " + std::to_string(version) +
                   " is newer than this version of Anechoic Lab reads (" + std::to_string(kModelVersion) +
                   "); update Anechoic Lab to load it");
    try {
        SynthesisModel m = doc.get<SynthesisModel>();
        // The synthesizer's own consistency checks (joint indices, channel layout) run here too.
        Synthesizer check(m);
        return m;
    } catch (const FieldError& error) {
        throw fail(std::string("model file: ") + error.what());
    } catch (const std::invalid_argument& error) {
        throw fail(error.what());
    } catch (const json::exception& error) {  // not expected: every read above is checked
        throw fail(std::string("model file: ") + error.what());
    }
}

}  // namespace anechoic
