// Page wiring only: the session worker, the file store, the stage and what it shows
// (presentation.js), and the panels, each given its root element.
import { WasmClient } from './wasm-client.js';
import { sessionMethods } from './worker-protocol.js';
import { Viewer } from './viewer/viewer.js';
import { Stage } from './viewer/stage.js';
import { Presentation } from './presentation.js';
import { acceptFiles, sortDropped } from './file-drop.js';
import { FileList } from './panels/file-list.js';
import { wireLabelControls } from './panels/label-controls.js';
import { FileStore } from './file-store.js';
import { wireAvatarControls } from './panels/avatar-controls.js';
import { wireExportPanel } from './panels/export-panel.js';
import { wireTabs } from './panels/tabs.js';
import { wireAnalysis } from './panels/analysis-controller.js';
import { RoleEditor } from './panels/role-editor.js';
import { SynthesisPanel } from './panels/synthesis-panel.js';
import { wireCompare } from './panels/compare-panel.js';
import { DerivedViews } from './derived-views.js';
import { askHowToAdd } from './panels/add-files-dialog.js';
import { BackgroundSweep, fitPoolSize, spawnSweepWorker } from './sweep.js';
import { WorkerPool } from './worker-pool.js';
import { readShareLink } from './exports/share-link.js';
import { wirePageChrome } from './page-chrome.js';
import { Tour } from './panels/tour.js';
import { StudioPanel } from './studio/studio-panel.js';
import { AnalysisOrigin } from './analysis-origin.js';

const $ = (id) => document.getElementById(id);
const wasmBase = new URL('wasm/', document.baseURI).href;
const newClient = () => new WasmClient(new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }), sessionMethods);
let client = newClient();
const getClient = () => client;

function setStatus(text) {
  $('status').textContent = text;
}

function showErrors(lines) {
  $('errors').replaceChildren(...lines.map(({ severity, text }) => {
    const item = document.createElement('li');
    item.className = severity;
    item.textContent = text;
    return item;
  }));
}

wirePageChrome();
const viewer = new Viewer($('viewport'));
const stage = new Stage(viewer);
// data-session-saved: whether the session in IndexedDB holds everything so far (a reload before that loses the rest).
const store = new FileStore(client, { onChange: renderFiles, onStatus: setStatus,
  onSaved: (saved) => { document.body.dataset.sessionSaved = String(saved); } });
// Cached and shipped analyses; the shipped demo analysis is fetched from the start, beside the wasm.
const origin = new AnalysisOrigin(store, document.baseURI);
// How the walk is shown, the camera, the slider values and the open tab are kept with the session.
const saveView = () => store.setView({ stage: stage.viewState(), camera: viewer.cameraState() });
const avatar = wireAvatarControls(stage, {
  panel: $('avatar-panel'), transport: $('transport'), pausedNote: $('paused-note'),
  onPointJoints: (names) => store.setView({ pointJoints: names }),
  onViewChange: saveView,
});
viewer.controls.addEventListener('end', saveView);
const presentation = new Presentation({ stage, avatar, info: $('motion-info'), dropHint: $('drop-hint'),
  exportPanel: wireExportPanel($('export-panel'), { stage, viewer, currentName: () => presentation.name, setStatus,
    markerMotion: async () => (presentation.kind === 'synthesis' ? synthesis.exportMotion() : null) }) });

const fileList = new FileList({
  table: $('file-table'),
  summary: $('file-summary'),
  onSelect: (id) => showFile(id),
  onToggle: (id, included) => store.setIncluded(id, included),
  onLabel: (id, field, value) => store.setLabel(id, field, value),
  onMapRoles: (id) => roleEditor.open(store.byId(id)),
});
const labelControls = wireLabelControls($('files-panel'), { store });
const roleEditor = new RoleEditor($('role-dialog'), (id, edits) => store.setRoleEdits(id, edits));
presentation.addEventListener('shown', ({ detail }) => {
  const selected = detail.kind === 'file' ? detail.fileId : null;
  if (fileList.selectedId !== selected) fileList.select(selected);
});

function renderFiles() {
  fileList.render(store.files);
  $('demo-banner').hidden = !store.demo;
  derived.refresh();
}

async function showFile(id) {
  const file = store.byId(id);
  const { skeleton, motion } = await client.call('motionForViewer', { id });
  const s = file.summary;
  presentation.show({
    kind: 'file', fileId: id, name: file.name, actors: [{ skeleton, motion }],
    info: `${file.name}: ${s.jointCount} joints, ${s.frameCount} frames, ` +
      `${(1 / s.frameTime).toFixed(2)} fps, ${(s.frameCount * s.frameTime).toFixed(2)} s`,
  });
  store.setShown(id);
}

async function showFirstUsable(preferredName = null) {
  const file = store.usable.find((f) => f.name === preferredName) ?? store.usable[0];
  if (file) await showFile(file.id);
}

async function addFiles(dropped) {
  const { bvh, problems: refused, ignored } = sortDropped(dropped);
  await replacing;
  // The demo walks and the user's files are never mixed without asking.
  if (bvh.length && store.demo) {
    const choice = await askHowToAdd($('add-dialog'), bvh.length);
    if (choice === 'cancel') return;
    if (choice === 'replace') await replaceDemo();
  }
  const before = store.files.length;
  const problems = [...(await store.addFiles(bvh)), ...refused];
  showErrors(problems);
  const added = store.files.slice(before).filter((f) => f.summary);
  setStatus(`${added.length} of ${bvh.length} file${bvh.length === 1 ? '' : 's'} loaded` +
    (ignored ? `; ${ignored} non-BVH file${ignored === 1 ? '' : 's'} ignored` : ''));
  if (added.length) await showFile(added[0].id);
}

acceptFiles({ zone: document.body, inputs: [$('file-input'), $('folder-input')], onFiles: addFiles });

// The demo walks go, and with them every result computed from them.
async function replaceDemo() {
  await store.loading?.catch(() => {});
  await store.removeDemo();
  await derived.forget();
  presentation.clear();
}

// The picker opens within the click (a browser opens it only then); the demo goes meanwhile, and
// files picked before it is gone wait for that (addFiles).
let replacing = null;
$('use-own').addEventListener('click', async () => {
  $('file-input').click();
  replacing = replaceDemo();
  await replacing;
  setStatus('The demo walks and their results are removed: open your BVH files');
});

$('clear-session').addEventListener('click', async () => {
  await store.clear();
  labelControls.sync();
  await derived.forget();
  presentation.clear();
  $('errors').replaceChildren();
  setStatus('Session cleared: drop BVH files or a folder');
});

const tabs = wireTabs(document.querySelector('.tabs'), { onSelect: (tab) => {
  store.setView({ tab });
  if (tab === 'tab-stimuli') studio.activate();
} });
const tour = new Tour({ selectTab: (id) => tabs.select(id), startButton: $('tour-start') });
const synthesis = new SynthesisPanel($('synthesis-panel'), $('model-sharing'), { getClient, presentation, setStatus, showErrors });
const compare = wireCompare($('compare-panel'), { getClient, present: (shown) => presentation.show(shown), setStatus });
// One pool of sweep-worker.js clients for the main fit's starts and Fig. 1: each compiles the wasm once
// and keeps its X. Fig. 1 takes every core while the walker stands still (paused, reduced motion, hidden tab).
const workerPool = new WorkerPool(() => spawnSweepWorker(wasmBase));
const sweep = new BackgroundSweep({ pool: workerPool, walkerNeedsCore: () => Boolean(stage.playback?.playing) });

// What the worker needs of each file to build X again (results not fitted in this worker).
const filesForMatrix = (files) => files.map(({ id, name, actor, style, take, roleEdits }) => ({ id, name, actor, style, take, roleEdits }));

// Fig. 1 for `results` (the object the store keeps), kept with them and in the cache once done.
// matrixFiles: the files X is built from when the worker has no fit of them (results from the cache).
function startSweep(results, matrixFiles) {
  const { summary, settings } = results;
  sweep.run(analysis.results, client, settings, {
    matrix: matrixFiles && { files: matrixFiles, settings },
    onValidation: (validation) => {
      if (store.results?.summary !== summary) return; // a newer analysis replaced these results
      analysis.showValidation(validation);
      store.setResults({ ...store.results, validation });
      origin.update(results.key, { validation });
    },
  }).then((rows) => {
    if (rows && store.results === results) {
      store.setResults({ ...results, sweep: rows });
      origin.update(results.key, { sweep: rows });
    }
  });
}

// Every view derived from the files says what it came from, and is forgotten with the results.
const derived = new DerivedViews(document.body, { store, synthesis, onRerun: () => {
  tabs.select('tab-analysis');
  analysis.run();
} });
derived.onForget(() => {
  sweep.cancel();
  analysis.clearResults();
  compare.setTrials(null);
  synthesis.clear();
  return client.call('forgetResults');
});
const studio = new StudioPanel($('stimuli-panel'), { wasmBase, getSessionClient: getClient, styleValues: () => synthesis.sliders.named });
synthesis.addEventListener('model', () => {
  derived.refresh();
  studio.modelChanged();
});
synthesis.addEventListener('values', () => store.setView({ styleValues: synthesis.sliders.named }));

const analysis = wireAnalysis($('analysis-panel'), {
  emotionsRoot: $('emotions-panel'),
  getClient,
  store,
  onLiveRun: () => sweep.cancel(), // an earlier Fig. 1 would take the cores the new fit needs
  fitPool: { size: () => fitPoolSize(), spawn: () => workerPool.take(), keep: (workers) => workerPool.give(workers), warm: (count) => workerPool.warm(count) },
  origin,
  onResult: async (result, settings, { key = null, entry = null, ...data }) => {
    compare.setTrials(result, settings);
    const results = { settings, summary: result, modelText: entry?.modelText ?? null, sweep: entry?.sweep ?? null,
      validation: entry?.validation ?? null, origin: entry?.origin ?? 'live', savedAt: entry?.savedAt ?? entry?.computedAt ?? null, key, ...data };
    // Results from the cache: the worker's fit, if any, is of other results (X is built from the files
    // when Fig. 1 needs it), and the model is sent at once (the plots are drawn meanwhile).
    const modelLoaded = entry && Promise.all([client.call('forgetResults'), client.call('loadModel', { text: entry.modelText })]);
    if (entry) await modelLoaded;
    const files = entry ? filesForMatrix(store.inUse) : null;
    if (results.sweep) {
      sweep.show(analysis.results, results.sweep, settings, results.validation);
      if (results.validation) analysis.showValidation(results.validation);
    } else if (entry) {
      sweep.offer(analysis.results, () => startSweep(results, files));
    }
    // A live run's Fig. 1 starts once its results are being saved: a reload from then on finds them
    // (it used to start first, and a reload while it ran could come before the save began).
    const sweepLive = !results.sweep && !entry && !result.cancelled;
    if (entry || result.model) {
      results.modelText ??= (await client.call('modelJson')).text;
      const model = entry ? (await modelLoaded)[1].model : result.model;
      store.setResults(results);
      if (sweepLive) startSweep(results, null);
      if (!entry) origin.save(key, { settings, summary: result, modelText: results.modelText, data: data.data });
      await synthesis.useModel(model);
    } else {
      // The worker dropped the old model with this analysis: its sliders go too.
      store.setResults(results);
      if (sweepLive) startSweep(results, null);
      synthesis.clear(result.cancelled ? 'The analysis was cancelled before the synthesis model.'
        : `No synthesis model: ${result.synthesisReason || result.emotionReason}`);
      if (presentation.kind === 'synthesis') await showFirstUsable();
    }
    derived.refresh();
  },
  otherRunButtons: [synthesis.analyseButton],
  // A new session worker after a cancel: the sliders' model goes to it first (a slider moved meanwhile
  // waits for that, not for the files), then the files.
  restartWorker: async () => {
    client.terminate();
    client = newClient();
    const ready = client.call('init', { wasmBase });
    const source = synthesis.source;
    const modelText = source?.text ?? (source?.kind === 'analysis' ? store.results?.modelText : null);
    // A share link's model keeps the sender's foot lock for the link's slider values.
    const model = modelText ? client.call('loadModel', { text: modelText, styles: source?.styles, lock: source?.lock }) : null;
    await ready;
    await model;
    await store.reattach(client);
  },
});

// The sliders panel's shortcut: the same analysis with the Analyse tab's settings, shown in that tab.
synthesis.addEventListener('analyse', () => {
  tabs.select('tab-analysis');
  analysis.run();
});

// The file list's cycles follow the analysis setting for looping clips.
$('set-loops').addEventListener('change', () => store.setGaitOptions({ useLoopingClips: $('set-loops').checked }));

async function openShareLink() {
  const state = readShareLink();
  if (!state) return false;
  await synthesis.openShared(state);
  setStatus('Opened a shared stimulus');
  return true;
}

async function start() {
  const { limits, core } = await client.call('init', { wasmBase });
  origin.setCore(core);
  analysis.setLimits(limits);
  sweep.setLimits(limits);
  synthesis.setLimits(limits.synthesis);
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
    labelControls.sync();
    const { view } = store;
    if (view.pointJoints !== undefined) avatar.setPointJoints(view.pointJoints);
    await showFirstUsable(store.shown);
    const r = store.results;
    if (r) {
      analysis.writeSettings(r.settings);
      store.setGaitOptions({ useLoopingClips: $('set-loops').checked });
      analysis.showResults(r.summary, r.settings, r.key ?? null);
      if (r.sweep) sweep.show(analysis.results, r.sweep, r.settings, r.validation ?? null);
      // Reloaded before Fig. 1 was done: offered again, built from the files (the worker holds no fit),
      // while they are still the files these results are of.
      else if (r.dataKey === store.dataKey()) sweep.offer(analysis.results, () => startSweep(r, filesForMatrix(store.inUse)));
      if (r.validation) analysis.showValidation(r.validation);
      if (r.modelText) {
        const { model } = await client.call('loadModel', { text: r.modelText });
        await synthesis.useModel(model, model.styles.map((style) => view.styleValues?.[style] ?? 0));
      }
    }
    // How it was shown: display, dots, speed, travel, then the camera where it was left, and the tab.
    if (view.stage) presentation.applyViewState({ ...view.stage, pointJoints: view.pointJoints ?? view.stage.pointJoints });
    if (view.camera) viewer.applyCameraState(view.camera);
    if (view.tab) tabs.select(view.tab);
    derived.refresh();
    setStatus('Restored your last session');
  } else {
    // First visit (or after "Clear session" and a reload): the built-in demo corpus.
    // With the first walk, the corpus's default analysis precomputed when the page was built: the
    // sliders work while the other walks are still being generated.
    let shipped = false;
    const { count, milliseconds } = await store.loadDemo(undefined, { onFirst: async (file) => {
      await showFile(file.id);
      const plan = store.demoPlan;
      shipped = await analysis.showShipped(plan, { dataKey: store.dataKey(plan), data: store.describeData(plan) });
    } });
    setStatus(shipped ? `Demo corpus (${count} walks) with its precomputed analysis: move the style sliders, or re-run it live in the Analyse tab`
      : `Demo corpus: ${count} synthetic walks generated in ${(milliseconds / 1000).toFixed(2)} s`);
  }
  document.body.dataset.session = restored ? 'restored' : 'new';
}

// The tour starts by itself on a first visit only (not over a restored session or a shared stimulus).
start().then(() => document.body.dataset.session === 'new' && tour.offer(), (error) => {
  setStatus(`The WebAssembly core failed to start: ${error.message}`);
  document.body.dataset.wasm = 'failed';
});
