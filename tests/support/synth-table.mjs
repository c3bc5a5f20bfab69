// The table of issue #15: synthesises walks from a model file with the native CLI and measures
// each with walk-measure.mjs (three.js forward kinematics, independent of the C++ core).
//
//   node tests/support/synth-table.mjs MODEL.json [--all] [--cli build/native/anechoic] [-- SYNTH OPTIONS]
//
// Vectors: the issue's seven (neutral, angry 1, old 1, angry 0.5 + sad 0.5, proud 0.5 + old 0.5,
// sad 1.5, angry 2), or with --all every one-hot style, every 50/50 pair and each style at 1.5
// and 2. Walks: `synth --cycles 6 --fps 60 --json`. Prints a markdown table: the three.js measure,
// the issue's targets missed (slip, penetration, balance; joint range at weights within [0, 1]),
// the core's plausibility grade, its checks that are not green, and stride against the data's.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { measureWalk } from './walk-measure.mjs';

export const issueVectors = [
  [],
  [['angry', 1]],
  [['old', 1]],
  [['angry', 0.5], ['sad', 0.5]],
  [['proud', 0.5], ['old', 0.5]],
  [['sad', 1.5]],
  [['angry', 2]],
];

export function allVectors(styles) {
  const out = [[]];
  for (const s of styles) out.push([[s, 1]]);
  for (let i = 0; i < styles.length; ++i)
    for (let j = i + 1; j < styles.length; ++j) out.push([[styles[i], 0.5], [styles[j], 0.5]]);
  for (const s of styles) out.push([[s, 1.5]], [[s, 2]]);
  return out;
}

export const vectorName = (v) => (v.length ? v.map(([s, x]) => `${s} ${x}`).join(' + ') : 'neutral');

// Synthesises and measures one vector; `cli` is the native anechoic binary. The walk's
// plausibility report from the core (synth --json) comes along as `report`.
export function measureVector(cli, model, vector, dir, extra = []) {
  const out = join(dir, 'walk.bvh');
  const args = ['synth', model, '--cycles', '6', '--fps', '60', '--out', out, '--json', ...extra];
  for (const [s, x] of vector) args.push('--style', `${s}=${x}`);
  const doc = JSON.parse(execFileSync(cli, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'] }));
  return { ...measureWalk(readFileSync(out, 'utf8')), report: doc.plausibility };
}

// The issue's targets (item 5) on one measured vector: the failing ones in words, '' when all are met.
// Joint range counts only at weights within [0, 1] (extrapolation is allowed, and told), against
// the recorded range (model files without it: the styles' mean cycles, which span less).
export function missedTargets(m) {
  const missed = [];
  if (!(m.slipMedian <= 3)) missed.push('median');
  if (!(m.slip90 <= 30)) missed.push('90th');
  if (!(m.penetration <= 1)) missed.push('penetration');
  if (!(m.balance >= 0.8)) missed.push('balance');
  if (!m.report.extrapolating && m.report.outsideRange.some((x) => x.beyond > 0.1)) missed.push(m.report.rangeOf === 'recordings' ? 'range' : 'range (means)');
  return missed.join(', ');
}

const reportCells = (r) => {
  const notGreen = r.checks.filter((c) => c.grade !== 'green').map((c) => `${c.name} ${c.grade}`);
  return `${r.grade} | ${notGreen.join(', ')} | ${r.stride.toFixed(2)} / ${r.data.stride[0].toFixed(2)}`;
};

if (import.meta.url === `file://${process.argv[1]}`) {
  const args = process.argv.slice(2);
  const dash = args.indexOf('--');
  const extra = dash >= 0 ? args.splice(dash).slice(1) : [];
  const cliAt = args.indexOf('--cli');
  const cli = cliAt >= 0 ? args.splice(cliAt, 2)[1] : 'build/native/anechoic';
  const all = args.includes('--all');
  const model = args.find((a) => !a.startsWith('--'));
  if (!model) {
    console.error('usage: node tests/support/synth-table.mjs MODEL.json [--all] [--cli PATH] [-- SYNTH OPTIONS]');
    process.exit(2);
  }
  const styles = JSON.parse(readFileSync(model, 'utf8')).styles;
  const vectors = all ? allVectors(styles) : issueVectors;
  const dir = mkdtempSync(join(tmpdir(), 'synth-table-'));
  try {
    console.log('| style vector | slip median / 90th pct (cm/s) | balance | penetration (cm) | targets missed | report | not green | stride / data (m) |');
    console.log('|---|---|---|---|---|---|---|---|');
    let met = 0;
    for (const v of vectors) {
      const m = measureVector(cli, model, v, dir, extra);
      const missed = missedTargets(m);
      if (!missed) ++met;
      console.log(
        `| ${vectorName(v)} | ${m.slipMedian.toFixed(1)} / ${m.slip90.toFixed(0)} | ${m.balance.toFixed(2)} | ` +
          `${m.penetration.toFixed(1)} | ${missed || 'none'} | ${reportCells(m.report)} |`,
      );
    }
    console.log(`\n${met} of ${vectors.length} vectors meet every target.`);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}
