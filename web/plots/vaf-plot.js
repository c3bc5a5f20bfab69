// The paper's Fig. 1: explained variance against the number of sources for PCA, FastICA and the
// anechoic model with and without positivity. PCA and FastICA coincide by construction, so they
// are drawn so that both stay visible: FastICA dashed with larger hollow squares over PCA's solid
// line and small dots.
import * as Plot from '@observablehq/plot';
import { showFigure, toCsv, palette } from './figure.js';

export const vafMethods = ['PCA', 'FastICA', 'anechoic', 'anechoic, positive'];
const symbols = ['circle', 'square', 'triangle', 'diamond'];

export function showVaf(container, rows, { stem, width }) {
  const known = vafMethods.filter((m) => rows.some((r) => r.method === m));
  const methods = [...known, ...new Set(rows.map((r) => r.method).filter((m) => !known.includes(m)))];
  const line = (method, options) => Plot.line(rows.filter((r) => r.method === method), { x: 'sources', y: (d) => 100 * d.vaf, stroke: 'method', strokeWidth: 2, ...options });
  // PCA's line is wider than FastICA's dashes lying on it: its colour shows beside them and in their gaps.
  return showFigure(container, {
    title: 'Explained variance vs number of sources (Fig. 1)',
    help: 'Variance accounted for by each method with 1–8 sources, on the same data matrix. PCA and FastICA give the same VAF by construction: ' +
      'FastICA only rotates the subspace that PCA’s components span, and the least-squares fit within one subspace is the same. ' +
      'FastICA is drawn dashed with hollow squares so that PCA’s line and dots show beneath it.',
    fileStem: stem,
    csv: () => toCsv(rows),
    render: () => Plot.plot({
      width, height: 240, marginLeft: 45, style: { background: 'transparent' },
      x: { label: 'sources', ticks: 8 }, y: { label: 'VAF (%)', grid: true },
      color: { domain: methods, range: palette },
      symbol: { domain: methods, range: symbols, legend: true },
      marks: [
        // Drawn in this order: FastICA's dashed line and hollow squares lie over PCA's.
        ...methods.filter((m) => m !== 'FastICA').map((m) => line(m, m === 'PCA' ? { strokeWidth: 4 } : {})),
        line('FastICA', { strokeDasharray: '5 5', strokeWidth: 1.5 }),
        Plot.dot(rows.filter((r) => r.method !== 'FastICA'), { x: 'sources', y: (d) => 100 * d.vaf, stroke: 'method', symbol: 'method', r: 3, strokeWidth: 1.5 }),
        Plot.dot(rows.filter((r) => r.method === 'FastICA'), { x: 'sources', y: (d) => 100 * d.vaf, stroke: 'method', symbol: 'method', r: 5.5, strokeWidth: 1.5 }),
      ],
    }),
  });
}
