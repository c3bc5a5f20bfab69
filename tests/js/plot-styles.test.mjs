// How plots tell sources apart and size their text (web/plots/plot-style.js): the core allows up to
// 16 sources (limits().sources.max), so 16 sources drawn in one plot must each look different.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { sourceStyle, palette, plotStyle, legendStyle, widthFor } from '../../web/plots/plot-style.js';

test('16 sources: 16 different looks, by colour and then by dash and marker', () => {
  const looks = Array.from({ length: 16 }, (_, j) => sourceStyle(j));
  assert.equal(new Set(looks.map((l) => JSON.stringify(l))).size, 16);
  // The first 8 differ by colour alone (solid, circles); the next 8 reuse the colours, dashed with squares.
  assert.deepEqual(looks.slice(0, 8).map((l) => l.colour), palette);
  assert.ok(looks.slice(0, 8).every((l) => l.dash === null && l.symbol === 'circle'));
  assert.ok(looks.slice(8).every((l, j) => l.colour === palette[j] && l.dash && l.symbol === 'square'));
});

test('plot text is 14 px, and a plot is as wide as its cells need', () => {
  assert.equal(plotStyle.fontSize, '14px');
  assert.equal(legendStyle.fontSize, '14px');
  assert.equal(widthFor(360, 10, 60, 80), 680); // ten 60 px cells and the margins
  assert.equal(widthFor(900, 10, 60, 80), 900); // the column is wider: the plot fills it
});
