// The Emotions tab: the sparse matrix C as a signed heat map (styles x joints, the paper's
// Fig. 3), a gamma slider that walks the regularisation path, and the non-zero features in words.
import * as Plot from '@observablehq/plot';
import { showFigure, toCsv } from '../plots/figure.js';
import { plotWidth } from './analysis-panel.js';

/**
 * emotion: {gammas, selectedIndex, featuresByGamma: [{styles: [{style, dofs: [...]}], description}],
 *           nonZeroCounts, delaySummary, crossValidated, warnings: string[]}
 */
export function renderEmotions(container, emotion, { onGamma } = {}) {
  container.replaceChildren();
  const controls = document.createElement('div');
  controls.className = 'row';
  const label = document.createElement('label');
  label.htmlFor = 'gamma';
  const slider = document.createElement('input');
  slider.type = 'range';
  slider.id = 'gamma';
  slider.min = '0';
  slider.max = String(emotion.gammas.length - 1);
  slider.step = '1';
  // Slider runs from strong (left, sparse) to weak regularisation (right): index 0 is gammaMax.
  slider.value = String(emotion.selectedIndex);
  controls.append(label, slider);
  const heat = document.createElement('div');
  const words = document.createElement('ul');
  words.className = 'feature-words';
  const delays = document.createElement('p');
  delays.className = 'help';
  delays.textContent = `Delays: ${emotion.delaySummary}`;
  // Where the data cannot answer (one file, or one actor per style), above the features.
  const warnings = document.createElement('ul');
  warnings.className = 'emotion-warnings';
  warnings.replaceChildren(...(emotion.warnings ?? []).map((w) => Object.assign(document.createElement('li'), { textContent: `Warning: ${w}` })));
  container.append(controls, warnings, heat, words, delays);

  const show = (index) => {
    const features = emotion.featuresByGamma[index];
    const gamma = emotion.gammas[index];
    label.textContent = `Sparsity γ = ${gamma.toPrecision(3)}${index === emotion.selectedIndex ? (emotion.crossValidated ? ' (cross-validated)' : ' (chosen)') : ''} · ${emotion.nonZeroCounts[index]} non-zero`;
    const rows = features.styles.flatMap((s) => s.dofs.map((d) => ({
      style: s.style, joint: d.name, changePercent: d.zero ? 0 : d.changePercent, changeDegrees: d.zero ? 0 : d.changeDegrees, zero: d.zero,
    })));
    const limit = Math.max(5, ...rows.map((r) => Math.abs(r.changePercent)).filter(Number.isFinite));
    showFigure(heat, {
      title: 'Amplitude change relative to neutral (Fig. 3)',
      help: 'Orange: the style raises that joint’s amplitude; purple: lowers it; empty: not selected at this γ. γ selects the effects; their sizes are refitted without the penalty (relaxed lasso) and computed with each style’s own delays.',
      fileStem: `emotion-matrix_gamma-${gamma.toPrecision(3)}`,
      csv: () => toCsv(rows),
      render: () => Plot.plot({
        width: plotWidth() + 10, height: 90 + 26 * features.styles.length, marginLeft: 60, marginBottom: 90, fontSize: 10, style: { background: 'transparent' },
        x: { label: null, tickRotate: -45 }, y: { label: null },
        color: { type: 'diverging', scheme: 'PuOr', domain: [-limit, limit], legend: true, label: 'amplitude change (%)' },
        marks: [
          Plot.cell(rows.filter((r) => !r.zero), { x: 'joint', y: 'style', fill: 'changePercent', inset: 0.5 }),
          Plot.cell(rows.filter((r) => r.zero), { x: 'joint', y: 'style', stroke: '#30363e', inset: 1 }),
          Plot.text(rows.filter((r) => !r.zero), { x: 'joint', y: 'style', text: (d) => `${d.changePercent > 0 ? '+' : ''}${d.changePercent.toFixed(0)}`,
            fontSize: 8, fill: (d) => (Math.abs(d.changePercent) > 0.6 * limit ? 'white' : 'black') }),
        ],
      }),
    });
    words.replaceChildren(...features.description.map((line) => Object.assign(document.createElement('li'), { textContent: line })));
    onGamma?.(index);
  };
  slider.addEventListener('input', () => show(Number(slider.value)));
  show(emotion.selectedIndex);
}
