// Page wiring: the file store (worker + IndexedDB) -> file list; a chosen file -> stage.
import { WasmClient } from './wasm-client.js';
import { Viewer } from './viewer/viewer.js';
import { Stage } from './viewer/stage.js';
import { acceptFiles } from './file-drop.js';
import { FileList } from './panels/file-list.js';
import { FileStore } from './file-store.js';
import { wireAvatarControls } from './panels/avatar-controls.js';
import { wireExportPanel } from './panels/export-panel.js';
import { wireTabs } from './panels/tabs.js';
import { wireAnalysis, writeSettings } from './panels/analysis-controller.js';
import { renderSweep } from './panels/analysis-panel.js';
import { RoleEditor } from './panels/role-editor.js';
import { StyleSliders, coalesce } from './panels/style-sliders.js';
import { wireCompare } from './panels/compare-panel.js';
import { makeShareLink, readShareLink } from './exports/share-link.js';
import { download, describeStyles } from './exports/download.js';

const $ = (id) => document.getElementById(id);
const wasmBase = new URL('wasm/', document.baseURI).href;
const newClient = () => new WasmClient(new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }));
let client = newClient();
const viewer = new Viewer($('viewport'));
const stage = new Stage(viewer);
const avatar = wireAvatarControls(stage, { onPointJoints: (names) => store.setView({ pointJoints: names }) });
let shownName = 'walk';
const exportPanel = wireExportPanel({ stage, viewer, currentName: () => shownName, setStatus });

const store = new FileStore(client, { onChange: renderFiles, onStatus: setStatus });
const fileList = new FileList({
  table: $('file-table'),
  summary: $('file-summary'),
  onSelect: (id) => showFile(id),
  onToggle: (id, included) => store.setIncluded(id, included),
  onStyle: (id, style) => store.setStyle(id, style),
  onMapRoles: (id) => roleEditor.open(store.byId(id)),
});
const roleEditor = new RoleEditor($('role-dialog'), (id, edits) => store.setRoleEdits(id, edits));

function setStatus(text) {
  $('status').textContent = text;
}

function renderFiles() {
  fileList.render(store.files);
  $('demo-banner').hidden = !store.demo;
}

function showErrors(lines) {
  $('errors').replaceChildren(...lines.map(({ severity, text }) => {
    const item = document.createElement('li');
    item.className = severity;
    item.textContent = text;
    return item;
  }));
}

// ---- synthesis: the sliders drive a walker made by the model ----
let synth = null; // {styles, skeleton} of the current model
let showingSynth = false;
const framesPerCycle = 90;
const sliders = new StyleSliders({
  container: $('style-sliders'), resetButton: $('styles-neutral'), empty: $('styles-start'),
  onValues: (values) => resynthesise(values),
});
const resynthesise = coalesce(async (styleValues) => {
  const { motion } = await client.call('synthCycle', { styleValues, framesPerCycle });
  if (showingSynth) stage.updateMotion(0, motion);
  else {
    stage.setActors([{ skeleton: synth.skeleton, motion }]);
    avatar.motionChanged();
    $('drop-hint').hidden = true;
    showingSynth = true;
    fileList.select(null);
  }
  const named = describeStyles(sliders.named);
  $('motion-info').textContent = `Synthesised walk (${named.replace(/_/g, ', ')}): ${(motion.frameCount * motion.frameTime).toFixed(2)} s per cycle`;
  document.body.dataset.loaded = 'synthesis';
  document.body.dataset.synthStyles = named;
  shownName = `synth_${named}`;
  exportPanel.enable(true);
});

function useModel(model, values = null) {
  if (!synth) setStatus('Model ready: the sliders on the right shape the walk');
  synth = model;
  sliders.build(model.styles, values);
  for (const id of ['export-bvh', 'export-synth-csv', 'export-model', 'share-link']) $(id).disabled = false;
  return resynthesise(sliders.values);
}

const synthExport = () => ({
  styleValues: sliders.values,
  cycles: Math.max(1, Math.min(50, Math.round(Number($('synth-cycles').value) || 4))),
  fps: Math.max(10, Math.min(240, Math.round(Number($('synth-fps').value) || 60))),
});
$('export-bvh').addEventListener('click', async () => {
  const o = synthExport();
  const { text } = await client.call('synthBvh', o);
  const name = `synth_${describeStyles(sliders.named)}_${o.cycles}cycles_${o.fps}fps.bvh`;
  download(text, name);
  setStatus(`Saved ${name} (${(text.length / 1024).toFixed(0)} kB)`);
});
$('export-synth-csv').addEventListener('click', async () => {
  const o = synthExport();
  const { text } = await client.call('synthCsv', o);
  download(text, `synth_${describeStyles(sliders.named)}_${o.cycles}cycles_${o.fps}fps_joint-positions.csv`, 'text/csv');
});
$('export-model').addEventListener('click', async () => {
  const { text } = await client.call('modelJson');
  download(text, `anechoic-model_${synth.styles.length + 1}-styles.json`, 'application/json');
});
$('model-input').addEventListener('change', async (event) => {
  const file = event.target.files?.[0];
  event.target.value = '';
  if (!file) return;
  try {
    const { model } = await client.call('loadModel', { text: await file.text() });
    await useModel(model);
    setStatus(`Loaded the model ${file.name}`);
  } catch (error) {
    showErrors([{ severity: 'error', text: `${file.name}: ${error.message}` }]);
  }
});
$('share-link').addEventListener('click', async () => {
  const { text } = await client.call('modelJson');
  const link = makeShareLink({
    model: text, styles: sliders.named,
    view: { mode: stage.mode, view: stage.view, inPlace: stage.inPlace, speed: stage.playback?.speed ?? 1,
      dotSize: stage.pointOptions.dotSize, lines: stage.pointOptions.lines, pointJoints: stage.pointOptions.joints },
  });
  await navigator.clipboard?.writeText(link).catch(() => {});
  $('share-output').textContent = `Link of ${(link.length / 1024).toFixed(1)} kB copied: ${link.slice(0, 80)}…`;
  $('share-output').dataset.link = link;
});

async function openShareLink() {
  const state = readShareLink();
  if (!state) return false;
  const { model } = await client.call('loadModel', { text: state.model });
  const values = model.styles.map((s) => state.styles?.[s] ?? 0);
  await useModel(model, values);
  const { mode = 'mannequin', view = 'side', inPlace = true, dotSize = 1.2, lines = false, pointJoints = null } = state.view ?? {};
  stage.setPointOptions({ dotSize, lines });
  avatar.setPointJoints(pointJoints);
  $('dot-size').value = String(dotSize);
  $('dot-lines').checked = lines;
  stage.setMode(mode);
  stage.inPlace = inPlace;
  stage.setView(view);
  document.querySelector(`input[name=display][value="${mode}"]`).checked = true;
  document.querySelector(`input[name=travel][value="${inPlace ? 'in-place' : 'travel'}"]`).checked = true;
  setStatus('Opened a shared stimulus');
  return true;
}

async function showFile(id) {
  showingSynth = false;
  const file = store.byId(id);
  const { skeleton, motion } = await client.call('motionForViewer', { id });
  stage.setActors([{ skeleton, motion }]);
  avatar.motionChanged();
  fileList.select(id);
  store.setShown(id);
  $('drop-hint').hidden = true;
  const s = file.summary;
  $('motion-info').textContent = `${file.name}: ${s.jointCount} joints, ${s.frameCount} frames, ` +
    `${(1 / s.frameTime).toFixed(2)} fps, ${(s.frameCount * s.frameTime).toFixed(2)} s`;
  document.body.dataset.loaded = file.name;
  shownName = file.name;
  exportPanel.enable(true);
}

async function showFirstUsable(preferredName = null) {
  const file = store.usable.find((f) => f.name === preferredName) ?? store.usable[0];
  if (file) await showFile(file.id);
}

// Larger files would not fit the worker's memory next to their parsed values.
const maxFileBytes = 200 * 2 ** 20;

async function addFiles(dropped) {
  const tooLarge = dropped.filter((f) => /\.bvh$/i.test(f.name) && f.size > maxFileBytes);
  const bvh = dropped.filter((f) => /\.bvh$/i.test(f.name) && f.size <= maxFileBytes)
    .map((f) => ({ name: f.webkitRelativePath || f.name, text: () => f.text() }));
  const skipped = dropped.length - bvh.length - tooLarge.length;
  const before = store.files.length;
  const problems = await store.addFiles(bvh);
  problems.push(...tooLarge.map((f) => ({ severity: 'error',
    text: `${f.name}: error: the file is ${(f.size / 2 ** 20).toFixed(0)} MB; the browser app reads BVH files up to 200 MB (use the command-line tool for larger ones)` })));
  showErrors(problems);
  const added = store.files.slice(before).filter((f) => f.summary);
  setStatus(`${added.length} of ${bvh.length} file${bvh.length === 1 ? '' : 's'} loaded` +
    (skipped ? `; ${skipped} non-BVH file${skipped === 1 ? '' : 's'} ignored` : ''));
  if (added.length) await showFile(added[0].id);
}

acceptFiles({ zone: document.body, inputs: [$('file-input'), $('folder-input')], onFiles: addFiles });

$('use-own').addEventListener('click', async () => {
  await store.removeDemo();
  stage.setActors([]);
  $('drop-hint').hidden = false;
  $('file-input').click();
});

$('clear-session').addEventListener('click', async () => {
  await store.clear();
  stage.setActors([]);
  exportPanel.enable(false);
  $('drop-hint').hidden = false;
  $('motion-info').textContent = '';
  $('errors').replaceChildren();
  delete document.body.dataset.loaded;
  setStatus('Session cleared: drop BVH files or a folder');
});

const tabs = wireTabs(document.querySelector('.tabs'));
const compare = wireCompare({
  getClient: () => client,
  stage,
  setStatus,
  onShown: (r) => {
    showingSynth = false;
    avatar.motionChanged();
    fileList.select(null);
    $('drop-hint').hidden = true;
    $('motion-info').textContent = `Compare ${r.name}: recorded, anechoic and PCA reconstructions of one gait cycle ` +
      `(${(r.motions[0].frameCount * r.motions[0].frameTime).toFixed(2)} s)`;
    document.body.dataset.loaded = 'compare';
    shownName = `compare_${r.name.replace(/\.bvh$/i, '')}_recorded-anechoic-pca`;
    exportPanel.enable(true);
  },
});
// Fig. 1 in the background after each analysis, in its own worker (restarted for each run).
let sweepClient = null;
async function runSweep(settings) {
  sweepClient?.terminate();
  const mine = new WasmClient(new Worker(new URL('./sweep-worker.js', import.meta.url), { type: 'module' }));
  sweepClient = mine;
  const holder = document.createElement('div');
  holder.id = 'sweep-figure';
  const note = Object.assign(document.createElement('p'), { className: 'help', textContent: 'Explained variance for 1–8 sources: computing in the background…' });
  holder.append(note);
  $('analysis-results').prepend(holder);
  try {
    const { X } = await client.call('datasetMatrix');
    await mine.call('init', { wasmBase });
    const options = { maxSources: 8, restarts: 1, maxIterations: 30, seed: 1 };
    const { rows } = await mine.call('sweep', { X, options }, {
      onProgress: (p) => { note.textContent = `Explained variance for 1–8 sources: ${p.method}, ${p.sources} source(s) (${p.cell} of ${p.cells})…`; },
      transfer: [X.data.buffer],
    });
    renderSweep(holder, rows, settings);
    document.body.dataset.sweep = 'done';
  } catch (error) {
    if (error.message !== 'cancelled') note.textContent = `The sweep failed: ${error.message}`;
  } finally {
    if (sweepClient === mine) {
      mine.terminate();
      sweepClient = null;
    }
  }
}

const analysis = wireAnalysis({
  getClient: () => client,
  store,
  onResult: async (result, settings) => {
    if (!result.cancelled) runSweep(settings);
    compare.setTrials(result, settings);
    if (result.model) {
      await useModel(result.model);
      const { text } = await client.call('modelJson');
      store.setResults({ settings, summary: result, modelText: text });
    } else {
      if (!result.cancelled) $('styles-empty').textContent = `No synthesis model: ${result.synthesisReason || result.emotionReason}`;
      store.setResults({ settings, summary: result, modelText: null });
    }
  },
  otherRunButtons: [$('styles-analyse')],
  restartWorker: async () => {
    client.terminate();
    client = newClient();
    await client.call('init', { wasmBase });
    await store.reattach(client);
  },
});

// The sliders panel's shortcut: the same analysis with the Analyse tab's settings, shown in that tab.
$('styles-analyse').addEventListener('click', () => {
  tabs.select('tab-analysis');
  $('analysis-form').requestSubmit();
});

// The file list's cycles follow the analysis setting for looping clips.
$('set-loops').addEventListener('change', () => store.setGaitOptions({ useLoopingClips: $('set-loops').checked }));

async function start() {
  await client.call('init', { wasmBase });
  document.body.dataset.wasm = 'ready';
  try {
    if (await openShareLink()) {
      document.body.dataset.session = 'shared';
      return;
    }
  } catch (error) {
    showErrors([{ severity: 'error', text: `Share link: ${error.message}` }]);
  }
  let restored = false;
  try {
    restored = await store.restore();
  } catch (error) {
    setStatus(`Could not restore the last session: ${error.message}`);
  }
  if (restored) {
    if (store.view.pointJoints !== undefined) avatar.setPointJoints(store.view.pointJoints);
    await showFirstUsable(store.shown);
    if (store.results) {
      writeSettings(store.results.settings);
      store.setGaitOptions({ useLoopingClips: $('set-loops').checked });
      analysis.showResults(store.results.summary, store.results.settings);
      if (store.results.modelText) await useModel((await client.call('loadModel', { text: store.results.modelText })).model);
    }
    setStatus('Restored your last session');
  } else {
    // First visit (or after "Clear session" and a reload): the built-in demo corpus.
    const { count, milliseconds } = await store.loadDemo(undefined, { onFirst: (file) => showFile(file.id) });
    setStatus(`Demo corpus: ${count} synthetic walks generated in ${(milliseconds / 1000).toFixed(2)} s`);
  }
  document.body.dataset.session = restored ? 'restored' : 'new';
}

start().catch((error) => {
  setStatus(`The WebAssembly core failed to start: ${error.message}`);
  document.body.dataset.wasm = 'failed';
});
