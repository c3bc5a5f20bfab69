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
import { wireAnalysis } from './panels/analysis-controller.js';
import { RoleEditor } from './panels/role-editor.js';

const $ = (id) => document.getElementById(id);
const wasmBase = new URL('wasm/', document.baseURI).href;
const newClient = () => new WasmClient(new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }));
let client = newClient();
const viewer = new Viewer($('viewport'));
const stage = new Stage(viewer);
const avatar = wireAvatarControls(stage);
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

async function showFile(id) {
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

wireTabs(document.querySelector('.tabs'));
wireAnalysis({
  getClient: () => client,
  store,
  setStatus,
  restartWorker: async () => {
    client.terminate();
    client = newClient();
    await client.call('init', { wasmBase });
    await store.reattach(client);
  },
});

async function start() {
  await client.call('init', { wasmBase });
  document.body.dataset.wasm = 'ready';
  let restored = false;
  try {
    restored = await store.restore();
  } catch (error) {
    setStatus(`Could not restore the last session: ${error.message}`);
  }
  if (restored) {
    await showFirstUsable(store.shown);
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
