#include "labels.hpp"

#include "detail/text.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>

namespace anechoic {
namespace {

using detail::lower;
using detail::split;
using detail::trim;
std::string join(const std::vector<std::string>& parts, std::size_t from, std::size_t to) {
    std::string out;
    for (std::size_t i = from; i < to; ++i) out += (i > from ? "_" : "") + parts[i];
    return out;
}

bool allDigits(const std::string& s) {
    return !s.empty() &&
           std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
}

std::string slashes(std::string path) {
    std::replace(path.begin(), path.end(), '\\', '/');
    return path;
}

std::string fileNameOf(const std::string& path) {
    const std::string p = slashes(path);
    const std::size_t slash = p.find_last_of('/');
    return slash == std::string::npos ? p : p.substr(slash + 1);
}

std::string withoutExtension(const std::string& name) {
    const std::size_t dot = name.find_last_of('.');
    return dot != std::string::npos && dot > 0 ? name.substr(0, dot) : name;
}

std::string baseName(const std::string& path) { return withoutExtension(fileNameOf(path)); }

std::string parentFolder(const std::string& path) {
    const std::string p = slashes(path);
    const std::size_t slash = p.find_last_of('/');
    if (slash == std::string::npos || slash == 0) return "";
    const std::size_t before = p.find_last_of('/', slash - 1);
    return p.substr(before == std::string::npos ? 0 : before + 1,
                    slash - (before == std::string::npos ? 0 : before + 1));
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

// Matches `name` against a template of literal text, "{field}" captures and "*" wildcards.
bool matchTemplate(const std::string& pattern, std::size_t p, const std::string& name, std::size_t n,
                   TrialLabel& label) {
    if (p == pattern.size()) return n == name.size();
    if (pattern[p] == '*' || pattern[p] == '{') {
        std::string field;
        std::size_t next = p + 1;
        if (pattern[p] == '{') {
            const std::size_t close = pattern.find('}', p);
            if (close == std::string::npos)
                throw std::invalid_argument("label pattern \"" + pattern + "\": '{' without '}'");
            field = pattern.substr(p + 1, close - p - 1);
            next = close + 1;
        }
        for (std::size_t end = n + (field.empty() ? 0 : 1); end <= name.size(); ++end) {
            TrialLabel attempt = label;
            const std::string value = name.substr(n, end - n);
            if (field == "actor")
                attempt.actor = value;
            else if (field == "style" || field == "emotion")
                attempt.style = value;
            else if (field == "take")
                attempt.take = value;
            else if (!field.empty() && field != "*")
                throw std::invalid_argument("label pattern \"" + pattern + "\": unknown field {" + field +
                                            "} (use {actor}, {style}, {take} or *)");
            if (matchTemplate(pattern, next, name, end, attempt)) {
                label = attempt;
                return true;
            }
        }
        return false;
    }
    return n < name.size() && pattern[p] == name[n] && matchTemplate(pattern, p + 1, name, n + 1, label);
}

TrialLabel defaultLabel(const std::string& name) {
    const std::vector<std::string> tokens = split(name, '_');
    TrialLabel label;
    const std::size_t n = tokens.size();
    const bool bandai = n >= 4 && tokens[0].rfind("dataset-", 0) == 0;  // dataset-<n>_<content>_<style>_<take>
    if (bandai) {
        label.style = tokens[n - 2];
        label.take = tokens[n - 1];
    } else if (n >= 3) {
        label.take = tokens[n - 1];
        label.style = tokens[n - 2];
        label.actor = join(tokens, 0, n - 2);
    } else if (n == 2) {
        if (allDigits(tokens[1])) {
            label.style = tokens[0];
            label.take = tokens[1];
        } else {
            label.actor = tokens[0];
            label.style = tokens[1];
        }
    } else {
        label.style = name;
    }
    return label;
}

// std::regex (ECMAScript) has no named groups: (?<name>...) becomes (...) and its number is kept.
void compileRegex(LabelRule& rule) {
    const std::string& source = rule.spec;
    const auto fail = [&](const std::string& what) {
        throw std::invalid_argument("label regular expression " + quoted(source) + ": " + what);
    };
    std::string plain;
    std::map<std::string, int> groups;
    int group = 0;
    bool inClass = false;
    for (std::size_t i = 0; i < source.size(); ++i) {
        const char c = source[i];
        if (c == '\\') {
            if (source.compare(i, 3, "\\k<") == 0) fail("named back-references (\\k<...>) are not supported");
            plain += source.substr(i, 2);
            ++i;
            continue;
        }
        if (inClass) {
            inClass = c != ']';
        } else if (c == '[') {
            inClass = true;
        } else if (c == '(') {
            if (source.compare(i, 3, "(?<") == 0 && i + 3 < source.size() && source[i + 3] != '=' &&
                source[i + 3] != '!') {
                const std::size_t close = source.find('>', i + 3);
                if (close == std::string::npos) fail("group name without '>' at character " + std::to_string(i + 1));
                const std::string name = source.substr(i + 3, close - i - 3);
                ++group;
                if (name != "style" && name != "actor" && name != "take")
                    fail("unknown group (?<" + name + ">): name groups style, actor and take");
                if (!groups.emplace(name, group).second) fail("two groups named " + name);
                plain += '(';
                i = close;
                continue;
            }
            if (source.compare(i, 2, "(?") != 0) ++group;
        }
        plain += c;
    }
    if (!groups.count("style")) fail("no (?<style>...) group: the rule must say where the style is");
    try {
        rule.regex = std::regex(rule.matchesPath ? "(?:^|[\\s\\S]*/)(?:" + plain + ")" : plain, std::regex::ECMAScript);
    } catch (const std::regex_error& error) {
        fail(std::string("does not compile (") + error.what() + ")");
    }
    rule.styleGroup = groups["style"];
    rule.actorGroup = groups.count("actor") ? groups["actor"] : 0;
    rule.takeGroup = groups.count("take") ? groups["take"] : 0;
}

bool looksLikeRegex(const std::string& spec) {
    return spec.find("(?<") != std::string::npos || spec.find_first_of("()[]\\^$+|") != std::string::npos;
}

FileLabel fromParts(const LabelRule& rule, const std::string& path) {
    FileLabel out;
    const std::string name = baseName(path);
    const std::vector<std::string> parts = split(name, '_');
    const std::size_t n = parts.size();
    if (n < 3) {
        out.error = quoted(fileNameOf(path)) + " does not match the label rule " + rule.spec + ": its name has " +
                    std::to_string(n) + (n == 1 ? " part" : " parts") + " separated by '_', the rule needs 3";
        return out;
    }
    if (rule.kind == LabelRule::Kind::StyleActorTake)
        out.label = {parts[n - 2], join(parts, 0, n - 2), parts[n - 1]};
    else
        out.label = {parts[0], join(parts, 1, n - 1), parts[n - 1]};
    for (const std::string& part : parts)
        if (part.empty())
            out.error = quoted(fileNameOf(path)) + " does not match the label rule " + rule.spec +
                        ": an empty part between two '_'";
    return out;
}

FileLabel fromFolder(const std::string& path) {
    FileLabel out;
    out.label.style = parentFolder(path);
    if (out.label.style.empty() || out.label.style == "." || out.label.style == "..") {
        out.error = quoted(path) +
                    " is not in a folder: the folder rule takes the style from the name of the folder the file is in";
        return out;
    }
    const std::string name = baseName(path);
    const std::size_t underscore = name.find_last_of('_');
    out.label.take = underscore == std::string::npos ? name : name.substr(underscore + 1);
    out.label.actor = underscore == std::string::npos ? "" : name.substr(0, underscore);
    return out;
}

FileLabel fromRegex(const LabelRule& rule, const std::string& path) {
    FileLabel out;
    const std::string subject = rule.matchesPath ? slashes(path) : baseName(path);
    std::smatch m;
    if (!std::regex_match(subject, m, rule.regex)) {
        out.error = quoted(rule.matchesPath ? subject : fileNameOf(path)) +
                    " does not match the label regular expression " + quoted(rule.spec) +
                    (rule.matchesPath ? " (matched against the end of the path)"
                                      : " (matched against the whole name " + quoted(subject) + ")");
        return out;
    }
    out.label.style = m[rule.styleGroup].str();
    if (rule.actorGroup) out.label.actor = m[rule.actorGroup].str();
    if (rule.takeGroup) out.label.take = m[rule.takeGroup].str();
    if (out.label.style.empty())
        out.error = quoted(fileNameOf(path)) + ": the (?<style>) group of " + quoted(rule.spec) + " matched nothing";
    return out;
}

// CSV records with the line each starts on: quoted fields ("" inside quotes), CRLF, a BOM.
struct CsvRecord {
    std::vector<std::string> fields;
    int line = 0;
};
std::vector<CsvRecord> csvRecords(const std::string& text, char separator, const std::string& source) {
    std::vector<CsvRecord> out;
    CsvRecord record;
    std::string field;
    bool quoted = false, any = false;
    int line = 1;
    record.line = 1;
    std::size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    for (; i <= text.size(); ++i) {
        const char c = i < text.size() ? text[i] : '\n';
        if (quoted) {
            if (i == text.size())
                throw std::invalid_argument(source + " line " + std::to_string(record.line) +
                                            ": a quote is not closed");
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
                field += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                if (c == '\n') ++line;
                field += c;
            }
            continue;
        }
        if (c == '"') {
            quoted = any = true;
        } else if (c == separator) {
            record.fields.push_back(field);
            field.clear();
            any = true;
        } else if (c == '\n') {
            if (!field.empty() && field.back() == '\r') field.pop_back();
            record.fields.push_back(field);
            const bool blank =
                !any && record.fields.size() == 1 && record.fields[0].find_first_not_of(" \t") == std::string::npos;
            if (!blank) out.push_back(record);
            record = CsvRecord{};
            record.line = ++line;
            field.clear();
            any = false;
        } else {
            field += c;
            if (c != ' ' && c != '\t' && c != '\r') any = true;
        }
    }
    return out;
}

bool isFileColumn(const std::string& name) { return name == "file" || name == "name" || name == "path"; }

void checkRow(const LabelTable::Row& row) {
    if (row.file.empty()) throw std::invalid_argument(row.where + ": no file named");
    if (row.label.style.empty()) throw std::invalid_argument(row.where + ": no style for " + quoted(row.file));
}

LabelTable readCsvTable(const std::string& text, const std::string& source) {
    const std::string header = text.substr(0, text.find('\n'));
    char separator = ',';
    std::size_t most = std::count(header.begin(), header.end(), ',');
    for (char candidate : {';', '\t'})
        if (static_cast<std::size_t>(std::count(header.begin(), header.end(), candidate)) > most) {
            separator = candidate;
            most = std::count(header.begin(), header.end(), candidate);
        }
    const std::vector<CsvRecord> records = csvRecords(text, separator, source);
    if (records.empty())
        throw std::invalid_argument(source + ": empty (a header naming file and style, then one row per file)");
    int file = -1, style = -1, actor = -1, take = -1;
    const CsvRecord& head = records.front();
    for (std::size_t c = 0; c < head.fields.size(); ++c) {
        const std::string name = lower(trim(head.fields[c]));
        int* slot = isFileColumn(name)                     ? &file
                    : name == "style" || name == "emotion" ? &style
                    : name == "actor"                      ? &actor
                    : name == "take"                       ? &take
                                                           : nullptr;
        if (slot && *slot >= 0)
            throw std::invalid_argument(source + " line " + std::to_string(head.line) + ": two " + quoted(name) +
                                        " columns");
        if (slot) *slot = static_cast<int>(c);
    }
    if (file < 0 || style < 0)
        throw std::invalid_argument(source + " line " + std::to_string(head.line) + ": the header names no " +
                                    (file < 0 ? "file" : "style") +
                                    " column (it must name file and style, optionally actor and take)");
    LabelTable table;
    table.source = source;
    for (std::size_t r = 1; r < records.size(); ++r) {
        const CsvRecord& rec = records[r];
        LabelTable::Row row;
        row.where = source + " line " + std::to_string(rec.line);
        if (rec.fields.size() != head.fields.size())
            throw std::invalid_argument(row.where + ": " + std::to_string(rec.fields.size()) +
                                        " fields, the header has " + std::to_string(head.fields.size()));
        const auto at = [&](int c) { return c < 0 ? std::string() : trim(rec.fields[static_cast<std::size_t>(c)]); };
        row.file = at(file);
        row.label = {at(actor), at(style), at(take)};
        checkRow(row);
        table.rows.push_back(row);
    }
    return table;
}

std::string jsonText(const nlohmann::json& v, const std::string& where, const char* key) {
    if (v.is_string()) return trim(v.get<std::string>());
    if (v.is_number_integer()) return std::to_string(v.get<long long>());
    if (v.is_null()) return "";
    throw std::invalid_argument(where + ": \"" + key + "\" must be a string");
}

LabelTable::Row jsonRow(const nlohmann::json& entry, const std::string& where, const std::string* fileKey) {
    LabelTable::Row row;
    row.where = where;
    if (entry.is_string() && fileKey) {
        row.label.style = trim(entry.get<std::string>());
    } else if (entry.is_object()) {
        for (auto it = entry.begin(); it != entry.end(); ++it) {
            const std::string key = lower(it.key());
            if (isFileColumn(key) && !fileKey)
                row.file = jsonText(it.value(), where, "file");
            else if (key == "style" || key == "emotion")
                row.label.style = jsonText(it.value(), where, "style");
            else if (key == "actor")
                row.label.actor = jsonText(it.value(), where, "actor");
            else if (key == "take")
                row.label.take = jsonText(it.value(), where, "take");
            else
                throw std::invalid_argument(where + ": unknown key " + quoted(it.key()) +
                                            " (use file, style, actor, take)");
        }
    } else {
        throw std::invalid_argument(where + (fileKey
                                                 ? ": must be an object {\"style\", \"actor\", \"take\"} or a style"
                                                 : ": must be an object {\"file\", \"style\", \"actor\", \"take\"}"));
    }
    if (fileKey) row.file = *fileKey;
    checkRow(row);
    return row;
}

LabelTable readJsonTable(const std::string& text, const std::string& source) {
    nlohmann::json doc;
    try {
        doc = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& error) {
        throw std::invalid_argument(source + ": not valid JSON (" + error.what() + ")");
    }
    LabelTable table;
    table.source = source;
    if (doc.is_array()) {
        for (std::size_t i = 0; i < doc.size(); ++i)
            table.rows.push_back(jsonRow(doc[i], source + " entry " + std::to_string(i + 1), nullptr));
    } else {
        for (auto it = doc.begin(); it != doc.end(); ++it)
            table.rows.push_back(jsonRow(it.value(), source + " entry " + quoted(it.key()), &it.key()));
    }
    return table;
}

// How well a label file's `file` names a path: 3 the same path, 2 a path ending in /file,
// 1 the same file name or base name, 0 not this file.
int nameMatch(const std::string& path, const std::string& file) {
    const std::string p = slashes(path), f = slashes(file);
    if (p == f) return 3;
    if (p.size() > f.size() && p.compare(p.size() - f.size(), f.size(), f) == 0 && p[p.size() - f.size() - 1] == '/')
        return 2;
    if (fileNameOf(p) == f || baseName(p) == f) return 1;
    return 0;
}
}  // namespace

LabelRule parseLabelRule(const std::string& spec) {
    LabelRule rule;
    rule.spec = spec;
    if (spec.empty() || spec == "default") {
        rule.kind = LabelRule::Kind::Default;
    } else if (spec == "style_actor_take") {
        rule.kind = LabelRule::Kind::StyleActorTake;
    } else if (spec == "actor_style_take") {
        rule.kind = LabelRule::Kind::ActorStyleTake;
    } else if (spec == "folder") {
        rule.kind = LabelRule::Kind::Folder;
    } else if (looksLikeRegex(spec)) {
        rule.kind = LabelRule::Kind::Regex;
        rule.matchesPath = spec.find('/') != std::string::npos;
        compileRegex(rule);
    } else {
        rule.kind = LabelRule::Kind::Template;
        for (std::size_t open = spec.find('{'); open != std::string::npos; open = spec.find('{', open + 1)) {
            const std::size_t close = spec.find('}', open);
            if (close == std::string::npos)
                throw std::invalid_argument("label pattern " + quoted(spec) + ": '{' without '}'");
            const std::string field = spec.substr(open + 1, close - open - 1);
            if (field != "style" && field != "emotion" && field != "actor" && field != "take" && field != "*")
                throw std::invalid_argument("label pattern " + quoted(spec) + ": unknown field {" + field +
                                            "} (use {actor}, {style}, {take} or *)");
        }
        if (spec.find("{style}") == std::string::npos && spec.find("{emotion}") == std::string::npos)
            throw std::invalid_argument("label pattern " + quoted(spec) +
                                        ": no {style} field (a template names {style}, optionally {actor}, {take}; "
                                        "or use style_actor_take, actor_style_take, folder, a regular expression "
                                        "with (?<style>...), or a label file)");
    }
    return rule;
}

FileLabel applyLabelRule(const LabelRule& rule, const std::string& path) {
    switch (rule.kind) {
        case LabelRule::Kind::Default:
            return {defaultLabel(baseName(path)), ""};
        case LabelRule::Kind::StyleActorTake:
        case LabelRule::Kind::ActorStyleTake:
            return fromParts(rule, path);
        case LabelRule::Kind::Folder:
            return fromFolder(path);
        case LabelRule::Kind::Regex:
            return fromRegex(rule, path);
        case LabelRule::Kind::Template:
            break;
    }
    FileLabel out;
    if (!matchTemplate(rule.spec, 0, baseName(path), 0, out.label))
        out.error = quoted(fileNameOf(path)) + " does not match the label pattern " + quoted(rule.spec) +
                    " (matched against the whole name " + quoted(baseName(path)) + ")";
    return out;
}

std::vector<FileLabel> labelFiles(const std::vector<std::string>& paths, const std::string& spec) {
    const LabelRule rule = parseLabelRule(spec);
    std::vector<FileLabel> out;
    out.reserve(paths.size());
    for (const std::string& path : paths) out.push_back(applyLabelRule(rule, path));
    return out;
}

TrialLabel labelFromFileName(const std::string& fileName, const std::string& pattern, bool* matched) {
    const LabelRule rule = parseLabelRule(pattern);
    FileLabel label = applyLabelRule(rule, fileName);
    if (matched) *matched = label.ok();
    return label.ok() ? label.label : defaultLabel(baseName(fileName));
}

LabelTable readLabelTable(const std::string& text, const std::string& sourceName) {
    const std::size_t first = text.find_first_not_of(" \t\r\n");
    const bool json = first != std::string::npos && (text[first] == '[' || text[first] == '{');
    LabelTable table = json ? readJsonTable(text, sourceName) : readCsvTable(text, sourceName);
    std::map<std::string, std::string> seen;
    for (const LabelTable::Row& row : table.rows) {
        const auto [it, added] = seen.emplace(slashes(row.file), row.where);
        if (!added)
            throw std::invalid_argument(row.where + ": " + quoted(row.file) + " again (first at " + it->second + ")");
    }
    return table;
}

std::vector<FileLabel> labelFilesFromTable(const std::vector<std::string>& paths, const LabelTable& table) {
    std::vector<FileLabel> out(paths.size());
    std::vector<const LabelTable::Row*> owner(paths.size(), nullptr);
    for (const LabelTable::Row& row : table.rows) {
        int best = 0;
        std::vector<std::size_t> matches;
        for (std::size_t i = 0; i < paths.size(); ++i) {
            const int m = nameMatch(paths[i], row.file);
            if (m > best) matches.clear(), best = m;
            if (m == best && m > 0) matches.push_back(i);
        }
        if (matches.empty())
            throw std::invalid_argument(row.where + ": " + quoted(row.file) + " is none of the " +
                                        std::to_string(paths.size()) + " files given");
        if (matches.size() > 1)
            throw std::invalid_argument(row.where + ": " + quoted(row.file) + " names " +
                                        std::to_string(matches.size()) + " files (" + quoted(paths[matches[0]]) + ", " +
                                        quoted(paths[matches[1]]) + "...): give more of its path");
        const std::size_t i = matches.front();
        if (owner[i])
            throw std::invalid_argument(row.where + ": " + quoted(paths[i]) + " is already labelled by " +
                                        owner[i]->where);
        owner[i] = &row;
        out[i].label = row.label;
    }
    for (std::size_t i = 0; i < paths.size(); ++i)
        if (!owner[i]) out[i].error = "no row of " + table.source + " names " + quoted(fileNameOf(paths[i]));
    return out;
}

}  // namespace anechoic
