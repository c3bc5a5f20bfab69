// A share link: the URL fragment holds the slider values, the view settings and the synthesis
// model itself, packed (model-pack.js) and deflated. Nothing goes to a server: the fragment
// never leaves the browser. Version 3 packs the model to the precision the stimulus needs
// (model-pack-v3.js); version 4 adds the foot lock's effect on the shared walk (the sender's
// Synthesizer.lockEffect, which the receiver's shareLock uses in place of its own lock: the lock's
// stance decisions are thresholds of the model, which the packing moves; docs/synthesis.md, "The
// lock and share links"). Versions 1 to 3 still open.
import { deflateSync, inflateSync, strToU8, strFromU8 } from 'fflate';
import { unpackModel } from './model-pack.js';
import { packModelV3, unpackModelV3 } from './model-pack-v3.js';
import { IntReader, IntWriter, maxTableValues } from './varint.js';

const prefix = '#share=';
const version = 4;
const readable = 'this app reads versions 1 to 4';
// The lock effect's step (degrees): 0.02 degrees at the hip move the foot of a 1.7 m body by 0.03 cm.
const lockStep = 0.02;

function toBase64Url(bytes) {
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  const binary = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  return Uint8Array.from(binary, (c) => c.charCodeAt(0));
}

// The lock effect ({rows, cols, data} row-major) as integers of lockStep, each column's second
// differences along the cycle (the effect is smooth, so they are small): 1.7 k bytes deflated on
// the demo model, where first differences took 2.8 k.
function packLock({ rows, cols, data }) {
  const out = new IntWriter();
  out.write(rows);
  out.write(cols);
  for (let c = 0; c < cols; ++c) {
    let last = 0, slope = 0;
    for (let r = 0; r < rows; ++r) {
      const q = Math.round(data[r * cols + c] / lockStep);
      out.write(q - last - slope);
      slope = q - last;
      last = q;
    }
  }
  return Uint8Array.from(out.bytes);
}

function unpackLock(bytes) {
  const reader = new IntReader(bytes);
  const rows = reader.read(), cols = reader.read();
  if (!(rows >= 0 && cols >= 0 && rows * cols <= Math.min(maxTableValues, bytes.length))) throw new Error('damaged lock table');
  const data = new Float64Array(rows * cols);
  for (let c = 0; c < cols; ++c) {
    let q = 0, slope = 0;
    for (let r = 0; r < rows; ++r) {
      slope += reader.read();
      q += slope;
      data[r * cols + c] = q * lockStep;
    }
  }
  if (!reader.done()) throw new Error('damaged lock table');
  return { rows, cols, data };
}

/** {model: JSON text, styles: {name: value}, view: {...}, lock: the sender's lockEffect for styles (optional)} -> a full URL of this page. */
export function makeShareLink({ model, lock = null, ...state }, base = location.href) {
  // [version byte][state JSON length, 4 bytes][state JSON][packed model length, 4 bytes][packed model][lock]
  const head = strToU8(JSON.stringify(state));
  const packed = packModelV3(model);
  const locked = lock && lock.rows > 0 ? packLock(lock) : new Uint8Array(0);
  const bytes = new Uint8Array(9 + head.length + packed.length + locked.length);
  bytes[0] = version;
  const view = new DataView(bytes.buffer);
  view.setUint32(1, head.length);
  bytes.set(head, 5);
  view.setUint32(5 + head.length, packed.length);
  bytes.set(packed, 9 + head.length);
  bytes.set(locked, 9 + head.length + packed.length);
  return `${base.replace(/#.*$/, '')}${prefix}${toBase64Url(deflateSync(bytes, { level: 9 }))}`;
}

/** The state ({model: JSON text, styles, view}) in this page's fragment, null when there is none; throws with a reason when it is broken. */
export function readShareLink(hash = location.hash) {
  if (!hash.startsWith(prefix)) return null;
  let bytes;
  try {
    bytes = inflateSync(fromBase64Url(hash.slice(prefix.length)));
  } catch {
    throw new Error('the share link is damaged (it may have been cut short when copied)');
  }
  // Version 1: the whole state as deflated JSON text (it starts with '{').
  if (bytes[0] === '{'.charCodeAt(0)) {
    let state;
    try {
      state = JSON.parse(strFromU8(bytes));
    } catch {
      throw new Error('the share link is damaged (it may have been cut short when copied)');
    }
    if (state?.v !== 1) throw new Error(`the share link is of version ${state?.v}; ${readable}`);
    if (typeof state.model !== 'string') throw new Error('the share link is damaged (it holds no model)');
    return state;
  }
  if (bytes[0] < 2 || bytes[0] > version) throw new Error(`the share link is of version ${bytes[0]}; ${readable}`);
  try {
    const view = new DataView(bytes.buffer, bytes.byteOffset);
    const length = view.getUint32(1);
    const state = JSON.parse(strFromU8(bytes.subarray(5, 5 + length)));
    if (bytes[0] === 2) return { ...state, model: unpackModel(bytes.subarray(5 + length)) };
    if (bytes[0] === 3) return { ...state, model: unpackModelV3(bytes.subarray(5 + length)) };
    const end = 9 + length + view.getUint32(5 + length);
    if (end > bytes.length) throw new Error('damaged');
    const lock = end < bytes.length ? unpackLock(bytes.subarray(end)) : null;
    return { ...state, model: unpackModelV3(bytes.subarray(9 + length, end)), lock };
  } catch {
    throw new Error('the share link is damaged (it may have been cut short when copied)');
  }
}
