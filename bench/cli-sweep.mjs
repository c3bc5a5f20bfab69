// The native CLI's whole analysis with the full Fig. 1 sweep (PCA, FastICA, anechoic, anechoic
// positive for n = 1..8) on the demo corpus written as BVH files (`anechoic demo`, 195 walks by
// default): `anechoic analyze DIR --sources 3 --positive --json --threads T` for T = 1 and 2,
// wall and CPU time of the process (CPU from getrusage of the child, so the machine's other load
// shows as wall > CPU / T). Issue #18's target: <= 60 s on 2 threads. One JSON line per T.
//   node bench/cli-sweep.mjs [actors]   (13 actors x 5 styles x 3 takes = 195 walks by default)
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';

const binary = fileURLToPath(new URL('../build/native/anechoic', import.meta.url));
if (!existsSync(binary)) {
  process.stderr.write('cli-sweep.mjs: skip, build/native/anechoic missing (npm run build:native)\n');
  process.exit(0);
}
const actors = Math.max(1, Number(process.argv[2] ?? 13));
const dir = mkdtempSync(join(tmpdir(), 'anechoic-bench-sweep-'));
// User + system time of waited-for children of this process, in seconds (Linux /proc).
function childrenCpu() {
  const stat = readFileSync('/proc/self/stat', 'utf8');
  const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
  return (Number(fields[13]) + Number(fields[14])) / 100; // cutime + cstime, clock ticks of 1/100 s
}
try {
  const made = spawnSync(binary, ['demo', '--out', dir, '--actors', String(actors)], { encoding: 'utf8' });
  if (made.status !== 0) throw new Error(`anechoic demo failed: ${made.stderr}`);
  for (const [threads, sweep] of [[2, 'warm'], [2, 'cold'], [1, 'warm']]) {
    const cpuBefore = childrenCpu();
    const started = performance.now();
    const cold = sweep === 'cold' ? ['--cold-sweep'] : [];
    const run = spawnSync(binary, ['analyze', dir, '--sources', '3', '--positive', '--json', '--quiet', '--threads', String(threads), ...cold],
      { encoding: 'utf8', maxBuffer: 1 << 28 });
    const seconds = (performance.now() - started) / 1000;
    if (run.status !== 0) throw new Error(`anechoic analyze --threads ${threads} exited ${run.status}: ${run.stderr.slice(-500)}`);
    const doc = JSON.parse(run.stdout);
    const cell = (method, n) => doc.vaf.find((r) => r.method === method && r.n === n)?.vaf ?? null;
    console.log(JSON.stringify({ bench: 'cli_sweep', build: 'native', files: doc.files.length, threads, sweep, seconds: +seconds.toFixed(2),
      cpu_seconds: +(childrenCpu() - cpuBefore).toFixed(2), cells: doc.vaf.length,
      vaf_pca_3: cell('pca', 3), vaf_anechoic_positive_3: cell('anechoic-positive', 3), vaf_anechoic_positive_8: cell('anechoic-positive', 8),
      load_average: +readFileSync('/proc/loadavg', 'utf8').split(' ')[0],
      note: 'anechoic analyze --sources 3 --positive --json: parse, analysis, emotion model and the 32-cell Fig. 1 sweep' }));
  }
} finally {
  rmSync(dir, { recursive: true, force: true });
}
