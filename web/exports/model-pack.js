// A compact binary form of the synthesis model (anechoic-lab-model JSON) for share links.
//
// Measured on a 5-style demo model (10 demo walks, 3 sources): 467 kB of JSON, 168 kB deflated;
// 91% of it are the per-style channel mean cycles (every BVH channel x 21 complex Fourier
// coefficients x 5 styles, full doubles) and the flexion calibrations. Those tables, and the
// sources' coefficients, become integers of a fixed step (style tables as differences from
// neutral, so channels a style leaves alone cost nothing; each row cut after its last non-zero
// coefficient, which drops the harmonics of small-amplitude channels), written as zig-zag
// varints. Everything else stays JSON with 6 significant digits. unpackModel gives back a model
// JSON that synthesizerFromJson reads. Version 2 of the share link (version 3: model-pack-v3.js).

import { IntWriter, concatBytes, splitHeader } from './varint.js';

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

// Rows of numbers at `step` (minus a reference table), each quantised by quantiseSeries:
// [rows, then per row: width, length, values].
function writeRows(writer, table, step, minus = null, tail = 0) {
  writer.write(table.length);
  table.forEach((row, r) => writer.series(row.map((v, i) => v - (minus ? minus[r][i] : 0)), step, tail));
}

function readRows(reader, step, plus = null) {
  return Array.from({ length: reader.count() }, (_, r) => {
    const row = reader.series(step);
    return plus ? row.map((v, i) => v + plus[r][i]) : row;
  });
}

/** Model JSON text -> bytes (header JSON, then the integer tables). */
export function packModel(modelText, steps = packSteps) {
  const model = JSON.parse(modelText);
  const tables = new IntWriter();
  const neutral = model.perStyle[0];
  const perStyle = model.perStyle.map((style, k) => {
    const rest = { ...style };
    for (const key of styleTables) {
      writeRows(tables, style[key], steps.cycles, k === 0 ? null : neutral[key], steps.tail);
      delete rest[key];
    }
    return rest;
  });
  writeRows(tables, model.sources.coefficients, steps.sources);
  const { coefficients: _packed, ...sources } = model.sources;
  const header = roundAll({ ...model, perStyle, sources });
  header.packSteps = steps;
  return concatBytes(header, Uint8Array.from(tables.bytes));
}

/** Bytes of packModel -> model JSON text for synthesizerFromJson. */
export function unpackModel(bytes) {
  const [header, reader] = splitHeader(bytes);
  const { packSteps: steps, ...model } = header;
  const neutral = {};
  model.perStyle = model.perStyle.map((style, k) => {
    const full = { ...style };
    for (const key of styleTables) {
      full[key] = readRows(reader, steps.cycles, k === 0 ? null : neutral[key]);
      if (k === 0) neutral[key] = full[key];
    }
    return full;
  });
  model.sources = { ...model.sources, coefficients: readRows(reader, steps.sources) };
  if (reader.offset !== bytes.length) throw new Error('the packed model has bytes left over');
  return JSON.stringify(model);
}
