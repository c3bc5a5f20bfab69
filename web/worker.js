// The worker that owns the session: parsed files, the analysis, the synthesis model. Requests
// come from WasmClient (wasm-client.js); the background sweep has its own worker (sweep-worker.js).
// Parsed motions stay here, as Embind handles, until the page removes them; every handle
// created here is deleted here. Only plain values and transferable typed arrays leave.

import { serve, fetchCore, loadModule, sessionMethods } from './worker-protocol.js';
import { analyseMotions, trialOptions } from './analysis-summary.js';
import { sha256Hex } from './analysis-key.js';

let moduleReady = null; // set by init, before any other request
const motions = new Map(); // file id -> Motion handle

function wasm() {
  if (!moduleReady) throw new Error('the worker was not initialised');
  return moduleReady;
}

function motionOf(id) {
  const motion = motions.get(id);
  if (!motion) throw new Error(`no loaded file with id ${id}`);
  return motion;
}

function dropMotion(id) {
  motions.get(id)?.delete();
  motions.delete(id);
}

let lastAnalysis = null; // {result, files, settings, pcaReconstruction}: kept for the compare view and the sweep
// The dataset built for the pool's starts (datasetMatrix fresh), {handle, key}: the analysis that joins
// them uses it instead of building X again (same files and settings: key).
let kept = null;
const keptKey = (files, settings) => JSON.stringify([files, { ...settings, restartFits: undefined }]);
function dropKept() {
  kept?.handle.delete();
  kept = null;
}
let synthesizer = null;   // the Synthesizer handle the sliders drive; replaced (and deleted) by a new model

function synthesizerOrThrow() {
  if (!synthesizer) throw new Error('no synthesis model yet: run the analysis or load a model');
  return synthesizer;
}

function forgetModel() {
  synthesizer?.delete();
  synthesizer = null;
}

// Makes `text` the current model; returns what the page needs to build its sliders.
function useModel(module, text) {
  const next = module.synthesizerFromJson(text);
  synthesizer?.delete();
  synthesizer = next;
  return {
    styles: next.styles(),
    neutral: next.neutral(),
    skeleton: { jointNames: next.pointNames(), parents: next.pointParents() },
    notes: next.notes(),
    bytes: text.length,
  };
}

// A demo walk's actor and take, as the analysis always read them (its style is the layout's).
function labelOf(module, name) {
  const { actor, take } = module.labelFromFileName(name, '');
  return { actor, take };
}

function summaryOf(motion) {
  return { jointCount: motion.jointCount(), frameCount: motion.frameCount, frameTime: motion.frameTime };
}

const handlers = {
  async init({ wasmBase }) {
    const bytes = fetchCore(wasmBase);
    moduleReady = bytes.then((wasmBinary) => loadModule(wasmBase, wasmBinary)); // set at once: requests after init wait for it
    // The core's identity (part of every cached analysis's key): a new build never shows an old one's results.
    const core = await sha256Hex(await bytes);
    // The core's option ranges: the page's inputs and checks take theirs from here.
    return { limits: (await moduleReady).limits(), core };
  },

  // {id, name, text} -> {id, actor, style, take, diagnostics, summary | null, roles, jointNames}; the motion stays in the worker.
  async addFile({ id, name, text }) {
    const module = await wasm();
    const { motion, diagnostics } = module.parseBvh(text, name);
    const { actor, style, take } = module.labelFromFileName(name, '');
    dropMotion(id);
    if (!motion) return { id, actor, style, take, diagnostics, summary: null };
    motions.set(id, motion);
    return { id, actor, style, take, diagnostics, summary: summaryOf(motion), roles: module.jointRoles(motion), jointNames: motion.jointNames() };
  },

  // Labels of `names` by a rule (parseLabels: the CLI's --labels rules) or a label file ({fileName, text}):
  // per name {actor, style, take} or {error}; a bad rule or label file throws.
  async labelFiles({ names, rule = '', table = null }) {
    const module = await wasm();
    return { labels: table ? module.labelsFromFile(names, table.text, table.fileName) : module.parseLabels(names, rule) };
  },

  // The built-in synthetic corpus, generated here straight into Motion handles (its BVH text
  // is only written when a file is exported); only summaries leave the worker. ids: one per
  // file of the layout, from firstId on. Files from..to-1 of the layout (default: all).
  async loadDemo({ options, firstId, from = 0, to = Infinity }, progress) {
    const module = await wasm();
    const layout = module.demoCorpusLayout(options);
    const files = [];
    const started = performance.now();
    for (let i = from; i < Math.min(to, layout.length); ++i) {
      const trial = layout[i];
      const id = firstId + i;
      dropMotion(id);
      const motion = module.generateDemoMotion(options, i);
      motions.set(id, motion);
      const { actor, take } = labelOf(module, trial.name);
      files.push({ id, name: trial.name, actor, style: trial.style, take, diagnostics: [], summary: summaryOf(motion) });
      if (i % 15 === 14) progress({ done: i + 1, total: layout.length });
    }
    // The whole corpus's names and labels, with its first call: the page knows what it will hold
    // (and can show its precomputed analysis) before the rest is generated.
    const plan = from === 0 ? layout.map((trial) => ({ name: trial.name, style: trial.style, ...labelOf(module, trial.name) })) : null;
    return { files, plan, total: layout.length, milliseconds: performance.now() - started };
  },

  // The whole analysis on the files in use. `labels` carry the files' labels, `roles` edited joint
  // roles; `cancel` is a SharedArrayBuffer whose first Int32 the page sets to 1 to stop the fit
  // at its next iteration.
  async analyse({ files, settings, cancel }, progress) {
    const module = await wasm();
    const flag = cancel ? new Int32Array(cancel) : null;
    const reuse = settings.restartFits && kept?.key === keptKey(files, settings) ? { keptDataset: kept.handle } : {};
    let answer;
    try {
      answer = analyseMotions(module, files.map((f) => motionOf(f.id)), files, { ...settings, ...reuse }, (p) => {
        progress(p);
        return !(flag && Atomics.load(flag, 0) === 1);
      });
    } finally {
      dropKept();
    }
    const { result, reply } = answer;
    lastAnalysis = { result, files, settings, pcaReconstruction: null };
    const model = result.synthesisModel ? useModel(module, result.synthesisModel) : null;
    if (!model) forgetModel(); // the sliders of an older model must not outlive a failed one
    return { ...reply, model };
  },

  // A saved model (anechoic-lab-model JSON): the sliders run on it without any data loaded.
  // A share link's model also brings the sender's foot lock for its slider values (`lock`, the
  // sender's lockEffect; `styles`: {name: value}), used in place of this model's own for them.
  async loadModel({ text, styles = null, lock = null }) {
    const model = useModel(await wasm(), text);
    if (lock) synthesizer.shareLock(model.styles.map((s) => styles?.[s] ?? 0), lock);
    return { model };
  },

  // What the foot lock changes in the walk of these values (Synthesizer.lockEffect), for share links.
  async lockEffect({ styleValues }) {
    const effect = synthesizerOrThrow().lockEffect(styleValues);
    return { ...effect, transfer: [effect.data.buffer] };
  },

  // One synthesised cycle for the viewer (framesPerCycle x points x 3) and its plausibility report (same poses).
  async synthCycle({ styleValues, framesPerCycle }) {
    const s = synthesizerOrThrow();
    const { positions, report } = s.reportedCycle(styleValues, framesPerCycle);
    const seconds = s.cycleSeconds(styleValues);
    return { motion: { positions, frameCount: framesPerCycle, frameTime: seconds / framesPerCycle, cyclic: true },
      report: JSON.parse(report), transfer: [positions.buffer] };
  },

  // The walk's text and the plausibility report of that walk.
  async synthBvh({ styleValues, cycles, fps }) {
    const s = synthesizerOrThrow();
    return { text: s.toBvh(styleValues, cycles, fps), report: JSON.parse(s.report(styleValues, cycles, fps)) };
  },

  async synthCsv({ styleValues, cycles, fps }) {
    const s = synthesizerOrThrow();
    return { text: s.pointsCsv(styleValues, cycles, fps), report: JSON.parse(s.report(styleValues, cycles, fps)) };
  },

  // `cycles` cycles at `fps` as viewer positions (joints then end sites, the points of synthCycle), e.g. for the marker CSV.
  async synthMotion({ styleValues, cycles, fps }) {
    const module = await wasm();
    const motion = synthesizerOrThrow().motion(styleValues, cycles, fps);
    try {
      const { positions } = module.viewerPositions(motion, {});
      return { motion: { positions, frameCount: motion.frameCount, frameTime: motion.frameTime, cyclic: false }, transfer: [positions.buffer] };
    } finally {
      motion.delete();
    }
  },

  // The compare view: sample `sample` (0-based among the trial's rows, e.g. its third cycle when the
  // analysis used every cycle) of trial `trial` of the last analysis as three walks: the recorded
  // cycle, its anechoic reconstruction and its PCA reconstruction with as many sources.
  async compareTrial({ trial, sample = 0 }) {
    if (!lastAnalysis) throw new Error('the fit is not in this session (the results shown were restored or come from the cache): re-run the analysis live (tab 2) to compare reconstructions');
    const module = await wasm();
    const { result, files, settings } = lastAnalysis;
    const summary = result.dataset.trials[trial];
    if (!summary) throw new Error(`no trial ${trial} in the last analysis`);
    if (!summary.usable) throw new Error(`${summary.name} was not analysed: ${summary.reason}`);
    if (!(Number.isInteger(sample) && sample >= 0 && sample < summary.sampleCount))
      throw new Error(`${summary.name} has ${summary.sampleCount} analysed cycle${summary.sampleCount === 1 ? '' : 's'}; there is no cycle ${sample + 1}`);
    const { X } = result.dataset;
    const sources = result.separation.weights.cols;
    lastAnalysis.pcaReconstruction ??= module.pcaReconstruction(X, sources);
    const dofs = result.dataset.dofs.length;
    const first = summary.firstSample + sample;
    const rowsOfSample = (matrix) => ({ rows: dofs, cols: matrix.cols,
      data: matrix.data.slice(first * dofs * matrix.cols, (first + 1) * dofs * matrix.cols) });
    // This cycle's VAF, defined as the trial's: 1 - ||X - X^||^2 / ||X - row means||^2 over its rows.
    const measured = rowsOfSample(X);
    const cycleVaf = (reconstruction) => module.varianceAccountedFor(measured, reconstruction);
    const anechoicRows = rowsOfSample(result.separation.reconstruction);
    const pcaRows = rowsOfSample(lastAnalysis.pcaReconstruction);
    const file = files[trial];
    const motion = motionOf(file.id);
    const walks = module.reconstructCycle(motion, file.name, { ...settings, roles: file.roleEdits ?? null }, sample,
      [anechoicRows, pcaRows]);
    const jointNames = motion.jointNames();
    const siteParents = Array.from(motion.endSiteParents());
    const parents = Int32Array.from([...motion.jointParents(), ...siteParents]);
    const positions = [walks.original, ...walks.reconstructions];
    return {
      name: file.name,
      sources,
      sample, sampleCount: summary.sampleCount,
      cycle: { index: walks.cycle, startFrame: walks.startFrame, endFrame: walks.endFrame },
      vaf: { anechoic: result.vafPerTrial[trial], pca: result.pca?.vafPerTrial[trial] ?? NaN },
      cycleVaf: { anechoic: cycleVaf(anechoicRows), pca: cycleVaf(pcaRows) },
      notes: walks.notes,
      skeleton: { jointNames: [...jointNames, ...siteParents.map((p) => `${jointNames[p]} end`)], parents },
      motions: positions.map((p) => ({ positions: p, frameCount: walks.frameCount, frameTime: walks.frameTime, cyclic: true })),
      transfer: [...positions.map((p) => p.buffer), parents.buffer],
    };
  },

  // Gait cycles per file, for the file list: ([{id, roleEdits}], gait options) -> [{id, found, kept, usable, reason}].
  // The page asks in small batches after loading, so other requests wait at most one batch.
  async gaitSummary({ files, options }) {
    const module = await wasm();
    const results = files.filter(({ id }) => motions.has(id)).map(({ id, roleEdits }) => {
      try {
        const gait = module.analyseGait(motions.get(id), { ...options, roles: roleEdits ?? null });
        return { id, found: gait.cycles.length, kept: gait.keptCycles, usable: gait.usable, reason: gait.reason };
      } catch (error) {
        return { id, found: 0, kept: 0, usable: false, reason: error.message };
      }
    });
    return { results };
  },

  // X of the last analysis (rows x samples, row-major), for the background sweep. With {files,
  // settings} and no analysis in this worker (results shown from the cache), or with fresh (the
  // restarts of a new analysis, fit-pool.js), X is built from them.
  async datasetMatrix({ files = null, settings = null, fresh = false } = {}) {
    if (!lastAnalysis && !files) throw new Error('no analysis yet');
    const module = await wasm();
    let dataset = lastAnalysis && !fresh ? lastAnalysis.result.dataset : null;
    if (!dataset && fresh) { // kept for the analysis that joins the pool's starts
      dropKept();
      const handle = module.keepDataset(files.map((f) => motionOf(f.id)), files.map((f) => f.name), { ...settings, ...trialOptions(module, files) });
      kept = { handle, key: keptKey(files, settings) };
      dataset = handle.dataset();
    }
    dataset ??= module.buildDataset(files.map((f) => motionOf(f.id)), files.map((f) => f.name), { ...settings, ...trialOptions(module, files) });
    const { X } = dataset;
    const data = X.data.slice();
    // Per sample (dofs rows each) its actor and style: what leave-one-actor-out validation needs.
    const trialOf = Array.from(dataset.sampleTrial);
    return {
      X: { rows: X.rows, cols: X.cols, data }, dofs: dataset.dofs.length, neutral: dataset.neutralStyle, selection: dataset.selection,
      actors: trialOf.map((t) => dataset.trials[t].label.actor), styles: trialOf.map((t) => dataset.trials[t].label.style),
      transfer: [data.buffer],
    };
  },

  // The emotion model's input of the analysis that will join the pool's starts (restartFits, on the
  // dataset kept for them), for its cross-validation folds on the pool (emotion-cv-pool.js), and the
  // number of folds; null (the analysis then cross-validates here) without a kept dataset of these
  // files and settings, when the model cannot be fitted, or when gamma is set (no cross-validation).
  async emotionTrials({ files, settings }) {
    const module = await wasm();
    if (kept?.key !== keptKey(files, settings) || (settings.gamma ?? -1) >= 0) return { trials: null };
    const { trials, reason } = kept.handle.emotionTrials(settings);
    if (reason) return { trials: null };
    try {
      return { trials, folds: module.emotionCvFoldCount(trials) };
    } catch {
      return { trials: null }; // e.g. too few trials: the analysis says why
    }
  },

  async modelJson() {
    return { text: synthesizerOrThrow().toJson() };
  },

  // The analysis and the model go (the files stay): after the data they came from were replaced.
  async forgetResults() {
    lastAnalysis = null;
    forgetModel();
    return {};
  },

  async removeFile({ id }) {
    dropMotion(id);
    return {};
  },

  async clearFiles() {
    for (const id of [...motions.keys()]) dropMotion(id);
    return {};
  },

  // Skeleton and global positions of a loaded file, for the viewer. End sites are appended
  // as extra points (named after their parent) so that feet, head and hands have tips.
  async motionForViewer({ id }) {
    const motion = motionOf(id);
    // Position channels that repeat the OFFSETs (Bandai's exporter) replace them rather than add.
    const { positions } = (await wasm()).viewerPositions(motion, {});
    const jointNames = motion.jointNames();
    const siteParents = Array.from(motion.endSiteParents());
    const parents = Int32Array.from([...motion.jointParents(), ...siteParents]);
    return {
      skeleton: { jointNames: [...jointNames, ...siteParents.map((p) => `${jointNames[p]} end`)], parents },
      motion: { positions, frameCount: motion.frameCount, frameTime: motion.frameTime, cyclic: false },
      transfer: [positions.buffer, parents.buffer],
    };
  },
};

serve(sessionMethods, handlers);
