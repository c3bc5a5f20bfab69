// The comparisons quoted from one benchmark run: each rule reads the records of that run and
// states one comparison as a ratio (or says which side is missing, so a gap is visible).
const MEMORY_BUDGET_MB = 512;      // issue #9: the wasm heap stays under this for 20,000 rows
const BROWSER_LIMIT_VALUES = 2e6;  // kBrowserMatrixValueLimit in wasm/core/pipeline/analysis.hpp

const f = (v, digits = 2) => (Number.isFinite(v) ? v.toFixed(digits) : 'n/a');

export function ratios(byBench) {
  const lines = [];
  const rows = (name) => byBench.get(name) ?? [];
  const missing = (what) => lines.push(`${what}: not measured in this run`);

  // ---- BVH parsing ----
  const parse = rows('parse');
  const rate = (parser) => parse.find((r) => r.parser === parser)?.mb_per_s_median;
  const [native, wasm, wasmString, three] = ['native', 'wasm', 'wasm-string', 'threejs'].map(rate);
  if (native && wasm) lines.push(`BVH parsing: wasm (bytes) ${f(wasm, 1)} MB/s / native ${f(native, 1)} MB/s = ${f(wasm / native)}`);
  else missing('BVH parsing wasm / native');
  if (native && wasmString) lines.push(`BVH parsing: wasm (JS string) / native = ${f(wasmString / native)}`);
  if (wasm && three) lines.push(`BVH parsing: wasm / three.js BVHLoader ${f(three, 1)} MB/s = ${f(wasm / three)}× (same files, same process)`);
  else missing('BVH parsing wasm / three.js');
  if (native && three) lines.push(`BVH parsing: native / three.js BVHLoader = ${f(native / three)}×`);

  // ---- X from the Bandai walks ----
  const dataset = rows('dataset');
  const dn = dataset.find((r) => r.runtime === 'native');
  const dw = dataset.find((r) => r.runtime === 'wasm');
  if (dn && dw) lines.push(`Bandai walks to X (parse + build): wasm ${f(dw.parse_and_build_ms, 0)} ms / native ${f(dn.parse_and_build_ms, 0)} ms = ${f(dw.parse_and_build_ms / dn.parse_and_build_ms)}`);

  // ---- whole pipeline ----
  const pipeline = rows('pipeline');
  for (const corpus of [...new Set(pipeline.map((r) => r.corpus))]) {
    const n = pipeline.find((r) => r.corpus === corpus && r.build === 'native');
    const w = pipeline.find((r) => r.corpus === corpus && r.build === 'wasm');
    if (n && w) {
      lines.push(`Whole pipeline, ${corpus} (${n.rows} rows; parse → cycles → X → anechoic n = 3 positive, ${n.iterations} iterations → emotion model): ` +
        `wasm ${f(w.total_ms / 1000)} s / native ${f(n.total_ms / 1000)} s = ${f(w.total_ms / n.total_ms)}` +
        ` (separation alone ${f(w.separation_ms / n.separation_ms)}; same VAF: ${n.vaf} vs ${w.vaf})`);
    } else missing(`Whole pipeline ${corpus} wasm / native`);
  }
  if (!pipeline.some((r) => r.corpus === 'bandai-30')) lines.push('Whole pipeline on the Bandai walks: skipped (../shared/data absent)');

  // ---- separation ----
  const separation = rows('separation');
  const perIteration = (build, c, rowsCount, threads = 1) =>
    separation.find((r) => r.build === build && r.case === c && r.rows === rowsCount && r.threads === threads)?.secondsPerIteration;
  for (const rowsCount of [...new Set(separation.map((r) => r.rows))].sort((a, b) => a - b)) {
    const c = separation.find((r) => r.rows === rowsCount)?.case;
    const n = perIteration('native', c, rowsCount);
    const w = perIteration('wasm', c, rowsCount);
    if (n && w) lines.push(`Separation, ${rowsCount} rows x 100 (${c}): wasm ${f(w * 1000, 1)} ms / native ${f(n * 1000, 1)} ms per iteration = ${f(w / n)}`);
  }
  for (const build of ['native', 'wasm']) {
    const scaling = separation.filter((r) => r.build === build && r.case === 'scaling').sort((a, b) => a.rows - b.rows);
    if (scaling.length >= 2) {
      const small = scaling.find((r) => r.rows >= 1000) ?? scaling[0];
      const large = scaling.at(-1);
      const ratio = (large.secondsPerIteration / large.rows) / (small.secondsPerIteration / small.rows);
      lines.push(`Separation scaling (${build}): cost per row and iteration at ${large.rows} rows / at ${small.rows} rows = ${f(ratio)} ` +
        `(1 = linear in M; ${large.rows / small.rows}× the rows took ${f(large.secondsPerIteration / small.secondsPerIteration, 1)}× the time)`);
    }
  }
  const whole = (build, c) => separation.find((r) => r.build === build && r.case === c && r.threads === 1);
  // bench/sweep.mjs: Fig. 1 with the page's options, wasm and native on the same X, one thread each.
  const pageSweep = (build) => rows('sweep_refits').find((r) => r.options === 'page' && r.build === build);
  const [sweepWasm, sweepNative] = [pageSweep('wasm'), pageSweep('native')];
  if (sweepWasm && sweepNative) lines.push(`Fig. 1 sweep, the page's options (${sweepWasm.rows} rows, n = 1..8, four methods, 1 thread): ` +
    `wasm ${f(sweepWasm.cpu_seconds)} s / native ${f(sweepNative.cpu_seconds)} s CPU = ${f(sweepWasm.cpu_seconds / sweepNative.cpu_seconds)}`);
  else missing('Fig. 1 sweep wasm / native (bench/sweep.mjs)');
  const [fitNative, fitWasm, fitCold] = [whole('native', 'paper-scale'), whole('wasm', 'paper-scale'), whole('wasm', 'paper-scale-cold')];
  if (fitNative && fitWasm) lines.push(`Separation, paper-scale whole fit (1,950 rows, n = 3, positive, ${fitWasm.restarts} starts x ${fitWasm.iterationsPerRestart} iterations): ` +
    `wasm ${f(fitWasm.seconds)} s (target 1 s) / native ${f(fitNative.seconds)} s = ${f(fitWasm.seconds / fitNative.seconds)}` +
    (fitCold ? `; the first fit in a fresh wasm module (V8 still compiling) ${f(fitCold.seconds)} s` : ''));
  else missing('Separation paper-scale whole fit, wasm / native');
  const one = perIteration('native', 'paper-scale', 1950, 1);
  const two = perIteration('native', 'paper-scale', 1950, 2);
  if (one && two) lines.push(`Separation threads (native, 1,950 rows): 1 thread / 2 threads time per iteration = ${f(one / two)}× speed-up (results identical)`);

  // ---- memory ----
  const big = separation.filter((r) => r.build === 'wasm' && r.wasmHeapMB).sort((a, b) => b.rows - a.rows)[0];
  if (big) lines.push(`Memory: wasm heap after fitting ${big.rows} rows x 100 = ${f(big.wasmHeapMB, 0)} MB, ${f(big.wasmHeapMB / MEMORY_BUDGET_MB)} of the ${MEMORY_BUDGET_MB} MB budget` +
    `; analyse() refuses X above ${BROWSER_LIMIT_VALUES.toLocaleString('en')} values (20,000 rows of 100 samples) before the fit, stating the limit`);
  else missing('Memory: wasm heap at 20,000 rows');
  const nativeBig = separation.filter((r) => r.build === 'native' && r.peakRssMB).sort((a, b) => b.rows - a.rows)[0];
  if (big && nativeBig && nativeBig.rows === big.rows) lines.push(`Memory: wasm heap / native peak RSS at ${big.rows} rows = ${f(big.wasmHeapMB / nativeBig.peakRssMB)}`);

  // ---- synthesis and the emotion model ----
  const synthesis = rows('synthesis');
  const poseOf = (build) => synthesis.find((r) => r.what === 'one full-body pose' && (r.build ?? 'native') === build);
  const cycleOf = (build) => synthesis.find((r) => r.what === 'pointPositions, 60 frames per cycle' && (r.build ?? 'native') === build);
  const lockedOf = (build, what) => synthesis.find((r) => r.what === what && (r.build ?? 'native') === build);
  const [poseNative, poseWasm] = [poseOf('native'), poseOf('wasm')];
  if (poseNative && poseWasm) {
    lines.push(`Synthesis: one full-body pose, wasm ${f(poseWasm.microseconds, 2)} µs (target 50) / native ${f(poseNative.microseconds, 2)} µs (target 20) = ${f(poseWasm.microseconds / poseNative.microseconds)}`);
    const [cn, cw] = [cycleOf('native'), cycleOf('wasm')];
    if (cn && cw) lines.push(`Synthesis: viewer cycle per frame including forward kinematics, wasm ${f(cw.microsecondsPerFrame, 2)} µs / native ${f(cn.microsecondsPerFrame, 2)} µs = ${f(cw.microsecondsPerFrame / cn.microsecondsPerFrame)}`);
  } else missing('Synthesis pose cost, wasm / native');
  // Issue #15's budgets with the stance feet locked: a new slider vector <= 20 ms, a viewer frame <= 60 µs (wasm).
  const [bn, bw] = ['native', 'wasm'].map((b) => lockedOf(b, 'blend a new style vector, feet locked'));
  if (bn && bw) lines.push(`Synthesis, feet locked: blend a new slider vector, wasm ${f(bw.microseconds / 1000, 2)} ms (target 20) / native ${f(bn.microseconds / 1000, 2)} ms = ${f(bw.microseconds / bn.microseconds)}`);
  else missing('Synthesis blend with the feet locked, wasm / native');
  const [ln, lw] = ['native', 'wasm'].map((b) => lockedOf(b, 'pointPositions, 60 frames per cycle, feet locked'));
  const [pn, pw] = ['native', 'wasm'].map((b) => lockedOf(b, 'one full-body pose, feet locked'));
  // The blend is paid once per slider move (its own budget, above); a frame pays its pose and forward
  // kinematics: the cycle's time less the blend's, over its 60 frames (a difference of two medians).
  const beyondBlend = (cycle, blend) => (cycle.microseconds - blend.microseconds) / 60;
  if (ln && lw && pn && pw && bn && bw) lines.push(`Synthesis, feet locked: viewer frame beyond the slider move's blend (pose and forward kinematics: the 60-frame cycle less its blend, per frame) wasm ${f(beyondBlend(lw, bw), 2)} µs (target 60) / native ${f(beyondBlend(ln, bn), 2)} µs; with the cycle's blend shared by its 60 frames wasm ${f(lw.microsecondsPerFrame, 2)} µs / native ${f(ln.microsecondsPerFrame, 2)} µs = ${f(lw.microsecondsPerFrame / ln.microsecondsPerFrame)}; one pose wasm ${f(pw.microseconds, 2)} µs / native ${f(pn.microseconds, 2)} µs`);
  else missing('Synthesis viewer frame with the feet locked, wasm / native');
  for (const model of ['pooled', 'actor offsets']) {
    const cv = (build) => rows('emotion_cv').find((r) => r.model === model && r.trials === 195 && (r.build ?? 'native') === build);
    const [n, w] = [cv('native'), cv('wasm')];
    if (n && w) lines.push(`Emotion model with leave-one-trial-out CV, 195 trials (${model}, ${n.solver}): wasm ${f(w.ms_median, 0)} ms / native ${f(n.ms_median, 0)} ms = ${f(w.ms_median / n.ms_median)}`);
    else missing(`Emotion model CV (${model}), wasm / native`);
  }

  // ---- CLI with the full Fig. 1 sweep (issue #18: <= 60 s on 2 threads) ----
  // bench/cli-sweep.mjs: warm-started refits (the default) on 2 and 1 threads, --cold-sweep (the before) on 2.
  const sweep = rows('cli_sweep');
  const cliRun = (threads, kind) => sweep.find((r) => r.threads === threads && (r.sweep ?? 'warm') === kind);
  const [warmTwo, warmOne, coldTwo] = [cliRun(2, 'warm'), cliRun(1, 'warm'), cliRun(2, 'cold')];
  if (warmTwo) {
    lines.push(`CLI analyze with the full Fig. 1 sweep, ${warmTwo.files} demo walks: 2 threads ${f(warmTwo.seconds, 1)} s (target 60; CPU ${f(warmTwo.cpu_seconds, 1)} s)` +
      (warmOne ? ` / 1 thread ${f(warmOne.seconds, 1)} s (CPU ${f(warmOne.cpu_seconds, 1)} s) = ${f(warmOne.seconds / warmTwo.seconds)}× (same table: ${warmOne.vaf_anechoic_positive_8 === warmTwo.vaf_anechoic_positive_8})` : '') +
      (coldTwo ? `; cold refits (--cold-sweep, the before) 2 threads ${f(coldTwo.seconds, 1)} s (CPU ${f(coldTwo.cpu_seconds, 1)} s) = ${f(coldTwo.seconds / warmTwo.seconds)}× the warm wall time, ${f(coldTwo.cpu_seconds / warmTwo.cpu_seconds)}× its CPU` : '') +
      ` (load average ${[warmTwo, warmOne, coldTwo].filter(Boolean).map((r) => r.load_average).join(', ')})`);
  } else missing('CLI sweep timings');

  // ---- browser ----
  const browser = rows('browser');
  const startup = browser.find((r) => r.measure === 'startup');
  const drop = browser.find((r) => r.measure === 'drop');
  const fps = browser.find((r) => r.measure === 'fps');
  const firstUse = browser.find((r) => r.measure === 'first use');
  if (startup) lines.push(`Browser (headless Chromium, SwiftShader): page open → wasm ready ${startup.wasm_ready_ms} ms → demo file shown ${startup.demo_file_shown_ms} ms → first frame ${startup.first_frame_ms} ms`);
  else missing('Browser timings');
  // Issue #18's targets: open -> walker <= 2 s, "Analyse the walks" -> sliders <= 8 s, Fig. 1 <= 30 s after.
  if (firstUse) lines.push(`Browser first use (demo, 1280x720, load average ${firstUse.load_average}): open → first walker ${firstUse.open_to_first_frame_ms} ms (target 2000), ` +
    `"Analyse the walks" → sliders ${f(firstUse.click_to_sliders_ms / 1000, 1)} s (target 8), → Fig. 1 complete ${firstUse.sliders_to_fig1_ms === null ? 'not finished' : `${f(firstUse.sliders_to_fig1_ms / 1000, 1)} s`} after (target 30)`);
  else missing('Browser first-use timings');
  // bench/first-use.mjs: the shipped analysis on a first visit, the live one, Fig. 1 on all cores vs one worker.
  const uses = rows('first_use');
  const visit = uses.find((r) => r.analysis === 'shipped');
  if (visit) lines.push(`Browser first visit (shipped demo analysis, load average ${visit.load_average}): open → first walker ${visit.open_to_first_frame_ms} ms (target 2000), → sliders ${visit.open_to_sliders_ms} ms (target 3000)` +
    (visit.chromium_cpu_s !== undefined ? `; Chromium CPU ${visit.chromium_cpu_s} s meanwhile` : ''));
  const live = uses.filter((r) => r.path === 'live analysis').sort((a, b) => (b.cores ?? b.sweep_workers) - (a.cores ?? a.sweep_workers));
  if (live.length > 1 && live[0].fit_workers) lines.push('Browser live analysis (demo): "Analyse the walks" → sliders with the fit\'s starts on ' +
    live.map((r) => `${r.fit_workers} worker(s) ${f(r.click_to_sliders_ms / 1000, 1)} s (Chromium CPU ${r.chromium_cpu_analysis_s} s)`).join(', ') +
    ` = ${f(live[live.length - 1].click_to_sliders_ms / live[0].click_to_sliders_ms)}× (target 8 s; load average ${live.map((r) => r.load_average).join(', ')})`);
  if (live.length) lines.push(`Browser live analysis (demo): "Analyse the walks" → sliders ${f(live[0].click_to_sliders_ms / 1000, 1)} s (target 8; Chromium CPU ${live[0].chromium_cpu_analysis_s} s), ` +
    live.map((r) => `Fig. 1 on ${r.sweep_workers} worker(s) ${r.fig1_sweep_s} s (CPU ${r.chromium_cpu_fig1_s} s, walker ${r.fps_during_sweep} fps meanwhile${r.fps_idle ? `, ${r.fps_idle} fps after` : ''})`).join(', ') +
    (live.length > 1 ? ` = ${f(live[live.length - 1].fig1_sweep_s / live[0].fig1_sweep_s)}× (load average ${live.map((r) => r.load_average).join(', ')})` : ''));
  const still = uses.find((r) => r.path === 'live analysis, walker paused');
  const playing = live.find((r) => r.cores === still?.cores);
  if (still) lines.push(`Browser live analysis, walker paused (${still.cores} cores): → sliders ${f(still.click_to_sliders_ms / 1000, 1)} s, ` +
    `Fig. 1 on ${still.sweep_workers} worker(s) ${still.fig1_sweep_s} s (CPU ${still.chromium_cpu_fig1_s} s)` +
    (playing ? ` against ${playing.fig1_sweep_s} s on ${playing.sweep_workers} while it plays = ${f(playing.fig1_sweep_s / still.fig1_sweep_s)}×` : '') +
    ` (target 30 s; load average ${[still, playing].filter(Boolean).map((r) => r.load_average).join(', ')})`);
  const nativeSweep = uses.find((r) => r.build === 'native');
  const oneWorker = live.find((r) => r.sweep_workers === 1);
  if (nativeSweep && oneWorker) lines.push(`Browser Fig. 1 on 1 worker ${oneWorker.fig1_sweep_s} s / native, the same cells and options (${nativeSweep.restarts} start x ${nativeSweep.iterations} iterations, ` +
    `${nativeSweep.rows} rows, 1 thread) ${nativeSweep.fig1_sweep_s} s (CPU ${nativeSweep.cpu_seconds} s) = ${f(oneWorker.fig1_sweep_s / nativeSweep.fig1_sweep_s)} (target 1.5; load average ${oneWorker.load_average}, ${nativeSweep.load_average})`);
  else if (live.length) missing('Browser / native Fig. 1 (bench_sweep with the page\'s options)');
  if (drop) lines.push(`Browser: dropped demo BVH (${Math.round(drop.bytes / 1000)} kB) → first frame ${drop.drop_to_first_frame_ms} ms`);
  if (fps) lines.push(`Browser: ${fps.fps_moving_input} fps while moving an input / ${fps.fps_idle} fps idle = ${f(fps.fps_moving_input / fps.fps_idle)} (${fps.note})`);
  // ---- the held-out validation on the pool (bench/validation.mjs) ----
  const validation = rows('validation');
  const page = (cores) => validation.find((r) => r.build === 'wasm' && r.cores === cores && r.state === 'done');
  const cli = (threads) => validation.find((r) => r.build === 'native' && r.threads === threads && r.state === 'done');
  const [page2, page1, cli1, cli2] = [page(2), page(1), cli(1), cli(2)];
  if (page2 && page1 && cli1 && cli2) {
    lines.push(`Held-out validation (${page2.files} demo walks, leave one actor out, n = 1..8): page on ${page1.workers} worker ${f(page1.seconds, 1)} s / on ${page2.workers} workers ${f(page2.seconds, 1)} s = ${f(page1.seconds / page2.seconds)}×; ` +
      `native 1 thread ${f(cli1.seconds, 1)} s / 2 threads ${f(cli2.seconds, 1)} s = ${f(cli1.seconds / cli2.seconds)}×; browser (${page2.workers} workers) / native (2 threads) = ${f(page2.seconds / cli2.seconds)} (load average ${page2.load_average}, ${page1.load_average}, ${cli1.load_average}, ${cli2.load_average})`);
  } else missing('Held-out validation, pool of 2 / 1 and native threads');
  return lines;
}
