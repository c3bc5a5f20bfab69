// npm run bench: runs every benchmark once each, in one run, and writes bench/RESULTS.md
// (machine, date, commands, one table per benchmark, and the ratios that compare them).
// A benchmark is a native bench_* executable or a bench/*.mjs script; each prints JSON
// lines {"bench": name, ...}.
import { execFileSync, spawnSync } from 'node:child_process';
import { readdirSync, writeFileSync, readFileSync, existsSync } from 'node:fs';
import { cpus, totalmem, release } from 'node:os';
import { fileURLToPath } from 'node:url';
import { join } from 'node:path';
import { ratios } from './ratios.mjs';

const root = fileURLToPath(new URL('../', import.meta.url));
const only = process.argv.slice(2);

// Native bench_* executables, their wasm twins where built (build/wasm/bench_*.cjs: the same C++
// under Node), then the JS benchmarks. Records without a "build" field get the command's.
const wasmTwins = existsSync(join(root, 'build/wasm')) ? readdirSync(join(root, 'build/wasm')).filter((f) => /^bench_.*\.cjs$/.test(f)).sort() : [];
const commands = [
  ...readdirSync(join(root, 'bench')).filter((f) => /^bench_.*\.cpp$/.test(f)).sort()
    .map((f) => ({ name: f.replace(/\.cpp$/, ''), build: 'native', argv: [join(root, 'build/native', f.replace(/\.cpp$/, ''))] })),
  ...wasmTwins.map((f) => ({ name: `${f} (wasm)`, build: 'wasm', argv: [process.execPath, join(root, 'build/wasm', f)] })),
  ...readdirSync(join(root, 'bench')).filter((f) => f.endsWith('.mjs') && !['run.mjs', 'ratios.mjs'].includes(f)).sort()
    .map((f) => ({ name: f, argv: [process.execPath, join(root, 'bench', f)] })),
].filter((c) => !only.length || only.some((o) => c.name.includes(o)));

const records = [];
const log = [];
const runStarted = Date.now();
for (const command of commands) {
  const shown = command.argv.map((a) => a.replace(root, '')).join(' ').replace(process.execPath, 'node');
  process.stderr.write(`bench: ${shown}\n`);
  const started = Date.now();
  const run = spawnSync(command.argv[0], command.argv.slice(1), { cwd: root, encoding: 'utf8', maxBuffer: 1 << 26 });
  const seconds = (Date.now() - started) / 1000;
  const lines = (run.stdout ?? '').split('\n').filter((l) => l.trim().startsWith('{'));
  for (const line of lines) {
    try { records.push({ build: command.build, ...JSON.parse(line) }); } catch { log.push(`${shown}: unparsable line: ${line}`); }
  }
  const notes = (run.stderr ?? '').trim().split('\n').filter((l) => /skip|absent|note/i.test(l));
  log.push(`\`${shown}\` — exit ${run.status}, ${seconds.toFixed(1)} s, ${lines.length} result line(s)` +
    (notes.length ? `; ${notes.join('; ')}` : ''));
  // A failure's last lines, each cut short (a stack through minified Emscripten output is one huge line).
  if (run.status !== 0) process.stderr.write(`${(run.stderr ?? '').trim().split('\n').slice(-12).map((l) => l.slice(0, 300)).join('\n')}\n`);
}

const machine = [
  `CPU: ${cpus()[0]?.model ?? 'unknown'} (${cpus().length} logical cores)`,
  `Memory: ${(totalmem() / 2 ** 30).toFixed(1)} GiB`,
  `OS: ${existsSync('/etc/debian_version') ? `Debian ${readFileSync('/etc/debian_version', 'utf8').trim()}` : 'unknown'}, Linux ${release()}`,
  `Compilers: ${firstLine('g++', ['--version'])}; ${firstLine('emcc', ['--version'])}`,
  `Node.js ${process.version}`,
];

function firstLine(cmd, args) {
  try { return execFileSync(cmd, args, { encoding: 'utf8', env: { ...process.env, NODE_PATH: '/usr/share/nodejs' } }).split('\n')[0]; } catch { return `${cmd}: not found`; }
}

function table(rows) {
  const keys = [...new Set(rows.flatMap((r) => Object.keys(r)))].filter((k) => k !== 'bench');
  const cell = (v) => (typeof v === 'number' ? (Number.isInteger(v) ? String(v) : v.toPrecision(4)) : v === undefined ? '' : typeof v === 'object' ? JSON.stringify(v) : String(v));
  return [`| ${keys.join(' | ')} |`, `|${keys.map(() => '---').join('|')}|`, ...rows.map((r) => `| ${keys.map((k) => cell(r[k])).join(' | ')} |`)].join('\n');
}

const byBench = new Map();
for (const r of records) byBench.set(r.bench, [...(byBench.get(r.bench) ?? []), r]);

const out = [
  '# Benchmark results',
  '',
  `Written by \`npm run bench\` on ${new Date().toISOString()}. Times are medians of repeated runs inside each benchmark;`,
  'all figures below come from this one run, so ratios compare like with like.',
  '',
  '## Machine',
  '',
  ...machine.map((m) => `- ${m}`),
  '',
  `Total time of the benchmarks: ${((Date.now() - runStarted) / 1000).toFixed(0)} s (builds not included).`,
  '',
  'Fixed work, so that native and wasm do the same: the pipeline runs one start of 20 iterations (tolerance 0, one thread);',
  'separation scaling runs one start of 5 iterations per row count (time per iteration is what is compared), the paper-scale',
  'case two starts of 20. VAF = 1 - ||X - X^||^2 / ||X - row means||^2.',
  '',
  '## Ratios',
  '',
  ...ratios(byBench).map((line) => `- ${line}`),
  '',
  '## Commands',
  '',
  ...log.map((l) => `- ${l}`),
  '',
  ...[...byBench].flatMap(([name, rows]) => [`## ${name}`, '', table(rows), '']),
];
writeFileSync(join(root, 'bench/RESULTS.md'), `${out.join('\n')}\n`);
process.stderr.write(`bench: wrote bench/RESULTS.md (${records.length} results from ${commands.length} benchmarks)\n`);
