// Trial labels (actor, style, take) under the user's control: from the file names by a rule the
// user chooses, or from a label file. The CLI (--labels) and the page (binding parseLabels) use
// these same rules.
//
// A rule is one string:
//   ""                  the default guess (labelFromFileName in dataset.hpp): Bandai's
//                       dataset-1_walk_<style>_<take>, <actor>_<style>_<take>, <style>_<take>, <style>
//   "style_actor_take"  the base name's parts separated by '_': the last is the take, the one
//                       before it the actor, all before that the style (neutral_01_000: neutral, 01, 000)
//   "actor_style_take"  the first part is the actor, the last the take, all between the style
//   "folder"            the style is the folder the file is in (sad/a01_2.bvh: sad); the base name's
//                       last '_' part is the take and anything before it the actor
//   a template          literal text with {style}, {actor}, {take} and * (anything):
//                       "{actor}-{style}-T{take}", "walk_{style}_*"; it must match the whole base name
//   a regular expression with named groups (?<style>...), optionally (?<actor>...), (?<take>...)
//                       (ECMAScript syntax): it must match the whole base name, or, when it contains
//                       '/', the end of the path from a folder boundary (folders written with '/')
// The base name is the file name without folders and extension.
//
// A label file (CSV with a header naming the columns file and style, optionally actor and take;
// or JSON: an array of {"file", "style", "actor", "take"} or an object {"<file>": {"style", ...}})
// gives each file its label. Its `file` names a file by its path or by its name.
#pragma once

#include "dataset.hpp"

#include <regex>
#include <string>
#include <vector>

namespace anechoic {

struct LabelRule {
    enum class Kind { Default, StyleActorTake, ActorStyleTake, Folder, Template, Regex };
    Kind kind = Kind::Default;
    std::string spec;                                   // as given
    std::regex regex;                                   // Regex: the expression with its named groups made plain
    int styleGroup = 0, actorGroup = 0, takeGroup = 0;  // Regex: group numbers, 0 = absent
    bool matchesPath = false;                           // Regex: contains '/'
};

// Throws std::invalid_argument naming what is wrong with the rule (an unknown template field,
// a regular expression that does not compile or has no style group, an unknown group name).
LabelRule parseLabelRule(const std::string& spec);

struct FileLabel {
    TrialLabel label;
    std::string error;  // why the file has no label (e.g. its name does not match the rule)
    bool ok() const { return error.empty(); }
};

// The label of one file by a parsed rule; never throws.
FileLabel applyLabelRule(const LabelRule& rule, const std::string& path);
// Every file by one rule (parsed once; a bad rule throws as parseLabelRule).
std::vector<FileLabel> labelFiles(const std::vector<std::string>& paths, const std::string& spec);

struct LabelTable {
    struct Row {
        std::string file;
        TrialLabel label;
        std::string where;  // "labels.csv line 4", "labels.json entry 3": for messages
    };
    std::string source;  // the label file's name
    std::vector<Row> rows;
};

// CSV or JSON (a text whose first non-blank character is '[' or '{'). Throws std::invalid_argument
// naming the file and line (or entry) of what is wrong: no file or style column, a row with a
// different number of fields, an empty file or style, the same file twice, JSON that does not parse.
LabelTable readLabelTable(const std::string& text, const std::string& sourceName);

// The label of every file from the table. A row naming none of the files throws (naming the row);
// a file no row names gets an error. A row's file matches a path equal to it, or one that ends
// in '/' + it, or whose base name (with or without extension) equals it; a row matching several
// files throws too (name it by more of its path).
std::vector<FileLabel> labelFilesFromTable(const std::vector<std::string>& paths, const LabelTable& table);

}  // namespace anechoic
