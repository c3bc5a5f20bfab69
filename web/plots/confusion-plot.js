// How distinguishable the styles are: each held-out actor's trials classified from their weights
// (leave-one-actor-out, validateAcrossActors), as a confusion matrix with the accuracy and the
// chance level.
import * as Plot from '@observablehq/plot';
import { showFigure, toCsv } from './figure.js';
import { plotStyle, legendStyle } from './plot-style.js';

const percent = (v) => `${(100 * v).toFixed(0)}%`;

/** classification: {sources, classifier, styles, confusion: [true][predicted], samples, accuracy, chance}. */
export function showConfusion(container, classification, { width, groups }) {
  const { styles, confusion, accuracy, chance, samples, classifier, sources } = classification;
  const rows = styles.flatMap((truth, i) => {
    const total = confusion[i].reduce((a, b) => a + b, 0);
    return styles.map((predicted, j) => ({ truth, predicted, count: confusion[i][j], share: total ? confusion[i][j] / total : 0 }));
  });
  return showFigure(container, {
    title: `Styles told apart on new actors: accuracy ${percent(accuracy)}, chance ${percent(chance)}`,
    help: `Each of the ${samples} trials classified from its weights (${sources} sources) with its actor left out: the sources learned ` +
      `without that actor (${groups} actors in turn), only its weights and delays fitted, the style by ${classifier}. ` +
      'Rows: the recorded style; columns: the style predicted; a cell: how many trials, coloured by the share of its row. ' +
      'Chance: always guessing the most frequent style.',
    fileStem: `style-confusion_n${sources}`,
    csv: () => toCsv(rows),
    render: () => Plot.plot({
      width, height: 90 + 34 * styles.length, marginLeft: 80, marginBottom: 70, style: plotStyle,
      x: { label: 'predicted', domain: styles, tickRotate: -30 }, y: { label: 'recorded', domain: styles },
      color: { scheme: 'Blues', domain: [0, 1], legend: true, label: 'share of the recorded style', style: legendStyle },
      marks: [
        Plot.cell(rows, { x: 'predicted', y: 'truth', fill: 'share', inset: 0.5 }),
        Plot.text(rows, { x: 'predicted', y: 'truth', text: (d) => String(d.count), fill: (d) => (d.share > 0.5 ? 'white' : 'black') }),
      ],
    }),
  });
}
