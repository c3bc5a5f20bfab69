#include "model_file.hpp"

#include "diagnostics.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <stdexcept>

namespace anechoic {
namespace {

using nlohmann::json;
using cd = std::complex<double>;

json vectorJson(const Eigen::VectorXd& v) { return json(std::vector<double>(v.data(), v.data() + v.size())); }
json matrixJson(const Eigen::MatrixXd& m) {  // row-major rows
    json rows = json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(vectorJson(m.row(r).transpose()));
    return rows;
}
// Rows of [re, im, re, im, ...].
json complexJson(const Eigen::MatrixXcd& m) {
    json rows = json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
        std::vector<double> row;
        for (Eigen::Index c = 0; c < m.cols(); ++c) row.insert(row.end(), {m(r, c).real(), m(r, c).imag()});
        rows.push_back(row);
    }
    return rows;
}
json mat3Json(const Eigen::Matrix3d& m) { return matrixJson(m); }

// Thrown while reading; turned into an InputError naming the file.
struct FieldError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const json& field(const json& object, const char* name, const std::string& where) {
    if (!object.is_object()) throw FieldError(where + " is not an object");
    const auto it = object.find(name);
    if (it == object.end()) throw FieldError(where + " has no field '" + name + "'");
    return *it;
}
double number(const json& v, const std::string& where) {
    if (!v.is_number()) throw FieldError(where + " is not a number");
    return v.get<double>();
}
int integer(const json& v, const std::string& where) {
    if (!v.is_number_integer()) throw FieldError(where + " is not an integer");
    return v.get<int>();
}
std::string text(const json& v, const std::string& where) {
    if (!v.is_string()) throw FieldError(where + " is not a string");
    return v.get<std::string>();
}
Eigen::VectorXd vectorFrom(const json& v, const std::string& where, Eigen::Index size = -1) {
    if (!v.is_array()) throw FieldError(where + " is not an array");
    if (size >= 0 && static_cast<Eigen::Index>(v.size()) != size)
        throw FieldError(where + " has " + std::to_string(v.size()) + " values, expected " + std::to_string(size));
    Eigen::VectorXd out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = number(v[i], where + "[" + std::to_string(i) + "]");
    return out;
}
Eigen::MatrixXd matrixFrom(const json& v, const std::string& where, Eigen::Index rows, Eigen::Index cols) {
    if (!v.is_array() || static_cast<Eigen::Index>(v.size()) != rows)
        throw FieldError(where + " must be an array of " + std::to_string(rows) + " rows");
    Eigen::MatrixXd out(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r)
        out.row(r) = vectorFrom(v[r], where + "[" + std::to_string(r) + "]", cols).transpose();
    return out;
}
Eigen::MatrixXcd complexFrom(const json& v, const std::string& where, Eigen::Index rows, Eigen::Index cols) {
    const Eigen::MatrixXd pairs = matrixFrom(v, where, rows, 2 * cols);
    Eigen::MatrixXcd out(rows, cols);
    for (Eigen::Index r = 0; r < rows; ++r)
        for (Eigen::Index c = 0; c < cols; ++c) out(r, c) = cd(pairs(r, 2 * c), pairs(r, 2 * c + 1));
    return out;
}
std::vector<std::string> stringsFrom(const json& v, const std::string& where) {
    if (!v.is_array()) throw FieldError(where + " is not an array");
    std::vector<std::string> out;
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back(text(v[i], where + "[" + std::to_string(i) + "]"));
    return out;
}

bool channelFromName(const std::string& name, ChannelType& type) {
    for (int t = 0; t < 6; ++t)
        if (name == channelName(static_cast<ChannelType>(t))) {
            type = static_cast<ChannelType>(t);
            return true;
        }
    return false;
}

// 1-based line and column of a byte offset.
void lineAndColumn(const std::string& text, std::size_t offset, int& line, int& column) {
    line = 1;
    column = 1;
    for (std::size_t i = 0; i < std::min(offset, text.size()); ++i) {
        if (text[i] == '\n') {
            ++line;
            column = 1;
        } else {
            ++column;
        }
    }
}

}  // namespace

std::string synthesisModelToJson(const SynthesisModel& m) {
    json doc;
    doc["format"] = kModelFormat;
    doc["version"] = kModelVersion;
    json joints = json::array();
    for (const Joint& j : m.skeleton.joints) {
        std::vector<std::string> channels;
        for (ChannelType c : j.channels) channels.push_back(channelName(c));
        joints.push_back(
            {{"name", j.name}, {"parent", j.parent}, {"offset", vectorJson(j.offset)}, {"channels", channels}});
    }
    json sites = json::array();
    for (const EndSite& s : m.skeleton.endSites)
        sites.push_back({{"parent", s.parent}, {"offset", vectorJson(s.offset)}});
    doc["skeleton"] = {{"referenceTrial", m.referenceTrial},
                       {"frameTime", m.skeleton.frameTime},
                       {"positionsReplaceOffsets", m.positionsReplaceOffsets},
                       {"translationJoint", m.translationJoint},
                       {"skeletonTrials", m.skeletonTrials},
                       {"joints", joints},
                       {"endSites", sites}};
    json feet = json::array();
    for (const std::vector<FootPoint>& foot : m.ground.feet) {
        json points = json::array();
        for (const FootPoint& p : foot)
            points.push_back({{"joint", p.joint}, {"endSite", p.endSite}, {"plantedHeight", p.plantedHeight}});
        feet.push_back(points);
    }
    doc["ground"] = {{"available", m.ground.available},
                     {"verticalAxis", m.ground.verticalAxis},
                     {"legLength", m.ground.legLength},
                     {"keepDataStride", m.ground.keepDataStride},
                     {"feet", feet}};
    doc["neutral"] = m.neutral;
    doc["styles"] = m.styles;
    json dofs = json::array();
    for (const SynthesisDof& d : m.dofs)
        dofs.push_back({{"name", d.dof.name()},
                        {"applied", d.applied},
                        {"available", d.frames.available},
                        {"parentJoint", d.frames.parentJoint},
                        {"childJoint", d.frames.childJoint},
                        {"parentLocal", mat3Json(d.frames.parentLocal)},
                        {"childLocal", mat3Json(d.frames.childLocal)},
                        {"side", d.frames.side}});
    doc["dofs"] = dofs;
    doc["sources"] = {{"period", m.sources.period},
                      {"bandLimit", m.sources.bandLimit()},
                      {"coefficients", complexJson(m.sources.coefficients)}};
    doc["emotion"] = {{"neutralWeights", vectorJson(m.neutralWeights)}, {"styleEffects", matrixJson(m.styleEffects)}};
    json perStyle = json::array();
    for (int s = 0; s <= m.styleCount(); ++s)
        perStyle.push_back({{"style", s == 0 ? m.neutral : m.styles[s - 1]},
                            {"delays", vectorJson(m.perStyle[s].delays)},
                            {"dofMeans", vectorJson(m.perStyle[s].dofMeans)},
                            {"cycleSeconds", m.perStyle[s].cycleSeconds},
                            {"cyclesAveraged", m.perStyle[s].cyclesAveraged},
                            {"channelDisplacement", vectorJson(m.perStyle[s].channelDisplacement)},
                            {"channelCycles", complexJson(m.perStyle[s].channelCycles)},
                            {"flexionCalibration", complexJson(m.perStyle[s].flexionCalibration)}});
    doc["perStyle"] = perStyle;
    doc["preprocessing"] = {
        {"samples", m.samples}, {"cycleSelection", m.cycleSelection}, {"harmonics", m.harmonics}, {"vaf", m.vaf}};
    doc["notes"] = m.notes;
    return doc.dump(1);
}

SynthesisModel synthesisModelFromJson(const std::string& source, const std::string& fileName) {
    json doc;
    try {
        doc = json::parse(source);
    } catch (const json::parse_error& error) {
        int line = 0, column = 0;
        lineAndColumn(source, error.byte > 0 ? error.byte - 1 : 0, line, column);
        throw InputError({Severity::Error, fileName, line, column, std::string("not valid JSON: ") + error.what()});
    }
    const auto fail = [&](const std::string& message) {
        return InputError({Severity::Error, fileName, 0, 0, message});
    };
    if (!doc.is_object() || !doc.contains("format") || doc["format"] != kModelFormat)
        throw fail(std::string("not an Anechoic Lab model: the document's \"format\" must be \"") + kModelFormat +
                   "\"" + (doc.is_object() && doc.contains("format") ? " (it is " + doc["format"].dump() + ")" : ""));
    if (!doc.contains("version") || !doc["version"].is_number_integer() || doc["version"].get<long long>() < 1)
        throw fail("model file: \"version\" must be a positive integer");
    const long long version = doc["version"].get<long long>();
    if (version > kModelVersion)
        throw fail("model file version " + std::to_string(version) +
                   " is newer than this version of Anechoic Lab reads (" + std::to_string(kModelVersion) +
                   "); update Anechoic Lab to load it");
    try {
        SynthesisModel m;
        const json& skeleton = field(doc, "skeleton", "the document");
        m.referenceTrial = text(field(skeleton, "referenceTrial", "skeleton"), "skeleton.referenceTrial");
        m.skeleton.frameTime = number(field(skeleton, "frameTime", "skeleton"), "skeleton.frameTime");
        const json& replace = field(skeleton, "positionsReplaceOffsets", "skeleton");
        if (!replace.is_boolean()) throw FieldError("skeleton.positionsReplaceOffsets is not true or false");
        m.positionsReplaceOffsets = replace.get<bool>();
        const json& joints = field(skeleton, "joints", "skeleton");
        if (!joints.is_array() || joints.empty()) throw FieldError("skeleton.joints must be a non-empty array");
        int channel = 0;
        for (std::size_t i = 0; i < joints.size(); ++i) {
            const std::string where = "skeleton.joints[" + std::to_string(i) + "]";
            Joint j;
            j.name = text(field(joints[i], "name", where), where + ".name");
            j.parent = integer(field(joints[i], "parent", where), where + ".parent");
            if (j.parent < -1 || j.parent >= static_cast<int>(i))
                throw FieldError(where + ".parent must be -1 or an earlier joint");
            j.offset = vectorFrom(field(joints[i], "offset", where), where + ".offset", 3);
            for (const std::string& name : stringsFrom(field(joints[i], "channels", where), where + ".channels")) {
                ChannelType type;
                if (!channelFromName(name, type)) throw FieldError(where + ".channels: unknown channel '" + name + "'");
                j.channels.push_back(type);
            }
            j.firstChannel = channel;
            channel += static_cast<int>(j.channels.size());
            m.skeleton.joints.push_back(j);
        }
        m.skeleton.channelCount = channel;
        const json& sites = field(skeleton, "endSites", "skeleton");
        if (!sites.is_array()) throw FieldError("skeleton.endSites is not an array");
        for (std::size_t i = 0; i < sites.size(); ++i) {
            const std::string where = "skeleton.endSites[" + std::to_string(i) + "]";
            EndSite s;
            s.parent = integer(field(sites[i], "parent", where), where + ".parent");
            if (s.parent < 0 || s.parent >= static_cast<int>(joints.size()))
                throw FieldError(where + ".parent is not a joint");
            s.offset = vectorFrom(field(sites[i], "offset", where), where + ".offset", 3);
            m.skeleton.endSites.push_back(s);
        }
        // Optional (files written before ground contact): the root carries the body, no ground contact.
        if (skeleton.contains("translationJoint"))
            m.translationJoint = integer(skeleton["translationJoint"], "skeleton.translationJoint");
        if (skeleton.contains("skeletonTrials"))
            m.skeletonTrials = integer(skeleton["skeletonTrials"], "skeleton.skeletonTrials");
        if (m.skeletonTrials < 0)
            throw FieldError("skeleton.skeletonTrials must be 0 (the reference trial's) or a trial count");
        if (doc.contains("ground")) {
            const json& ground = doc["ground"];
            const json& available = field(ground, "available", "ground");
            if (!available.is_boolean()) throw FieldError("ground.available is not true or false");
            m.ground.available = available.get<bool>();
            m.ground.verticalAxis = integer(field(ground, "verticalAxis", "ground"), "ground.verticalAxis");
            m.ground.legLength = number(field(ground, "legLength", "ground"), "ground.legLength");
            if (ground.contains("keepDataStride")) {
                if (!ground["keepDataStride"].is_boolean())
                    throw FieldError("ground.keepDataStride is not true or false");
                m.ground.keepDataStride = ground["keepDataStride"].get<bool>();
            }
            const json& feet = field(ground, "feet", "ground");
            if (!feet.is_array() || feet.size() != 2) throw FieldError("ground.feet must hold two feet (left, right)");
            for (std::size_t side = 0; side < 2; ++side) {
                if (!feet[side].is_array())
                    throw FieldError("ground.feet[" + std::to_string(side) + "] is not an array");
                for (std::size_t i = 0; i < feet[side].size(); ++i) {
                    const std::string where = "ground.feet[" + std::to_string(side) + "][" + std::to_string(i) + "]";
                    FootPoint p;
                    p.joint = integer(field(feet[side][i], "joint", where), where + ".joint");
                    p.endSite = integer(field(feet[side][i], "endSite", where), where + ".endSite");
                    p.plantedHeight = number(field(feet[side][i], "plantedHeight", where), where + ".plantedHeight");
                    m.ground.feet[side].push_back(p);
                }
            }
        }
        m.neutral = text(field(doc, "neutral", "the document"), "neutral");
        m.styles = stringsFrom(field(doc, "styles", "the document"), "styles");
        const json& dofs = field(doc, "dofs", "the document");
        if (!dofs.is_array()) throw FieldError("dofs is not an array");
        for (std::size_t i = 0; i < dofs.size(); ++i) {
            const std::string where = "dofs[" + std::to_string(i) + "]";
            SynthesisDof d;
            const std::string name = text(field(dofs[i], "name", where), where + ".name");
            try {
                const std::vector<DegreeOfFreedom> parsed = parseDegreesOfFreedom(name);
                if (parsed.size() != 1) throw std::invalid_argument("not one DoF");
                d.dof = parsed[0];
            } catch (const std::invalid_argument&) {
                throw FieldError(where + ".name: unknown degree of freedom '" + name + "'");
            }
            const json& applied = field(dofs[i], "applied", where);
            const json& available = field(dofs[i], "available", where);
            if (!applied.is_boolean() || !available.is_boolean())
                throw FieldError(where + ": applied and available must be true or false");
            d.applied = applied.get<bool>();
            d.frames.available = available.get<bool>();
            d.frames.parentJoint = integer(field(dofs[i], "parentJoint", where), where + ".parentJoint");
            d.frames.childJoint = integer(field(dofs[i], "childJoint", where), where + ".childJoint");
            d.frames.parentLocal = matrixFrom(field(dofs[i], "parentLocal", where), where + ".parentLocal", 3, 3);
            d.frames.childLocal = matrixFrom(field(dofs[i], "childLocal", where), where + ".childLocal", 3, 3);
            d.frames.side = number(field(dofs[i], "side", where), where + ".side");
            m.dofs.push_back(d);
        }
        const json& sources = field(doc, "sources", "the document");
        m.sources.period = integer(field(sources, "period", "sources"), "sources.period");
        const int bandLimit = integer(field(sources, "bandLimit", "sources"), "sources.bandLimit");
        const json& coefficients = field(sources, "coefficients", "sources");
        if (m.sources.period < 2 || bandLimit < 0 || 2 * bandLimit >= m.sources.period + 1 ||
            !coefficients.is_array() || coefficients.empty())
            throw FieldError("sources: period, bandLimit or coefficients out of range");
        m.sources.coefficients = complexFrom(coefficients, "sources.coefficients", coefficients.size(), bandLimit + 1);
        const Eigen::Index features = static_cast<Eigen::Index>(m.dofs.size()) * m.sources.count();
        const json& emotion = field(doc, "emotion", "the document");
        m.neutralWeights = vectorFrom(field(emotion, "neutralWeights", "emotion"), "emotion.neutralWeights", features);
        m.styleEffects =
            matrixFrom(field(emotion, "styleEffects", "emotion"), "emotion.styleEffects", features, m.styleCount());
        const json& preprocessing = field(doc, "preprocessing", "the document");
        m.samples = integer(field(preprocessing, "samples", "preprocessing"), "preprocessing.samples");
        m.cycleSelection =
            text(field(preprocessing, "cycleSelection", "preprocessing"), "preprocessing.cycleSelection");
        m.harmonics = integer(field(preprocessing, "harmonics", "preprocessing"), "preprocessing.harmonics");
        m.vaf = number(field(preprocessing, "vaf", "preprocessing"), "preprocessing.vaf");
        if (m.harmonics < 1 || m.harmonics > 100000) throw FieldError("preprocessing.harmonics out of range");
        const json& perStyle = field(doc, "perStyle", "the document");
        if (!perStyle.is_array() || static_cast<int>(perStyle.size()) != m.styleCount() + 1)
            throw FieldError("perStyle must hold one entry per style, neutral first (" +
                             std::to_string(m.styleCount() + 1) + ")");
        const Eigen::Index dofCount = static_cast<Eigen::Index>(m.dofs.size());
        for (std::size_t s = 0; s < perStyle.size(); ++s) {
            const std::string where = "perStyle[" + std::to_string(s) + "]";
            const json& p = perStyle[s];
            const std::string style = text(field(p, "style", where), where + ".style");
            if (style != (s == 0 ? m.neutral : m.styles[s - 1]))
                throw FieldError(where + ".style '" + style + "' is not in the order of styles");
            StyleTables t;
            t.delays = vectorFrom(field(p, "delays", where), where + ".delays", features);
            t.dofMeans = vectorFrom(field(p, "dofMeans", where), where + ".dofMeans", dofCount);
            t.cycleSeconds = number(field(p, "cycleSeconds", where), where + ".cycleSeconds");
            t.cyclesAveraged = integer(field(p, "cyclesAveraged", where), where + ".cyclesAveraged");
            t.channelDisplacement =
                vectorFrom(field(p, "channelDisplacement", where), where + ".channelDisplacement", m.channelCount());
            t.channelCycles = complexFrom(field(p, "channelCycles", where), where + ".channelCycles", m.channelCount(),
                                          m.harmonics + 1);
            t.flexionCalibration = complexFrom(field(p, "flexionCalibration", where), where + ".flexionCalibration",
                                               dofCount, m.harmonics + 1);
            m.perStyle.push_back(t);
        }
        if (doc.contains("notes")) m.notes = stringsFrom(doc["notes"], "notes");
        // The synthesizer's own consistency checks (joint indices, channel layout) run here too.
        Synthesizer check(m);
        return m;
    } catch (const FieldError& error) {
        throw fail(std::string("model file: ") + error.what());
    } catch (const std::invalid_argument& error) {
        throw fail(error.what());
    } catch (const json::exception& error) {
        throw fail(std::string("model file: ") + error.what());
    }
}

}  // namespace anechoic
