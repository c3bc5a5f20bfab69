// Embind: leave-one-actor-out validation (pipeline/validation.hpp). Conversion only.
//   validateAcrossActors({data, rows, cols}, dofs, groups: string[] (per sample: its actor, or take
//       or file), styles: string[] (per sample), neutralStyle, {groupBy: "actor" (the word used in
//       messages), minSources, maxSources, classifySources, positive, tolerance, fastIcaSeed,
//       ...separation options}, progress or null)
//     -> {by, done, reason, cancelled, groups, curves: [{method, n: Int32Array, inSampleVaf, heldOutVaf}],
//         chosen: {method, n, rule}, classification: {sources, classifier, styles,
//         confusion: number[][] ([true][predicted]), samples, accuracy, chance}}
//   progress({cell, cells}); returning false cancels. options.cells: every cell computed apart
//       (validationCell with the same arguments), joined instead of computed: the same result.
//   validationCells(X, dofs, groups, styles, options) -> {count, reason}: the cells to compute apart
//       (count 0 and the reason when the data cannot be validated).
//   validationCell(X, dofs, groups, styles, options, index) -> {index, values: Float64Array,
//       trainWeights, testWeights: {rows, cols, data} | null}: one cell (the page's worker pool).
// Rows of X are sample-major (sample s owns rows s * dofs .. s * dofs + dofs - 1), as analyse's dataset.
#include "convert.hpp"
#include "options_from_js.hpp"
#include "validation.hpp"

#include <emscripten/bind.h>

namespace anechoic::bindings {
namespace {

val validationToJs(const ActorValidation& v) {
    val out = val::object();
    out.set("by", v.groupBy);
    out.set("done", v.done);
    out.set("reason", v.reason);
    out.set("cancelled", v.cancelled);
    val actors = val::array();
    for (const std::string& a : v.actors) actors.call<void>("push", a);
    out.set("groups", actors);
    if (!v.done) return out;
    val curves = val::array();
    for (std::size_t m = 0; m < v.curves.methods.size(); ++m) {
        val curve = val::object();
        curve.set("method", std::string(baselineMethodName(v.curves.methods[m])));
        curve.set("n", copyToTypedArray(v.curves.sources));
        curve.set("inSampleVaf", copyToTypedArray(v.curves.inSampleVaf[m]));
        curve.set("heldOutVaf", copyToTypedArray(v.curves.heldOutVaf[m]));
        curves.call<void>("push", curve);
    }
    out.set("curves", curves);
    val chosen = val::object();
    chosen.set("method", std::string(baselineMethodName(v.curves.methods.back())));
    chosen.set("n", v.chosenSources);
    chosen.set("rule", v.chosenRule);
    out.set("chosen", chosen);
    const StyleConfusion& c = v.confusion;
    val classification = val::object(), styles = val::array(), confusion = val::array();
    for (const std::string& s : c.styles) styles.call<void>("push", s);
    for (Eigen::Index i = 0; i < c.counts.rows(); ++i) {
        val row = val::array();
        for (Eigen::Index j = 0; j < c.counts.cols(); ++j) row.call<void>("push", c.counts(i, j));
        confusion.call<void>("push", row);
    }
    classification.set("sources", c.sources);
    classification.set("classifier", c.classifier);
    classification.set("styles", styles);
    classification.set("confusion", confusion);
    classification.set("samples", c.samples);
    classification.set("accuracy", c.accuracy);
    classification.set("chance", c.chance);
    out.set("classification", classification);
    return out;
}

ActorValidationOptions validationOptionsFrom(const val& options, const val& progress) {
    ActorValidationOptions o;
    o.separation = separationOptionsFrom(options);
    if (has(options, "minSources")) o.minSources = options["minSources"].as<int>();
    if (has(options, "maxSources")) o.maxSources = options["maxSources"].as<int>();
    if (has(options, "classifySources")) o.classifySources = options["classifySources"].as<int>();
    if (has(options, "positive")) o.positive = options["positive"].as<bool>();
    if (has(options, "groupBy")) o.groupBy = options["groupBy"].as<std::string>();
    if (has(options, "tolerance")) o.tolerance = options["tolerance"].as<double>();
    if (has(options, "fastIcaSeed")) o.fastIcaSeed = static_cast<std::uint64_t>(options["fastIcaSeed"].as<double>());
    if (has(options, "cells")) {
        const val cells = options["cells"];
        const int count = cells["length"].as<int>();
        for (int i = 0; i < count; ++i) {
            const val c = cells[i];
            GroupValidationCell cell;
            cell.index = c["index"].as<int>();
            cell.values = toDoubles(c["values"]);
            if (has(c, "trainWeights")) cell.trainWeights = matrixArgument(c["trainWeights"]);
            if (has(c, "testWeights")) cell.testWeights = matrixArgument(c["testWeights"]);
            o.cells.push_back(std::move(cell));
        }
    }
    if (!progress.isUndefined() && !progress.isNull())
        o.progress = [&progress](const GroupValidationProgress& p) {
            val report = val::object();
            report.set("cell", p.cell);
            report.set("cells", p.cells);
            return !progress(report).isFalse();
        };
    return o;
}

val validateAcrossActorsJs(const val& X, int dofs, const val& actors, const val& styles, const std::string& neutral,
                           const val& options, const val& progress) {
    return guarded([&] {
        return validationToJs(validateAcrossActors(
            matrixArgument(X), dofs, emscripten::vecFromJSArray<std::string>(actors),
            emscripten::vecFromJSArray<std::string>(styles), neutral, validationOptionsFrom(options, progress)));
    });
}

val validationCellsJs(const val& X, int dofs, const val& actors, const val& styles, const val& options) {
    return guarded([&] {
        const ActorValidationCells cells = actorValidationCells(
            matrixArgument(X), dofs, emscripten::vecFromJSArray<std::string>(actors),
            emscripten::vecFromJSArray<std::string>(styles), validationOptionsFrom(options, val::null()));
        val out = val::object();
        out.set("count", cells.count);
        out.set("reason", cells.reason);
        return out;
    });
}

val validationCellJs(const val& X, int dofs, const val& actors, const val& styles, const val& options, int index) {
    return guarded([&] {
        const GroupValidationCell cell = actorValidationCell(
            matrixArgument(X), dofs, emscripten::vecFromJSArray<std::string>(actors),
            emscripten::vecFromJSArray<std::string>(styles), validationOptionsFrom(options, val::null()), index);
        val out = val::object();
        out.set("index", cell.index);
        out.set("values", copyToTypedArray(cell.values));
        out.set("trainWeights", cell.trainWeights.size() ? matrixToJs(cell.trainWeights) : val::null());
        out.set("testWeights", cell.testWeights.size() ? matrixToJs(cell.testWeights) : val::null());
        return out;
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(validation) {
    emscripten::function("validateAcrossActors", &validateAcrossActorsJs);
    emscripten::function("validationCells", &validationCellsJs);
    emscripten::function("validationCell", &validationCellJs);
}

}  // namespace anechoic::bindings
