// Small readers of the two video containers the stimulus studio writes, so tests can count frames
// and read their times from the file itself (independently of the muxer that wrote it).
//   readWebm(bytes) -> {codec, timecodeScaleNs, durationMs, defaultDurationNs, frames: [{ms, key}], tags: {NAME: text}}
//   readMp4(bytes)  -> {codec, timescale, durationUnits, samples, deltas: [[count, delta]], syncSamples, comment}

// EBML: an element is [id vint, marker kept][size vint, marker removed][payload].
function vint(bytes, at, keepMarker) {
  const first = bytes[at];
  let length = 1;
  while (length <= 8 && !(first & (0x80 >> (length - 1)))) length++;
  if (length > 8) throw new Error(`bad EBML length byte at ${at}`);
  let value = keepMarker ? first : first & (0xff >> length);
  let allOnes = value === (0xff >> length);
  for (let i = 1; i < length; i++) {
    value = value * 256 + bytes[at + i];
    allOnes &&= bytes[at + i] === 0xff;
  }
  return { value, length, unknown: !keepMarker && allOnes };
}

const uint = (bytes, at, n) => { let v = 0; for (let i = 0; i < n; i++) v = v * 256 + bytes[at + i]; return v; };
const text = (bytes, at, n) => new TextDecoder().decode(bytes.subarray(at, at + n)).replace(/\0+$/, '');
function float(bytes, at, n) {
  const view = new DataView(bytes.buffer, bytes.byteOffset + at, n);
  return n === 4 ? view.getFloat32(0) : view.getFloat64(0);
}

const ebmlMasters = new Set([0x18538067, 0x1549a966, 0x1654ae6b, 0xae, 0x1f43b675, 0xa0, 0x1254c367, 0x7373, 0x67c8]);

export function readWebm(input) {
  const bytes = input instanceof Uint8Array ? input : new Uint8Array(input);
  const out = { codec: null, timecodeScaleNs: 1e6, durationMs: null, defaultDurationNs: null, frames: [], tags: {} };
  let clusterTime = 0;
  let tagName = null;
  const walk = (start, end) => {
    let at = start;
    while (at < end) {
      const id = vint(bytes, at, true);
      const size = vint(bytes, at + id.length, false);
      const body = at + id.length + size.length;
      const stop = size.unknown ? end : body + size.value;
      switch (id.value) {
        case 0x2ad7b1: out.timecodeScaleNs = uint(bytes, body, size.value); break;
        case 0x4489: out.durationMs = float(bytes, body, size.value); break;
        case 0x86: out.codec = text(bytes, body, size.value); break;
        case 0x23e383: out.defaultDurationNs = uint(bytes, body, size.value); break;
        case 0xe7: clusterTime = uint(bytes, body, size.value); break;
        case 0x45a3: tagName = text(bytes, body, size.value); break;
        case 0x4487: out.tags[tagName] = text(bytes, body, size.value); break;
        case 0xa3: case 0xa1: {
          const track = vint(bytes, body, false);
          const relative = new DataView(bytes.buffer, bytes.byteOffset + body + track.length, 2).getInt16(0);
          const flags = bytes[body + track.length + 2];
          out.frames.push({ ms: ((clusterTime + relative) * out.timecodeScaleNs) / 1e6, key: id.value === 0xa3 && Boolean(flags & 0x80) });
          break;
        }
        default: if (ebmlMasters.has(id.value)) walk(body, stop);
      }
      at = stop;
    }
  };
  const header = vint(bytes, 0, true);
  if (header.value !== 0x1a45dfa3) throw new Error('not an EBML (WebM) file');
  walk(0, bytes.length);
  return out;
}

// ISO BMFF: a box is [size u32][type 4cc][payload], size 1 = a 64-bit size follows.
const mp4Containers = new Set(['moov', 'trak', 'mdia', 'minf', 'stbl', 'udta', 'ilst', '\u00a9cmt']);

export function readMp4(input) {
  const bytes = input instanceof Uint8Array ? input : new Uint8Array(input);
  const out = { codec: null, timescale: null, durationUnits: null, samples: null, deltas: [], syncSamples: null, comment: null };
  const walk = (start, end, parent) => {
    let at = start;
    while (at + 8 <= end) {
      let size = uint(bytes, at, 4);
      const type = text(bytes, at + 4, 4);
      let body = at + 8;
      if (size === 1) { size = uint(bytes, at + 8, 8); body += 8; }
      if (size === 0) size = end - at;
      const stop = at + size;
      if (type === 'mdhd') {
        const v1 = bytes[body] === 1;
        out.timescale = uint(bytes, body + (v1 ? 20 : 12), 4);
        out.durationUnits = uint(bytes, body + (v1 ? 24 : 16), v1 ? 8 : 4);
      } else if (type === 'stsd') out.codec = text(bytes, body + 12, 4);
      else if (type === 'stts') {
        for (let i = 0, n = uint(bytes, body + 4, 4); i < n; i++) out.deltas.push([uint(bytes, body + 8 + 8 * i, 4), uint(bytes, body + 12 + 8 * i, 4)]);
      } else if (type === 'stsz') out.samples = uint(bytes, body + 8, 4);
      else if (type === 'stss') out.syncSamples = uint(bytes, body + 4, 4);
      else if (type === 'meta') walk(body + 4, stop, type);
      else if (type === 'data' && parent === '\u00a9cmt') out.comment = text(bytes, body + 8, stop - body - 8);
      else if (mp4Containers.has(type)) walk(body, stop, type);
      at = stop;
    }
  };
  walk(0, bytes.length, null);
  if (out.samples === null) throw new Error('no sample table (stsz) in the MP4 file');
  return out;
}
