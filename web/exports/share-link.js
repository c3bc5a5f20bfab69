// A share link: the URL fragment holds the slider values, the view settings and, deflated,
// the synthesis model itself. Nothing goes to a server: the fragment never leaves the browser.
import { deflateSync, inflateSync, strToU8, strFromU8 } from 'fflate';

const prefix = '#share=';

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
export function makeShareLink(state, base = location.href) {
  const packed = toBase64Url(deflateSync(strToU8(JSON.stringify({ v: 1, ...state })), { level: 9 }));
  return `${base.replace(/#.*$/, '')}${prefix}${packed}`;
}

/** The state in this page's fragment, null when there is none; throws with a reason when it is broken. */
export function readShareLink(hash = location.hash) {
  if (!hash.startsWith(prefix)) return null;
  let state;
  try {
    state = JSON.parse(strFromU8(inflateSync(fromBase64Url(hash.slice(prefix.length)))));
  } catch {
    throw new Error('the share link is damaged (it may have been cut short when copied)');
  }
  if (state.v !== 1) throw new Error(`the share link is of version ${state.v}; this app reads version 1`);
  return state;
}
