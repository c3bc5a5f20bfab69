// Integers as zig-zag varints (7 bits a byte), the number tables of the packed models.
export class IntWriter {
  constructor() { this.bytes = []; }
  write(v) {
    let z = v >= 0 ? 2 * v : -2 * v - 1;
    while (z >= 128) {
      this.bytes.push((z % 128) | 128);
      z = Math.floor(z / 128);
    }
    this.bytes.push(z);
  }
  /** Numbers at `step`: count, then the integers. */
  values(values, step) {
    this.write(values.length);
    for (const v of values) this.write(Math.round(v / step));
  }
  /** A series quantised by quantiseSeries: width, kept length, the integers. */
  series(row, step, tail = step) {
    const ints = quantiseSeries(row, step, tail);
    this.write(row.length);
    this.write(ints.length);
    for (const v of ints) this.write(v);
  }
  /** Rows quantised by quantiseSeries as a block: the widths and kept lengths, then the integers
   *  harmonic by harmonic across the rows. */
  seriesTable(table, widths) {
    this.write(table.length);
    table.forEach((ints, r) => { this.write(widths[r]); this.write(ints.length); });
    const longest = Math.max(0, ...table.map((t) => t.length));
    for (let i = 0; i < longest; ++i) for (const ints of table) if (i < ints.length) this.write(ints[i]);
  }
}

/** Interleaved complex Fourier coefficients (re, im per harmonic) of Re c_0 + 2 Re sum c_k e^{ik..}
 *  as integers of `step`: the top harmonics whose RMS contribution stays under `tail` are dropped,
 *  then trailing zeros. */
export function quantiseSeries(row, step, tail = step) {
  let kept = row.length;
  for (let dropped = 0; kept >= 4; kept -= 2) {
    dropped += 2 * (row[kept - 2] ** 2 + row[kept - 1] ** 2);
    if (dropped > tail * tail) break;
  }
  const ints = row.slice(0, kept).map((v) => Math.round(v / step));
  while (ints.length > 0 && ints[ints.length - 1] === 0) ints.pop();
  return ints;
}

// A link is untrusted: every count is at most the bytes left (each counted item takes at least one
// byte), and the zero-filled rows of a reader add up to at most maxTableValues, so a crafted link
// is refused as damaged instead of allocating gigabytes or looping for hours (found by
// tests/fuzz/fuzz_share_link.mjs: a row width of 2^30 ran the tab out of memory).
export const maxTableValues = 8_000_000;
const damaged = () => new Error('the packed model has a damaged table');

export class IntReader {
  constructor(bytes, offset = 0) { this.bytes = bytes; this.offset = offset; this.allocated = 0; }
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
  /** A count of items still to read: 0 .. the bytes left. */
  count() {
    const n = this.read();
    if (n < 0 || n > this.bytes.length - this.offset) throw damaged();
    return n;
  }
  #row(width) {
    if (!Number.isSafeInteger(width) || width < 0) throw damaged();
    this.allocated += width;
    if (this.allocated > maxTableValues) throw damaged();
    return new Array(width).fill(0);
  }
  values(step) {
    return Array.from({ length: this.count() }, () => this.read() * step);
  }
  series(step) {
    const width = this.read();
    const length = this.read();
    if (length < 0 || length > width) throw damaged();
    const row = this.#row(width);
    for (let i = 0; i < length; ++i) row[i] = this.read() * step;
    return row;
  }
  seriesTable(steps) {
    const count = this.read();
    if (count !== steps.length) throw damaged();
    const shape = steps.map(() => [this.read(), this.read()]);
    const rows = shape.map(([width, length]) => {
      if (length < 0 || length > width) throw damaged();
      return this.#row(width);
    });
    const longest = Math.max(0, ...shape.map(([, length]) => length));
    for (let i = 0; i < longest; ++i) rows.forEach((row, r) => { if (i < shape[r][1]) row[i] = this.read() * steps[r]; });
    return rows;
  }
  done() { return this.offset === this.bytes.length; }
}

/** [varint length of the header JSON][header JSON][table bytes]. */
export function concatBytes(header, tableBytes) {
  const text = new TextEncoder().encode(JSON.stringify(header));
  const length = new IntWriter();
  length.write(text.length);
  const out = new Uint8Array(length.bytes.length + text.length + tableBytes.length);
  out.set(length.bytes, 0);
  out.set(text, length.bytes.length);
  out.set(tableBytes, length.bytes.length + text.length);
  return out;
}

/** The header object and a reader at the start of the tables. */
export function splitHeader(bytes) {
  const reader = new IntReader(bytes, 0);
  const length = reader.read();
  const header = JSON.parse(new TextDecoder().decode(bytes.subarray(reader.offset, reader.offset + length)));
  return [header, new IntReader(bytes, reader.offset + length)];
}
