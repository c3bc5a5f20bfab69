// The separation and emotion results as plain JS values, one shape wherever they appear: from
// separate() and fitEmotionModel() on their own, and inside analyse()'s result.
#pragma once

#include "convert.hpp"
#include "emotion_model.hpp"
#include "separation.hpp"

#include <string>
#include <vector>

namespace anechoic::bindings {

inline val vectorToJs(const Eigen::VectorXd& v) {
    return copyToTypedArray(v.data(), static_cast<std::size_t>(v.size()));
}

inline val stringsToJs(const std::vector<std::string>& values) {
    val out = val::array();
    for (const std::string& v : values) out.call<void>("push", v);
    return out;
}

inline val boolsToJs(const std::vector<bool>& values) {
    val out = val::array();
    for (bool v : values) out.call<void>("push", v);
    return out;
}

// {period, bandLimit, coefficients, samples}: coefficients as in the model file and the CLI's JSON
// (to_json(SourceSignals), json_read::complexRowsJson): one array per source of re, im pairs,
// harmonics 0..bandLimit ([re0, im0, re1, im1, ...]).
inline val sourcesToJs(const SourceSignals& s) {
    val coefficients = val::array();
    for (Eigen::Index j = 0; j < s.coefficients.rows(); ++j) {
        val row = val::array();
        for (Eigen::Index k = 0; k < s.coefficients.cols(); ++k) {
            row.call<void>("push", s.coefficients(j, k).real());
            row.call<void>("push", s.coefficients(j, k).imag());
        }
        coefficients.call<void>("push", row);
    }
    val out = val::object();
    out.set("period", s.period);
    out.set("bandLimit", s.bandLimit());
    out.set("coefficients", coefficients);
    out.set("samples", matrixToJs(s.sample(s.period)));
    return out;
}

// A fit's iterations: [{iteration, cost, vaf, maxDelayChange, replacedSource}].
inline val historyToJs(const std::vector<IterationRecord>& records) {
    val history = val::array();
    for (const IterationRecord& h : records) {
        val item = val::object();
        item.set("iteration", h.iteration);
        item.set("cost", h.cost);
        item.set("vaf", h.vaf);
        item.set("maxDelayChange", h.maxDelayChange);
        item.set("replacedSource", h.replacedSource);
        history.call<void>("push", item);
    }
    return history;
}

inline val separationResultToJs(const SeparationResult& r) {
    val out = val::object();
    out.set("sources", sourcesToJs(r.sources));
    out.set("weights", matrixToJs(r.weights));
    out.set("delays", matrixToJs(r.delays));
    out.set("rowMeans", vectorToJs(r.rowMeans));
    out.set("reconstruction", matrixToJs(r.reconstruction));
    out.set("vaf", r.vaf);
    out.set("vafPerRow", vectorToJs(r.vafPerRow));
    out.set("cost", r.cost);
    out.set("history", historyToJs(r.history));
    out.set("stopReason", std::string(stopReasonName(r.stopReason)));
    out.set("restartUsed", r.restartUsed);
    out.set("restartCosts", copyToTypedArray(r.restartCosts));
    out.set("vafDefinition", std::string("1 - ||X - X^||^2 / ||X - row means||^2"));
    return out;
}

inline val emotionModelToJs(const EmotionModel& m) {
    val out = val::object();
    out.set("neutral", m.neutral);
    out.set("styles", stringsToJs(m.styles));
    out.set("actors", stringsToJs(m.actors));
    out.set("trialsPerStyle", copyToTypedArray(m.trialsPerStyle));
    out.set("dofs", m.dofs);
    out.set("sources", m.sources);
    out.set("gamma", m.gamma);
    out.set("neutralWeights", vectorToJs(m.neutralWeights));
    out.set("styleEffects", matrixToJs(m.styleEffects));
    out.set("actorOffsets", matrixToJs(m.actorOffsets));
    out.set("nonZeroCount", m.nonZeroCount());
    return out;
}

// The whole path over gamma: C and a_0 at every gamma (a style shrunk to 0 pools into a_0).
inline val emotionPathToJs(const EmotionPath& p) {
    val out = val::object(), effects = val::array(), neutralWeights = val::array();
    for (const Eigen::MatrixXd& C : p.styleEffects) effects.call<void>("push", matrixToJs(C));
    for (const Eigen::VectorXd& a0 : p.neutralWeights) neutralWeights.call<void>("push", vectorToJs(a0));
    out.set("gammaMax", p.gammaMax);
    out.set("gammas", copyToTypedArray(p.gammas));
    out.set("styleEffects", effects);
    out.set("neutralWeights", neutralWeights);
    out.set("nonZeroCounts", copyToTypedArray(p.nonZeroCounts));
    out.set("cvError", copyToTypedArray(p.cvError));
    out.set("cvStandardError", copyToTypedArray(p.cvStandardError));
    out.set("minimumIndex", p.minimumIndex);
    out.set("oneStandardErrorIndex", p.oneStandardErrorIndex);
    out.set("selectedIndex", p.selectedIndex);
    out.set("cvUnconvergedSolves", p.cvUnconvergedSolves);
    return out;
}

// [{style, dofs: [{dof, name, neutralAmplitude, styleAmplitude, changeDegrees, changePercent, sign,
//   zero, sourceEffects, sourceChangePercent, sourceZero}]}]
inline val emotionFeaturesToJs(const std::vector<StyleFeatures>& features, const std::vector<std::string>& dofNames) {
    val styles = val::array();
    for (const StyleFeatures& s : features) {
        val dofs = val::array();
        for (const DofEffect& e : s.dofs) {
            val d = val::object();
            d.set("dof", e.dof);
            d.set("name", dofNames[static_cast<std::size_t>(e.dof)]);
            d.set("neutralAmplitude", e.neutralAmplitude);
            d.set("styleAmplitude", e.styleAmplitude);
            d.set("changeDegrees", e.changeDegrees);
            d.set("changePercent", e.changePercent);
            d.set("measuredChangePercent", e.measuredChangePercent);
            d.set("sign", e.sign);
            d.set("zero", e.zero);
            d.set("sourceEffects", vectorToJs(e.sourceEffects));
            d.set("sourceChangePercent", vectorToJs(e.sourceChangePercent));
            d.set("sourceZero", boolsToJs(e.sourceZero));
            dofs.call<void>("push", d);
        }
        val style = val::object();
        style.set("style", s.style);
        style.set("dofs", dofs);
        style.set("warnings", stringsToJs(s.warnings));
        styles.call<void>("push", style);
    }
    return styles;
}

inline val styleDelaysToJs(const std::vector<StyleDelays>& styles) {
    val out = val::array();
    for (const StyleDelays& s : styles) {
        val js = val::object();
        js.set("style", s.style);
        js.set("trials", s.trials);
        js.set("mean", vectorToJs(s.mean));
        js.set("spread", vectorToJs(s.spread));
        out.call<void>("push", js);
    }
    return out;
}

}  // namespace anechoic::bindings
