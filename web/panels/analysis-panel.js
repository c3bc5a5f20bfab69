// The Analyse tab: settings, run with progress and cancel, and the results as plots.
import * as Plot from '@observablehq/plot';
import { showFigure, toCsv } from '../plots/figure.js';
import { plotStyle, legendStyle, sourceStyle, widthFor } from '../plots/plot-style.js';
import { parts } from './dom.js';
import { showDelays } from '../plots/delays-plot.js';
import { showVaf } from '../plots/vaf-plot.js';

/** The settings form inside `root` (the Analyse tab) as a settings object. */
export function readSettings(root) {
  const $ = parts(root);
  return {
    dofs: $('set-dofs').value,
    samples: Math.round(Number($('set-samples').value)),
    selection: $('set-cycles').value,
    sources: Math.round(Number($('set-sources').value)),
    positive: $('set-positive').checked,
    method: $('set-method').value,
    useLoopingClips: $('set-loops').checked,
  };
}

export function writeSettings(root, settings) {
  const $ = parts(root);
  if (!settings) return;
  $('set-dofs').value = settings.dofs;
  $('set-samples').value = String(settings.samples);
  $('set-cycles').value = settings.selection;
  $('set-sources').value = String(settings.sources);
  $('set-positive').checked = settings.positive;
  $('set-method').value = methods[settings.method] ? settings.method : 'anechoic'; // sessions saved before the setting
  $('set-loops').checked = Boolean(settings.useLoopingClips);
}

/** The core's ranges (the module's limits(), the same the CLI enforces) as the inputs' min and max. */
export function applyLimits(root, limits) {
  const $ = parts(root);
  for (const [id, range] of [['set-samples', limits.samples], ['set-sources', limits.sources]]) {
    $(id).min = String(range.min);
    $(id).max = String(range.max);
  }
}

/** Checks settings against the core's `limits` before any work: a message naming the bad field, or null. */
export function settingsProblem(s, limits) {
  const outside = (value, { min, max }) => !(Number.isInteger(value) && value >= min && value <= max);
  if (outside(s.samples, limits.samples)) return `Samples per cycle must be between ${limits.samples.min} and ${limits.samples.max}.`;
  if (outside(s.sources, limits.sources)) return `Sources must be between ${limits.sources.min} and ${limits.sources.max}.`;
  return null;
}

const percent = (v) => `${(100 * v).toFixed(2)}%`;

/** Plot width that fills the sidebar (it is wider on wide screens), at least the 320 px the plots were laid out for. */
export function plotWidth() {
  return Math.max(320, (document.querySelector('.sidebar')?.clientWidth ?? 0) - 40);
}

/** The decompositions the Analyse results can show; the value of the Method select names one. */
export const methods = {
  anechoic: { name: 'anechoic', file: 'anechoic' },
  pca: { name: 'PCA', file: 'pca' },
  fastica: { name: 'FastICA', file: 'fastica' },
};

/**
 * The results of one fit, shown for settings.method: the anechoic fit (sources, delays, weights) or a
 * synchronous decomposition of the same X (result.decompositions, no delays). keepSweep keeps the
 * Fig. 1 plot already shown (a method switch redraws the rest, it does not refit).
 */
export function renderAnalysis(container, result, settings, { keepSweep = false } = {}) {
  const sweep = keepSweep ? container.querySelector('#sweep-figure') : null;
  container.replaceChildren(...(sweep ? [sweep] : []));
  const block = () => container.appendChild(document.createElement('div'));
  const { separation: anechoic, dofs } = result;
  const method = methods[settings.method] ? settings.method : 'anechoic';
  const { name: methodName, file: methodFile } = methods[method];
  const synchronous = method === 'anechoic' ? null : result.decompositions?.[method];
  const stem = `${methodFile}_${settings.dofs.replace(/\s+/g, '-')}_n${settings.sources}` +
    `${method === 'anechoic' && settings.positive ? '_positive' : ''}`;
  const plural = `${settings.sources} source${settings.sources === 1 ? '' : 's'}`;

  const summary = document.createElement('p');
  summary.className = 'summary';
  const prefix = `${result.sampleCount} cycles × ${dofs.length} DoFs: `;
  container.append(summary);
  if (method !== 'anechoic' && !synchronous) {
    summary.textContent = `${prefix}${methodName}: this saved result predates the method choice; run the analysis again to see it.`;
    return;
  }
  if (!synchronous) {
    summary.textContent = `${prefix}anechoic ${percent(anechoic.vaf)} of the variance with ${plural}, PCA ${percent(result.pcaVaf)} ` +
      `(VAF = ${anechoic.vafDefinition}). Stopped: ${anechoic.stopReason} after ${anechoic.history.length} iterations.`;
  } else if (synchronous.error) {
    summary.textContent = `${prefix}${methodName} could not run on this data: ${synchronous.error}`;
  } else {
    summary.textContent = `${prefix}${methodName} ${percent(synchronous.vaf)} of the variance with ${plural}, anechoic ` +
      `${percent(anechoic.vaf)} (VAF = ${anechoic.vafDefinition}).` +
      `${method === 'fastica' ? ` FastICA ${synchronous.converged ? 'converged' : 'stopped unconverged'} after ${synchronous.iterations} iterations.` : ''}`;
  }
  if (synchronous?.error) return;
  const sep = synchronous ?? anechoic;
  const sourceSamples = synchronous ? synchronous.sources : anechoic.sources.samples;

  // Source signals over one cycle; up to 16 told apart by colour, dash and marker (sourceStyle).
  const sourceRows = [];
  const markerRows = [];
  const names = Array.from({ length: sourceSamples.rows }, (_, j) => `s${j + 1}`);
  const looks = names.map((_, j) => sourceStyle(j));
  const markerStep = Math.max(1, Math.round(sourceSamples.cols / 5));
  for (let j = 0; j < sourceSamples.rows; ++j) {
    // Five markers per line, shifted per source so that lines lying close keep their markers apart.
    const shift = Math.round(((j % 8) / 8) * markerStep);
    for (let t = 0; t < sourceSamples.cols; ++t) {
      const row = { source: names[j], phase: (100 * t) / sourceSamples.cols, value: sourceSamples.data[j * sourceSamples.cols + t] };
      sourceRows.push(row);
      if (t % markerStep === shift) markerRows.push(row);
    }
  }
  showFigure(block(), {
    title: `Source signals (${methodName})`,
    help: synchronous ? `The ${methodName} time courses, one gait cycle each (unit RMS), shared by every joint without delays.`
      : 'The shared primitives, one gait cycle each (unit RMS).',
    fileStem: `sources_${stem}`,
    csv: () => toCsv(sourceRows),
    render: () => Plot.plot({
      width: plotWidth(), height: 220, marginLeft: 45, style: plotStyle,
      x: { label: 'gait cycle (%)' }, y: { label: 'source', grid: true },
      color: { domain: names, range: looks.map((l) => l.colour) },
      symbol: { domain: names, range: looks.map((l) => l.symbol), legend: true, style: legendStyle },
      marks: [Plot.ruleY([0]),
        ...names.map((name, j) => Plot.line(sourceRows.filter((r) => r.source === name), { x: 'phase', y: 'value', stroke: 'source', strokeWidth: 2, strokeDasharray: looks[j].dash })),
        Plot.dot(markerRows, { x: 'phase', y: 'value', stroke: 'source', fill: 'source', symbol: 'source', r: 3.5 })],
    }),
  });

  // Delays of every source per DoF across trials (the paper's Fig. 2), as a fraction of the cycle.
  if (synchronous) {
    const note = block();
    note.id = 'delays-note';
    note.className = 'help';
    note.textContent = `No delays plot (Fig. 2): ${methodName} is a synchronous model, every source reaches every joint at the same time, so it has no delays.`;
  } else {
    showDelays(block(), result, anechoic, dofs, stem, plotWidth());
  }

  // Mean weights per DoF and source.
  const weightRows = [];
  const sums = new Map();
  for (let r = 0; r < sep.weights.rows; ++r) {
    for (let j = 0; j < sep.weights.cols; ++j) {
      const key = `${result.rowDof[r]}:${j}`;
      const entry = sums.get(key) ?? { dof: dofs[result.rowDof[r]], source: `s${j + 1}`, sum: 0, count: 0 };
      entry.sum += sep.weights.data[r * sep.weights.cols + j];
      entry.count++;
      sums.set(key, entry);
    }
  }
  for (const e of sums.values()) weightRows.push({ dof: e.dof, source: e.source, weight: e.sum / e.count });
  showFigure(block(), {
    title: `Mean weights (${methodName})`,
    help: 'How strongly each source drives each joint, averaged over trials (degrees per unit source).',
    fileStem: `weights_${stem}`,
    csv: () => toCsv(weightRows),
    render: () => Plot.plot({
      // A cell wide enough for "-12.3" at 14 px: many sources widen the plot (it scrolls sideways).
      width: widthFor(plotWidth(), sep.weights.cols, 46, 130), height: 70 + 24 * dofs.length, marginLeft: 120, style: plotStyle,
      x: { label: null }, y: { label: null }, color: { scheme: 'PuOr', legend: true, label: 'weight', type: 'diverging', style: legendStyle },
      marks: [Plot.cell(weightRows, { x: 'source', y: 'dof', fill: 'weight' }),
        Plot.text(weightRows, { x: 'source', y: 'dof', text: (d) => d.weight.toFixed(1), fill: 'black' })],
    }),
  });
}

const validationMethods = { pca: 'PCA', fastica: 'FastICA', anechoic: 'anechoic', 'anechoic-positive': 'anechoic, positive' };

/** Fig. 1: rows of the sweep; validation (optional, validateAcrossActors) adds the held-out curves and the chosen n. */
export function renderSweep(container, rows, settings, validation = null) {
  const done = validation?.done ? validation : null;
  const heldOut = (done?.curves ?? []).flatMap((c) => Array.from(c.n, (n, i) => ({ method: validationMethods[c.method] ?? c.method, sources: n, vaf: c.heldOutVaf[i] })))
    .filter((r) => Number.isFinite(r.vaf));
  const chosen = done?.chosen?.n > 0 ? { sources: done.chosen.n, reason: done.chosen.rule } : null;
  showVaf(container, rows, { stem: `vaf-vs-sources_${settings.dofs.replace(/\s+/g, '-')}`, width: plotWidth(), heldOut, chosen });
  if (validation && !validation.done) {
    container.append(Object.assign(document.createElement('p'), { className: 'help', id: 'validation-note', textContent: `No held-out curves: ${validation.reason}` }));
  }
}
