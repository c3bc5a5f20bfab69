// A compact binary form of the synthesis model (anechoic-lab-model JSON) for share links.
//
// Measured on a 5-style demo model (10 demo walks, 3 sources): 467 kB of JSON, 168 kB deflated;
// 91% of it are the per-style channel mean cycles (every BVH channel x 21 complex Fourier
// coefficients x 5 styles, full doubles) and the flexion calibrations. Those tables, and the
// sources' coefficients, become integers of a fixed step (style tables as differences from
// neutral, so channels a style leaves alone cost nothing; each row cut after its last non-zero
// coefficient, which drops the harmonics of small-amplitude channels), written as zig-zag
// varints. Everything else stays JSON with 6 significant digits. unpackModel gives back a model
// JSON that synthesizerFromJson reads.

// Steps: degrees (or file units for root positions) for the cycles and calibrations; source
// coefficients are unnormalised Fourier sums of unit-energy sources (tens), weighted by a / period.
// tail: the RMS (same units) of the top harmonics a row may drop. On the 5-style demo model these
// give a 15 kB link (224 kB for the deflated JSON) whose poses differ from the model's by at most
// 0.4 cm relative to the pelvis (0.2% of body height, under a pixel at 1280 x 720).
export const packSteps = { cycles: 0.01, sources: 0.001, tail: 0.05 };
const styleTables = ['channelCycles', 'flexionCalibration'];

const roundNumber = (v) => (Number.isInteger(v) ? v : Math.abs(v) < 1e-9 ? 0 : Number(v.toPrecision(6)));
const roundAll = (value) => (Array.isArray(value) ? value.map(roundAll)
  : value && typeof value === 'object' ? Object.fromEntries(Object.entries(value).map(([k, v]) => [k, roundAll(v)]))
    : typeof value === 'number' ? roundNumber(value) : value);

class IntWriter {
  constructor() { this.bytes = []; }
  write(v) {
    let z = v >= 0 ? 2 * v : -2 * v - 1;
    while (z >= 128) {
      this.bytes.push((z % 128) | 128);
      z = Math.floor(z / 128);
    }
    this.bytes.push(z);
  }
  // Rows of numbers at `step`, each cut after its last non-zero: [rows, then per row: length, values].
  // tail > 0: rows are interleaved complex Fourier coefficients (re, im per harmonic) of a series
  // Re c_0 + 2 Re sum c_k e^{ik...}; the top harmonics whose RMS contribution stays below `tail` are dropped.
  rows(table, step, minus = null, tail = 0) {
    this.write(table.length);
    table.forEach((row, r) => {
      const values = row.map((v, i) => v - (minus ? minus[r][i] : 0));
      let kept = values.length;
      for (let dropped = 0; kept >= 4; kept -= 2) {
        dropped += 2 * (values[kept - 2] ** 2 + values[kept - 1] ** 2);
        if (dropped > tail * tail) break;
      }
      const ints = values.map((v, i) => (i < kept ? Math.round(v / step) : 0));
      let length = ints.length;
      while (length > 0 && ints[length - 1] === 0) --length;
      this.write(row.length);
      this.write(length);
      for (let i = 0; i < length; ++i) this.write(ints[i]);
    });
  }
}

class IntReader {
  constructor(bytes, offset) { this.bytes = bytes; this.offset = offset; }
  read() {
    let z = 0;
    let scale = 1;
    for (;;) {
      if (this.offset >= this.bytes.length) throw new Error('the packed model ends early');
      const b = this.bytes[this.offset++];
      z += (b & 127) * scale;
      if (b < 128) break;
      scale *= 128;
    }
    return z % 2 === 0 ? z / 2 : -(z + 1) / 2;
  }
  rows(step, plus = null) {
    return Array.from({ length: this.read() }, (_, r) => {
      const width = this.read();
      const length = this.read();
      const row = new Array(width).fill(0);
      for (let i = 0; i < length; ++i) row[i] = this.read() * step;
      return plus ? row.map((v, i) => v + plus[r][i]) : row;
    });
  }
}

function writeHeader(header) {
  const text = new TextEncoder().encode(JSON.stringify(header));
  const writer = new IntWriter();
  writer.write(text.length);
  return [Uint8Array.from(writer.bytes), text];
}

/** Model JSON text -> bytes (header JSON, then the integer tables). */
export function packModel(modelText, steps = packSteps) {
  const model = JSON.parse(modelText);
  const tables = new IntWriter();
  const neutral = model.perStyle[0];
  const perStyle = model.perStyle.map((style, k) => {
    const rest = { ...style };
    for (const key of styleTables) {
      tables.rows(style[key], steps.cycles, k === 0 ? null : neutral[key], steps.tail);
      delete rest[key];
    }
    return rest;
  });
  tables.rows(model.sources.coefficients, steps.sources);
  const { coefficients, ...sources } = model.sources;
  const header = roundAll({ ...model, perStyle, sources });
  header.packSteps = steps;
  const [length, text] = writeHeader(header);
  const out = new Uint8Array(length.length + text.length + tables.bytes.length);
  out.set(length, 0);
  out.set(text, length.length);
  out.set(tables.bytes, length.length + text.length);
  return out;
}

/** Bytes of packModel -> model JSON text for synthesizerFromJson. */
export function unpackModel(bytes) {
  const lengthReader = new IntReader(bytes, 0);
  const length = lengthReader.read();
  const start = lengthReader.offset;
  const header = JSON.parse(new TextDecoder().decode(bytes.subarray(start, start + length)));
  const reader = new IntReader(bytes, start + length);
  const { packSteps: steps, ...model } = header;
  const neutral = {};
  model.perStyle = model.perStyle.map((style, k) => {
    const full = { ...style };
    for (const key of styleTables) {
      full[key] = reader.rows(steps.cycles, k === 0 ? null : neutral[key]);
      if (k === 0) neutral[key] = full[key];
    }
    return full;
  });
  model.sources = { ...model.sources, coefficients: reader.rows(steps.sources) };
  if (reader.offset !== bytes.length) throw new Error('the packed model has bytes left over');
  return JSON.stringify(model);
}
