// The paper's Fig. 2: the delays of every source per joint across trials. Delays are circular (a
// delay of 0.98 cycles is one of -0.02), so each joint's delays are drawn unwrapped around that
// joint's circular mean: a tight cluster never splits into two at the top and bottom of the axis,
// and the profile of the means over the joints can be read per source.
import * as Plot from '@observablehq/plot';
import { showFigure, toCsv } from './figure.js';
import { plotStyle, sourceStyle } from './plot-style.js';

/** x wrapped into [-0.5, 0.5) (cycles). */
export const wrapCycle = (x) => x - Math.floor(x + 0.5);

/** Circular mean of delays in cycles, in [-0.5, 0.5). */
export function circularMean(values) {
  let c = 0;
  let s = 0;
  for (const v of values) {
    c += Math.cos(2 * Math.PI * v);
    s += Math.sin(2 * Math.PI * v);
  }
  return { mean: wrapCycle(Math.atan2(s, c) / (2 * Math.PI)) };
}

// A weight this small (relative to the source's largest) leaves the delay undetermined.
const minimumWeightFraction = 0.05;

/**
 * rows of the plot: one per (trial row, source) whose weight determines its delay, with the delay
 * unwrapped around its joint's circular mean; means: one per (joint, source).
 */
export function delayRows(sep, dofs, rowDof, rowTrial) {
  const period = sep.sources.period;
  const sources = sep.delays.cols;
  const dots = [];
  const means = [];
  for (let j = 0; j < sources; ++j) {
    let largest = 0;
    for (let r = 0; r < sep.weights.rows; ++r) largest = Math.max(largest, Math.abs(sep.weights.data[r * sources + j]));
    const byDof = new Map();
    for (let r = 0; r < sep.delays.rows; ++r) {
      const weight = sep.weights.data[r * sources + j];
      if (!(Math.abs(weight) > minimumWeightFraction * largest)) continue;
      const entry = { dof: dofs[rowDof[r]], source: `s${j + 1}`, trial: rowTrial[r], raw: sep.delays.data[r * sources + j] / period, weight };
      if (!byDof.has(entry.dof)) byDof.set(entry.dof, []);
      byDof.get(entry.dof).push(entry);
    }
    // The joints' means unwrapped around the source's own mean, so the profile over the joints is one piece too.
    const { mean: overall } = circularMean([...byDof.values()].flat().map((e) => e.raw));
    for (const [dof, list] of byDof) {
      const { mean: circular } = circularMean(list.map((e) => e.raw));
      const mean = overall + wrapCycle(circular - overall);
      means.push({ dof, source: `s${j + 1}`, mean });
      for (const e of list) dots.push({ ...e, delay: mean + wrapCycle(e.raw - mean) });
    }
  }
  return { dots, means };
}

export function showDelays(holder, result, sep, dofs, stem, width) {
  const { dots, means } = delayRows(sep, dofs, result.rowDof, result.rowTrial);
  const sources = sep.delays.cols;
  const order = dofs.filter((d) => means.some((m) => m.dof === d));
  const low = Math.min(-0.5, ...dots.map((d) => d.delay));
  const high = Math.max(0.5, ...dots.map((d) => d.delay));
  const ticks = [];
  for (let t = Math.ceil(2 * low) / 2; t <= high; t += 0.5) ticks.push(t);
  return showFigure(holder, {
    title: 'Delays per joint and source (Fig. 2)',
    help: 'One dot per trial; delays in fractions of the gait cycle, which wrap around (+0.5 and −0.5 are the same delay): ' +
      'each joint’s dots are drawn around their circular mean (the white bar; dotted lines at ±0.5), so a consistent delay is a tight cluster and the bars over the joints ' +
      'are the source’s timing profile. Delays whose weight is under 5% of the source’s largest are left out (they are not determined).',
    fileStem: `delays_${stem}`,
    csv: () => toCsv(dots.map(({ dof, source, trial, raw, delay, weight }) => ({ dof, source, trial, delayCycles: raw, drawnAt: delay, weight }))),
    render: () => Plot.plot({
      width, height: 70 + 110 * sources, marginBottom: 100, marginLeft: 60, marginRight: 35, style: plotStyle,
      x: { label: null, tickRotate: -40, domain: order }, fy: { label: null },
      y: { label: 'delay (cycles)', grid: true, domain: [low, high], ticks },
      color: { domain: Array.from({ length: sources }, (_, j) => `s${j + 1}`), range: Array.from({ length: sources }, (_, j) => sourceStyle(j).colour) },
      marks: [
        Plot.ruleY([-0.5, 0.5], { stroke: '#a7adb7', strokeDasharray: '2 3' }),
        Plot.dot(dots, { x: 'dof', y: 'delay', fy: 'source', fill: 'source', r: 2, fillOpacity: 0.5 }),
        Plot.tickY(means, { x: 'dof', y: 'mean', fy: 'source', stroke: 'white', strokeWidth: 2 }),
      ],
    }),
  });
}
