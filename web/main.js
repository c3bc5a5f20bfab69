// Page wiring only: the session worker, the file store, the stage and what it shows
// (presentation.js), and the panels, each given its root element.
import { WasmClient } from './wasm-client.js';
import { sessionMethods } from './worker-protocol.js';
import { Viewer } from './viewer/viewer.js';
import { Stage } from './viewer/stage.js';
import { Presentation } from './presentation.js';
import { acceptFiles, sortDropped } from './file-drop.js';
import { FileList } from './panels/file-list.js';
import { FileStore } from './file-store.js';
import { wireAvatarControls } from './panels/avatar-controls.js';
import { wireExportPanel } from './panels/export-panel.js';
import { wireTabs } from './panels/tabs.js';
import { wireAnalysis } from './panels/analysis-controller.js';
import { RoleEditor } from './panels/role-editor.js';
import { SynthesisPanel } from './panels/synthesis-panel.js';
import { wireCompare } from './panels/compare-panel.js';
import { BackgroundSweep } from './sweep.js';
import { readShareLink } from './exports/share-link.js';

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

const viewer = new Viewer($('viewport'));
const stage = new Stage(viewer);
const store = new FileStore(client, { onChange: renderFiles, onStatus: setStatus });
const avatar = wireAvatarControls(stage, {
  panel: $('avatar-panel'), transport: $('transport'),
  onPointJoints: (names) => store.setView({ pointJoints: names }),
});
const presentation = new Presentation({ stage, avatar, info: $('motion-info'), dropHint: $('drop-hint'),
  exportPanel: wireExportPanel($('export-panel'), { stage, viewer, currentName: () => presentation.name, setStatus }) });

const fileList = new FileList({
  table: $('file-table'),
  summary: $('file-summary'),
  onSelect: (id) => showFile(id),
  onToggle: (id, included) => store.setIncluded(id, included),
  onStyle: (id, style) => store.setStyle(id, style),
  onMapRoles: (id) => roleEditor.open(store.byId(id)),
});
const roleEditor = new RoleEditor($('role-dialog'), (id, edits) => store.setRoleEdits(id, edits));
presentation.addEventListener('shown', ({ detail }) => {
  const selected = detail.kind === 'file' ? detail.fileId : null;
  if (fileList.selectedId !== selected) fileList.select(selected);
});

function renderFiles() {
  fileList.render(store.files);
  $('demo-banner').hidden = !store.demo;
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
  const before = store.files.length;
  const problems = [...(await store.addFiles(bvh)), ...refused];
  showErrors(problems);
  const added = store.files.slice(before).filter((f) => f.summary);
  setStatus(`${added.length} of ${bvh.length} file${bvh.length === 1 ? '' : 's'} loaded` +
    (ignored ? `; ${ignored} non-BVH file${ignored === 1 ? '' : 's'} ignored` : ''));
  if (added.length) await showFile(added[0].id);
}

acceptFiles({ zone: document.body, inputs: [$('file-input'), $('folder-input')], onFiles: addFiles });

$('use-own').addEventListener('click', async () => {
  await store.removeDemo();
  presentation.clear();
  $('file-input').click();
});

$('clear-session').addEventListener('click', async () => {
  await store.clear();
  presentation.clear();
  $('errors').replaceChildren();
  setStatus('Session cleared: drop BVH files or a folder');
});

const tabs = wireTabs(document.querySelector('.tabs'));
const synthesis = new SynthesisPanel($('synthesis-panel'), $('model-sharing'), { getClient, presentation, setStatus, showErrors });
const compare = wireCompare($('compare-panel'), { getClient, present: (shown) => presentation.show(shown), setStatus });
const sweep = new BackgroundSweep({ wasmBase });

const analysis = wireAnalysis($('analysis-panel'), {
  emotionsRoot: $('emotions-panel'),
  getClient,
  store,
  onResult: async (result, settings) => {
    if (!result.cancelled) sweep.run(analysis.results, client, settings);
    compare.setTrials(result, settings);
    if (result.model) {
      await synthesis.useModel(result.model);
      const { text } = await client.call('modelJson');
      store.setResults({ settings, summary: result, modelText: text });
    } else {
      if (!result.cancelled) synthesis.setEmptyReason(`No synthesis model: ${result.synthesisReason || result.emotionReason}`);
      store.setResults({ settings, summary: result, modelText: null });
    }
  },
  otherRunButtons: [synthesis.analyseButton],
  restartWorker: async () => {
    client.terminate();
    client = newClient();
    await client.call('init', { wasmBase });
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
      analysis.writeSettings(store.results.settings);
      store.setGaitOptions({ useLoopingClips: $('set-loops').checked });
      analysis.showResults(store.results.summary, store.results.settings);
      if (store.results.modelText) await synthesis.useModel((await client.call('loadModel', { text: store.results.modelText })).model);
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
