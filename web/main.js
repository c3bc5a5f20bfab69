// Page wiring: files -> worker (parse, keep) -> file list; a chosen file -> stage.
import { WasmClient } from './wasm-client.js';
import { Viewer } from './viewer/viewer.js';
import { Stage } from './viewer/stage.js';
import { acceptFiles } from './file-drop.js';
import { FileList } from './panels/file-list.js';
import { wireAvatarControls } from './panels/avatar-controls.js';

const $ = (id) => document.getElementById(id);
const client = new WasmClient(new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }));
const stage = new Stage(new Viewer($('viewport')));
const avatar = wireAvatarControls(stage);

const files = [];
let nextFileId = 1;
const fileList = new FileList({
  table: $('file-table'),
  summary: $('file-summary'),
  onSelect: (id) => showFile(id),
  onToggle: (id, included) => {
    files.find((f) => f.id === id).included = included;
    fileList.render(files);
  },
});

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
}

async function loadFiles(dropped) {
  const bvh = dropped.filter((f) => /\.bvh$/i.test(f.name));
  const skipped = dropped.length - bvh.length;
  const problems = [];
  let firstGood = null;
  for (const [i, handle] of bvh.entries()) {
    setStatus(`Parsing ${handle.name} (${i + 1} of ${bvh.length})…`);
    const id = nextFileId++;
    const file = { id, name: handle.webkitRelativePath || handle.name, included: true, summary: null, diagnostics: [] };
    try {
      const result = await client.call('addFile', { id, name: file.name, text: await handle.text() });
      file.summary = result.summary;
      file.diagnostics = result.diagnostics;
    } catch (error) {
      file.diagnostics = [{ severity: 'error', text: `${file.name}: ${error.message}` }];
    }
    files.push(file);
    problems.push(...file.diagnostics.filter((d) => d.severity === 'error'));
    if (file.summary && firstGood === null) firstGood = id;
    fileList.render(files);
  }
  showErrors(problems);
  const loaded = bvh.length - problems.length;
  setStatus(`${loaded} of ${bvh.length} file${bvh.length === 1 ? '' : 's'} loaded` +
    (skipped ? `; ${skipped} non-BVH file${skipped === 1 ? '' : 's'} ignored` : ''));
  if (firstGood !== null) await showFile(firstGood);
}

acceptFiles({ zone: document.body, inputs: [$('file-input'), $('folder-input')], onFiles: loadFiles });
fileList.render(files);

client.call('init', { wasmBase: new URL('wasm/', document.baseURI).href }).then(
  () => {
    setStatus('Ready: drop BVH files or a folder');
    document.body.dataset.wasm = 'ready';
  },
  (error) => {
    setStatus(`The WebAssembly core failed to start: ${error.message}`);
    document.body.dataset.wasm = 'failed';
  },
);
