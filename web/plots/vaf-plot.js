// The paper's Fig. 1: explained variance against the number of sources for PCA, FastICA and the
// anechoic model with and without positivity. PCA and FastICA coincide by construction, so they
// are drawn so that both stay visible: FastICA dashed with larger hollow squares over PCA's solid
// line and small dots.
import * as Plot from '@observablehq/plot';
import { showFigure, toCsv } from './figure.js';
import { palette, plotStyle, legendStyle } from './plot-style.js';

export const vafMethods = ['PCA', 'FastICA', 'anechoic', 'anechoic, positive'];
const symbols = ['circle', 'square', 'triangle', 'diamond'];

/**
 * rows: [{method, sources, vaf}] fitted to all the data (in-sample). heldOut (optional): the same for
 * trials of actors left out of the fit (leave-one-actor-out), drawn dotted with filled markers;
 * chosen (optional): {sources, reason}, the n the held-out curve supports, marked on the plot.
 */
export function showVaf(container, rows, { stem, width, heldOut = [], chosen = null }) {
  const all = [...rows, ...heldOut];
  const known = vafMethods.filter((m) => all.some((r) => r.method === m));
  const methods = [...known, ...new Set(all.map((r) => r.method).filter((m) => !known.includes(m)))];
  const y = (d) => 100 * d.vaf;
  const marks = (list, { dash = null, fill = false } = {}) => {
    const of = (method) => list.filter((r) => r.method === method);
    const others = methods.filter((m) => m !== 'FastICA');
    const dot = (data, r) => Plot.dot(data, { x: 'sources', y, stroke: 'method', symbol: 'method', r, strokeWidth: 1.5, ...(fill ? { fill: 'method' } : {}) });
    return [
      // PCA's line is wider than FastICA's dashes lying on it: its colour shows beside them and in their gaps.
      ...others.map((m) => Plot.line(of(m), { x: 'sources', y, stroke: 'method', strokeWidth: m === 'PCA' ? 4 : 2, ...(dash ? { strokeDasharray: dash } : {}) })),
      Plot.line(of('FastICA'), { x: 'sources', y, stroke: 'method', strokeWidth: 1.5, strokeDasharray: dash ? '1 4' : '5 5' }),
      dot(list.filter((r) => r.method !== 'FastICA'), 3),
      dot(of('FastICA'), 5.5),
    ];
  };
  const help = `Variance accounted for by each method with 1–${Math.max(...rows.map((r) => r.sources))} sources, on the same data matrix. ` + 'PCA and FastICA give the same VAF by construction: ' +
    'FastICA only rotates the subspace that PCA’s components span, and the least-squares fit within one subspace is the same. ' +
    'FastICA is drawn dashed with hollow squares so that PCA’s line and dots show beneath it.' +
    (heldOut.length ? ' Dotted lines, filled markers: held out — the sources learned without one actor, only weights and delays fitted to that actor’s trials, every actor in turn.' : '') +
    (chosen ? ` The dashed rule: ${chosen.reason}.` : '');
  return showFigure(container, {
    title: 'Explained variance vs number of sources (Fig. 1)',
    help,
    fileStem: stem,
    csv: () => toCsv([...rows.map((r) => ({ ...r, fit: 'in-sample' })), ...heldOut.map((r) => ({ ...r, fit: 'held-out actor' }))]),
    render: () => Plot.plot({
      width, height: 260, marginLeft: 50, style: plotStyle,
      x: { label: 'sources', ticks: 8 }, y: { label: 'VAF (%)', grid: true },
      color: { domain: methods, range: palette },
      symbol: { domain: methods, range: symbols, legend: true, style: legendStyle },
      marks: [
        ...(chosen ? [Plot.ruleX([chosen.sources], { stroke: '#a7adb7', strokeDasharray: '3 3' }),
          Plot.text([chosen], { x: 'sources', frameAnchor: 'bottom', dy: -4, dx: 4, textAnchor: 'start', text: (d) => `n = ${d.sources} chosen`, fill: 'currentColor' })] : []),
        ...marks(rows),
        ...marks(heldOut, { dash: '2 3', fill: true }),
      ],
    }),
  });
}
