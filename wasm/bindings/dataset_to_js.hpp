// The dataset's matrix and labels as plain JS values, shared by the gait and analysis bindings
// (each adds its own view of the trials).
#pragma once

#include "convert.hpp"
#include "dataset.hpp"

namespace anechoic::bindings {

// {X, rowMeans, rows: {sample, trial, cycle, dof}, dofs, sampleTrial, neutralStyle, samples, selection}
inline val datasetMatrixToJs(const Dataset& d) {
    val out = val::object();
    out.set("X", matrixToJs(d.X));
    out.set("rowMeans", copyToTypedArray(d.rowMeans.data(), static_cast<std::size_t>(d.rowMeans.size())));
    std::vector<int> sample, trial, cycle, dof;
    for (const RowLabel& r : d.rows) {
        sample.push_back(r.sample);
        trial.push_back(r.trial);
        cycle.push_back(r.cycle);
        dof.push_back(r.dof);
    }
    val rows = val::object();
    rows.set("sample", copyToTypedArray(sample));
    rows.set("trial", copyToTypedArray(trial));
    rows.set("cycle", copyToTypedArray(cycle));
    rows.set("dof", copyToTypedArray(dof));
    out.set("rows", rows);
    val dofs = val::array();
    for (const DegreeOfFreedom& f : d.dofs) dofs.call<void>("push", f.name());
    out.set("dofs", dofs);
    out.set("sampleTrial", copyToTypedArray(d.sampleTrial));
    out.set("neutralStyle", d.neutralStyle);
    out.set("samples", d.samples);
    out.set("selection", std::string(cycleSelectionName(d.selection)));
    return out;
}

}  // namespace anechoic::bindings
