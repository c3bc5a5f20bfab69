// How plots look, said once: the colours, the text size and the width a plot needs. No DOM here.

/** Text in every plot and legend, on screen and in the exports: 14 px, the page's smallest text (plots are not scaled on screen). */
export const fontSize = 14;
export const plotStyle = { background: 'transparent', fontSize: `${fontSize}px` };
export const legendStyle = { fontSize: `${fontSize}px` };

/** Okabe–Ito colours, safe for colour-blind viewers. */
export const palette = ['#56b4e9', '#e69f00', '#009e73', '#f0e442', '#0072b2', '#d55e00', '#cc79a7', '#999999'];

/**
 * How source j (from 0) is drawn wherever sources share one plot: up to 16 told apart by colour
 * (the 8 Okabe–Ito colours), then by dash and marker (s1–s8 solid with circles, s9–s16 dashed
 * with squares).
 */
export function sourceStyle(j) {
  const second = Math.floor(j / palette.length) % 2 === 1;
  return { colour: palette[j % palette.length], dash: second ? '7 4' : null, symbol: second ? 'square' : 'circle' };
}

/** The width a plot needs: `columns` of at least `cell` px plus `margins`, or the column's width when that is more. */
export const widthFor = (available, columns, cell, margins) => Math.max(available, Math.ceil(columns * cell + margins));
