// The stimulus studio's worker: its own wasm module and one StimulusStudio (the core's stimulus
// stage, wasm/core/stimuli) for the model in use. Every number of a stimulus — frame times, dot
// positions, camera, projection, manipulations — is made here by the core; the page only draws the
// screen coordinates it is given. The handle is deleted when the model is replaced.
import { serve, loadModule, stimulusMethods } from '../worker-protocol.js';

let moduleReady = null;
let studio = null;
let modelSha256 = '';

function wasm() {
  if (!moduleReady) throw new Error('the stimulus worker was not initialised');
  return moduleReady;
}

function studioOrThrow() {
  if (!studio) throw new Error('no model for the stimuli yet: analyse the walks or load a model');
  return studio;
}

const handlers = {
  async init({ wasmBase }) {
    moduleReady ??= loadModule(wasmBase);
    const module = await moduleReady;
    return { appVersion: module.stimulusAppVersion() };
  },

  // A new model (its JSON text): the stimuli made so far are forgotten with the old one.
  async setModel({ text }) {
    const module = await wasm();
    const next = module.stimulusStudioFromJson(text);
    studio?.delete();
    studio = next;
    modelSha256 = module.sha256Hex(text);
    return { sha256: modelSha256 };
  },

  async count({ design }) {
    return { count: studioOrThrow().designCount(design) };
  },

  async expand({ design }) {
    return { stimuli: studioOrThrow().expand(design).map(({ id, parameters }) => ({ id, parameters: JSON.parse(parameters) })) };
  },

  // One stimulus of the design: its CSV (and BVH), hashes, timing and the screen coordinates to draw.
  async make({ design, index, bvh }) {
    const made = studioOrThrow().make(design, index, bvh);
    const transfer = [made.screen.buffer, made.kinds.buffer];
    if (made.body) transfer.push(made.body.positions.buffer);
    return { ...made, transfer };
  },

  // Forgets the stimuli made so far: the next manifest lists only those made after this.
  async reset() {
    studioOrThrow().reset();
    return {};
  },

  // manifest.json and manifest.csv of the stimuli made since `reset` (all made from `design`).
  async manifest({ design, modelFile }) {
    return studioOrThrow().manifest(design, modelFile, modelSha256);
  },

  // A manifest and its model file from someone else (untrusted): the core checks the manifest against
  // its own design, then the model's SHA-256 against the manifest's. Only when both pass does this
  // model replace the one in use; otherwise the error names why and nothing changes.
  async openManifest({ manifestText, modelText }) {
    const module = await wasm();
    const next = module.stimulusStudioFromJson(modelText);
    try {
      const promise = next.manifestPromise(manifestText);
      const sha256 = module.sha256Hex(modelText);
      if (sha256 !== promise.modelSha256) {
        throw new Error(`the model file is not the one this manifest was made with (its SHA-256 is ${sha256}, the manifest's ${promise.modelSha256})`);
      }
      studio?.delete();
      studio = next;
      modelSha256 = sha256;
      return { appVersion: promise.appVersion, modelSha256: sha256, ids: [...promise.ids], csvSha256: [...promise.csvSha256] };
    } catch (error) {
      next.delete();
      throw error;
    }
  },
};

serve(stimulusMethods, handlers);
