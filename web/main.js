// Page wiring: files -> worker (parse, keep) -> file list; a chosen file -> stage.
import { WasmClient } from './wasm-client.js';
import { Viewer } from './viewer/viewer.js';
import { Stage } from './viewer/stage.js';
import { acceptFiles } from './file-drop.js';
import { FileList } from './panels/file-list.js';
import { wireAvatarControls } from './panels/avatar-controls.js';
import { wireExportPanel } from './panels/export-panel.js';
import { loadSession, saveSession, clearSession } from './session-store.js';

const $ = (id) => document.getElementById(id);
const client = new WasmClient(new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }));
const viewer = new Viewer($('viewport'));
const stage = new Stage(viewer);
const avatar = wireAvatarControls(stage);
let shownName = 'walk';
const exports = wireExportPanel({ stage, viewer, currentName: () => shownName, setStatus });

const files = [];
let nextFileId = 1;
const fileList = new FileList({
  table: $('file-table'),
  summary: $('file-summary'),
  onSelect: (id) => showFile(id),
  onToggle: (id, included) => {
    files.find((f) => f.id === id).included = included;
    fileList.render(files);
    persist();
  },
});

// Saved after every change; a reload re-parses the saved texts in the worker.
function persist() {
  saveSession({
    files: files.map(({ name, text, included }) => ({ name, text, included })),
    shown: files.find((f) => f.id === fileList.selectedId)?.name ?? null,
  }).catch((error) => setStatus(`Could not save the session: ${error.message}`));
}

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

async function showFile(id) {
  const file = files.find((f) => f.id === id);
  const { skeleton, motion } = await client.call('motionForViewer', { id });
  stage.setActors([{ skeleton, motion }]);
  avatar.motionChanged();
  fileList.select(id);
  $('drop-hint').hidden = true;
  const s = file.summary;
  $('motion-info').textContent = `${file.name}: ${s.jointCount} joints, ${s.frameCount} frames, ` +
    `${(1 / s.frameTime).toFixed(2)} fps, ${(s.frameCount * s.frameTime).toFixed(2)} s`;
  document.body.dataset.loaded = file.name;
  shownName = file.name;
  exports.enable(true);
  persist();
}

/** sources: [{name, text(): Promise<string>, included?}] — dropped File objects or saved entries. */
async function loadFiles(dropped, { show = null } = {}) {
  const bvh = dropped.filter((f) => /\.bvh$/i.test(f.name));
  const skipped = dropped.length - bvh.length;
  const problems = [];
  let firstGood = null;
  for (const [i, handle] of bvh.entries()) {
    setStatus(`Parsing ${handle.name} (${i + 1} of ${bvh.length})…`);
    const id = nextFileId++;
    const name = handle.webkitRelativePath || handle.name;
    const file = { id, name, text: '', included: handle.included ?? true, summary: null, diagnostics: [] };
    try {
      file.text = await handle.text();
      const result = await client.call('addFile', { id, name: file.name, text: file.text });
      file.summary = result.summary;
      file.diagnostics = result.diagnostics;
    } catch (error) {
      file.diagnostics = [{ severity: 'error', text: `${file.name}: ${error.message}` }];
    }
    files.push(file);
    problems.push(...file.diagnostics.filter((d) => d.severity === 'error'));
    if (file.summary && (firstGood === null || name === show)) firstGood = id;
    fileList.render(files);
  }
  persist();
  showErrors(problems);
  const loaded = bvh.length - problems.length;
  setStatus(`${loaded} of ${bvh.length} file${bvh.length === 1 ? '' : 's'} loaded` +
    (skipped ? `; ${skipped} non-BVH file${skipped === 1 ? '' : 's'} ignored` : ''));
  if (firstGood !== null) await showFile(firstGood);
}

acceptFiles({ zone: document.body, inputs: [$('file-input'), $('folder-input')], onFiles: loadFiles });
fileList.render(files);

$('clear-session').addEventListener('click', async () => {
  await clearSession();
  await client.call('clearFiles');
  files.length = 0;
  fileList.render(files);
  stage.setActors([]);
  exports.enable(false);
  $('drop-hint').hidden = false;
  $('motion-info').textContent = '';
  $('errors').replaceChildren();
  delete document.body.dataset.loaded;
  setStatus('Session cleared');
});

async function restoreSession() {
  const session = await loadSession();
  if (!session?.files?.length) return false;
  const saved = session.files.map(({ name, text, included }) => ({ name, included, text: async () => text }));
  await loadFiles(saved, { show: session.shown });
  return true;
}

client.call('init', { wasmBase: new URL('wasm/', document.baseURI).href }).then(
  async () => {
    document.body.dataset.wasm = 'ready';
    const restored = await restoreSession().catch((error) => {
      setStatus(`Could not restore the last session: ${error.message}`);
      return false;
    });
    if (!restored) setStatus('Ready: drop BVH files or a folder');
    document.body.dataset.session = restored ? 'restored' : 'new';
  },
  (error) => {
    setStatus(`The WebAssembly core failed to start: ${error.message}`);
    document.body.dataset.wasm = 'failed';
  },
);
