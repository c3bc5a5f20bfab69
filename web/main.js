// Page wiring: files -> worker (parse) -> skeleton figure in the viewer, with playback controls.
import { WasmClient } from './wasm-client.js';
import { Viewer } from './viewer.js';
import { SkeletonFigure } from './skeleton-figure.js';
import { Playback } from './playback.js';
import { acceptFiles } from './file-drop.js';

const $ = (id) => document.getElementById(id);
const ui = {
  canvas: $('viewport'), zone: $('drop-zone'), input: $('file-input'), hint: $('drop-hint'),
  status: $('status'), errors: $('errors'), play: $('play'), scrubber: $('scrubber'),
  frameLabel: $('frame-label'), info: $('motion-info'),
};

const client = new WasmClient(new Worker(new URL('./worker.js', import.meta.url), { type: 'module' }));
const viewer = new Viewer(ui.canvas);
let figure = null;
let playback = null;

function setStatus(text) {
  ui.status.textContent = text;
}

function showDiagnostics(diagnostics) {
  for (const d of diagnostics) {
    const item = document.createElement('li');
    item.className = d.severity;
    item.textContent = d.text; // names and messages are text, never HTML
    ui.errors.append(item);
  }
}

function showMotion(name, motion) {
  if (figure) {
    viewer.scene.remove(figure.group);
    figure.dispose();
  }
  figure = new SkeletonFigure(motion);
  viewer.scene.add(figure.group);
  const { min, max } = figure.bounds();
  viewer.frame(min, max);
  playback = new Playback(motion.frameCount, motion.frameTime);
  ui.hint.hidden = true;
  ui.scrubber.max = String(motion.frameCount - 1);
  ui.scrubber.disabled = false;
  ui.play.disabled = false;
  setPlaying(true);
  const seconds = motion.frameCount * motion.frameTime;
  ui.info.textContent = `${name}: ${motion.jointNames.length} joints, ${motion.frameCount} frames, ` +
    `${(1 / motion.frameTime).toFixed(2)} fps, ${seconds.toFixed(2)} s`;
  document.body.dataset.loaded = name;
}

function setPlaying(playing) {
  if (!playback) return;
  playback.playing = playing;
  ui.play.textContent = playing ? 'Pause' : 'Play';
  ui.play.setAttribute('aria-pressed', String(playing));
}

async function loadFiles(files) {
  ui.errors.replaceChildren();
  for (const file of files) {
    setStatus(`Parsing ${file.name}…`);
    try {
      const result = await client.call('parseBvh', { name: file.name, text: await file.text() });
      showDiagnostics(result.diagnostics);
      if (result.motion) {
        showMotion(file.name, result.motion);
        setStatus(`Loaded ${file.name}`);
      } else {
        setStatus(`${file.name} could not be loaded`);
      }
    } catch (error) {
      showDiagnostics([{ severity: 'error', text: `${file.name}: ${error.message}` }]);
      setStatus(`${file.name} could not be loaded`);
    }
  }
}

viewer.onFrame = (time) => {
  if (!figure || !playback) return;
  const frame = playback.tick(time);
  figure.showFrame(frame);
  if (ui.scrubber.value !== String(frame)) ui.scrubber.value = String(frame);
  ui.frameLabel.textContent = `${frame + 1} / ${playback.frameCount}`;
};

ui.play.addEventListener('click', () => setPlaying(!playback.playing));
ui.scrubber.addEventListener('input', () => {
  setPlaying(false);
  playback.seek(Number(ui.scrubber.value));
});
acceptFiles({ zone: ui.zone, input: ui.input, onFiles: loadFiles });

client.call('init', { wasmBase: new URL('wasm/', document.baseURI).href }).then(
  () => {
    setStatus('Ready: drop a BVH file');
    document.body.dataset.wasm = 'ready';
  },
  (error) => {
    setStatus(`The WebAssembly core failed to start: ${error.message}`);
    document.body.dataset.wasm = 'failed';
  },
);
