// A share link: the URL fragment holds the slider values, the view settings and the synthesis
// model itself, packed (model-pack.js) and deflated. Nothing goes to a server: the fragment
// never leaves the browser. Version 3 packs the model to the precision the stimulus needs
// (model-pack-v3.js); version 2 links (fixed steps, model-pack.js) and version 1 links (the
// model's JSON deflated) still open.
import { deflateSync, inflateSync, strToU8, strFromU8 } from 'fflate';
import { unpackModel } from './model-pack.js';
import { packModelV3, unpackModelV3 } from './model-pack-v3.js';

const prefix = '#share=';
const version = 3;
const readable = 'this app reads versions 1 to 3';

function toBase64Url(bytes) {
  let binary = '';
  for (let i = 0; i < bytes.length; i += 0x8000) binary += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(binary).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  const binary = atob(text.replace(/-/g, '+').replace(/_/g, '/'));
  return Uint8Array.from(binary, (c) => c.charCodeAt(0));
}

/** {model: JSON text, styles: {name: value}, view: {...}} -> a full URL of this page. */
export function makeShareLink({ model, ...state }, base = location.href) {
  // [version byte][state JSON length, 4 bytes][state JSON][packed model] (as in version 2)
  const head = strToU8(JSON.stringify(state));
  const packed = packModelV3(model);
  const bytes = new Uint8Array(5 + head.length + packed.length);
  bytes[0] = version;
  new DataView(bytes.buffer).setUint32(1, head.length);
  bytes.set(head, 5);
  bytes.set(packed, 5 + head.length);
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
  if (bytes[0] !== 2 && bytes[0] !== version) throw new Error(`the share link is of version ${bytes[0]}; ${readable}`);
  try {
    const length = new DataView(bytes.buffer, bytes.byteOffset).getUint32(1);
    const state = JSON.parse(strFromU8(bytes.subarray(5, 5 + length)));
    const packed = bytes.subarray(5 + length);
    return { ...state, model: bytes[0] === 2 ? unpackModel(packed) : unpackModelV3(packed) };
  } catch {
    throw new Error('the share link is damaged (it may have been cut short when copied)');
  }
}
