// Share link version 3: the synthesis model (anechoic-lab-model JSON) packed to the precision the
// stimulus needs, not to a fixed step. The budget is a pose error in cm of a 1.7 m body (relative to
// the pelvis); every table gets a step that spends a fraction of it:
//   - a rotation channel's step (degrees) is the budget over the lever below its joint (the longest
//     bone path from the joint to a point it moves), so a wrist twist is stored coarser than a hip;
//     root position channels get the budget in file units;
//   - a modelled flexion's calibration and mean take the lever of the joint it turns; the sources,
//     weights (a_0, C, and each style's own) and delays take the step that moves the flexion of
//     the longest lever by the budget share, through the largest weight and the steepest source;
//   - style tables are differences from neutral (a channel a style leaves alone costs nothing), and
//     each Fourier row drops the top harmonics whose RMS stays under its tail (a share of the
//     budget too; a style difference below it is dropped whole);
//   - the reference frames of the modelled DoFs are rotations, stored as quaternions.
//   - right-side rows are residuals from the mirrored left side (see mirrorPartners below).
// Measured (node tests/js/share-link-measure.mjs): the 65-walk demo model 6.5 k characters of link
// (10.7 k in version 2), poses within 0.55 cm; the 10-walk one 8.3 k (15.3 k), 0.75 cm. Bandai's
// 14-style model: 23 k, and 2.8 cm (version 2: 2.8 cm too): its synthesis turns a 0.1 degree knee
// flexion change into 0.8 cm, about eight times the geometry, so its budget would need to be finer.
// Steps are recomputed on the receiving side from the header (the rounded skeleton, the budget), so
// only the integers travel. unpackModelV3 gives back a model JSON that synthesizerFromJson reads.
import { IntWriter, concatBytes, quantiseSeries, splitHeader } from './varint.js';

// share: the fraction of the budget each table's step (and the Fourier rows' tail) spends, tuned
// on the demo models with tests/js/share-link-measure.mjs: 0.6-0.7 cm in all (each table alone,
// the others exact: channel cycles 0.4 cm, calibrations 0.3, sources 0.2, the rest under 0.06);
// frameStep: of the quaternions.
export const packBudget = {
  poseCm: 1, frameStep: 1e-4,
  share: { tail: 0.1, styleTail: 0.1, channels: 0.026, styleChannels: 0.026, calibration: 0.025, means: 0.06, sources: 0.03, weights: 0.08, delays: 0.6 },
};

const round = (v, digits) => Number(v.toPrecision(digits));
const hundredths = (v) => Math.round(v * 100) / 100;

// Body height and per-joint lever (file units) of a skeleton. The height is the leg length
// (hip -> knee -> ankle, 0.47 of an adult's height) when the ground contact knows it: rest poses
// need not stand upright (Bandai's lies along x); else the rest pose's vertical extent.
function skeletonLevers(skeleton, verticalAxis, legLength) {
  const joints = skeleton.joints;
  const position = [];
  joints.forEach((j, i) => { position[i] = j.parent < 0 ? [0, 0, 0] : position[j.parent].map((p, c) => p + j.offset[c]); });
  const heights = position.map((p) => p[verticalAxis]);
  const lever = joints.map(() => 0);
  const reach = (joint, length) => {
    for (let j = joint; j >= 0; j = joints[j].parent) {
      lever[j] = Math.max(lever[j], length);
      if (joints[j].parent >= 0) length += Math.hypot(...joints[j].offset);
    }
  };
  for (const end of skeleton.endSites) {
    reach(end.parent, Math.hypot(...end.offset));
    heights.push(position[end.parent][verticalAxis] + end.offset[verticalAxis]);
  }
  joints.forEach((_, i) => reach(i, 0));
  const height = legLength > 0 ? legLength / 0.47 : Math.max(...heights) - Math.min(...heights);
  return { height, lever: lever.map((l) => Math.max(l, 0.02 * height)) };
}

// Fourier coefficients of a source (unnormalised sums): its largest value and slope (per sample).
function sourceBounds(coefficients, period) {
  let value = Math.abs(coefficients[0]), slope = 0;
  for (let k = 1; 2 * k + 1 < coefficients.length; ++k) {
    const magnitude = Math.hypot(coefficients[2 * k], coefficients[2 * k + 1]);
    value += 2 * magnitude;
    slope += 2 * magnitude * ((2 * Math.PI * k) / period);
  }
  return { value: value / period, slope: slope / period };
}

// The step of every table, from the header and the budget.
function tableSteps(header, budget) {
  const { height, lever } = skeletonLevers(header.skeleton, header.ground.verticalAxis, header.ground.available ? header.ground.legLength : 0);
  const distance = (budget.poseCm * height) / 170;  // file units
  const degrees = (arm) => (distance / arm) * (180 / Math.PI);
  const { share } = budget;
  const channelSteps = [];
  header.skeleton.joints.forEach((joint, j) => {
    for (const channel of joint.channels) channelSteps.push(channel.endsWith('position') ? distance : degrees(lever[j]));
  });
  const dofDegrees = header.dofs.map((d) => degrees(lever[d.childJoint]));
  return {
    channelSteps: channelSteps.map((v) => share.channels * v),
    channelTails: channelSteps.map((v) => share.tail * v),
    styleChannelTails: channelSteps.map((v) => share.styleTail * v),
    styleChannelSteps: channelSteps.map((v) => share.styleChannels * v),
    position: share.channels * distance,
    calibration: dofDegrees.map((v) => share.calibration * v),
    calibrationTails: dofDegrees.map((v) => share.tail * v),
    means: share.means * Math.min(...dofDegrees),
    flexion: Math.min(...dofDegrees),  // the finest flexion's whole budget, for sources, weights, delays
  };
}

// A rotation matrix (rows) as a unit quaternion [w, x, y, z], w >= 0 (all four stored: recovering w
// from the others loses precision near half turns).
function toQuaternion(m) {
  const t = m[0][0] + m[1][1] + m[2][2];
  let q;
  if (t > 0) {
    const s = 2 * Math.sqrt(1 + t);
    q = [s / 4, (m[2][1] - m[1][2]) / s, (m[0][2] - m[2][0]) / s, (m[1][0] - m[0][1]) / s];
  } else if (m[0][0] > m[1][1] && m[0][0] > m[2][2]) {
    const s = 2 * Math.sqrt(1 + m[0][0] - m[1][1] - m[2][2]);
    q = [(m[2][1] - m[1][2]) / s, s / 4, (m[0][1] + m[1][0]) / s, (m[0][2] + m[2][0]) / s];
  } else if (m[1][1] > m[2][2]) {
    const s = 2 * Math.sqrt(1 + m[1][1] - m[0][0] - m[2][2]);
    q = [(m[0][2] - m[2][0]) / s, (m[0][1] + m[1][0]) / s, s / 4, (m[1][2] + m[2][1]) / s];
  } else {
    const s = 2 * Math.sqrt(1 + m[2][2] - m[0][0] - m[1][1]);
    q = [(m[1][0] - m[0][1]) / s, (m[0][2] + m[2][0]) / s, (m[1][2] + m[2][1]) / s, s / 4];
  }
  return q[0] < 0 ? q.map((v) => -v) : q;
}

function fromQuaternion(q) {
  const norm = Math.hypot(...q);
  const [w, x, y, z] = q.map((v) => v / norm);
  return [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
  ];
}

const isRotation = (m) => {
  const r = fromQuaternion(toQuaternion(m));
  return m.every((row, i) => row.every((v, j) => Math.abs(v - r[i][j]) < 1e-6));
};

const channelLetter = (name) => {
  const match = /^([XYZ])(position|rotation)$/.exec(name);
  if (!match) throw new Error(`the share link cannot hold the channel ${name}`);
  return match[2] === 'position' ? match[1] : match[1].toLowerCase();
};
const channelName = (letter) => (letter === letter.toUpperCase() ? `${letter}position` : `${letter.toUpperCase()}rotation`);

// Gait is nearly left-right symmetric: a right-side row (a channel or a DoF) is stored as its
// difference from the left-side row half a cycle later (c_k (-1)^k), times a sign per row that
// the mirror may flip (0: no prediction). Partners by name (Left/Right, _L/_R, hip_l/hip_r); the
// later row of a pair is predicted from the earlier one as the receiver decodes it.
const mirrorWord = { Left: 'Right', Right: 'Left', left: 'right', right: 'left', LEFT: 'RIGHT', RIGHT: 'LEFT', L: 'R', R: 'L', l: 'r', r: 'l' };
const mirrored = (name) => name.replace(/Left|Right|left|right|LEFT|RIGHT|(?<![A-Za-z])[LRlr](?![A-Za-z])/g, (w) => mirrorWord[w]);
function mirrorPartners(names) {
  const index = new Map(names.map((n, i) => [n, i]));
  return names.map((n, i) => {
    const j = index.get(mirrored(n));
    return j !== undefined && j < i ? j : -1;
  });
}
const halfCycleLater = (row) => row.map((v, i) => ((i >> 1) % 2 === 1 ? -v : v));
const channelNames = (skeleton) => skeleton.joints.flatMap((j) => j.channels.map((c) => `${j.name}.${c}`));

// Rows -> the integers of each row's residual from its mirror prediction, and the signs.
function quantiseMirrored(rows, steps, tails, partners) {
  const decoded = [], table = [], signs = [];
  rows.forEach((row, r) => {
    let prediction = null;
    if (partners[r] >= 0) {
      const half = halfCycleLater(decoded[partners[r]]);
      const misfit = (sign) => row.reduce((sum, v, i) => sum + (v - sign * half[i]) ** 2, 0);
      const sign = [1, -1].reduce((best, s) => (misfit(s) < misfit(best) ? s : best), 0);
      signs.push(sign);
      prediction = half.map((v) => sign * v);
    }
    const residual = prediction ? row.map((v, i) => v - prediction[i]) : row;
    const ints = quantiseSeries(residual, steps[r], tails[r]);
    table.push(ints);
    decoded.push(row.map((_, i) => (prediction ? prediction[i] : 0) + (i < ints.length ? ints[i] * steps[r] : 0)));
  });
  return { table, signs };
}

function writeMirrored(out, rows, steps, tails, partners) {
  const { table, signs } = quantiseMirrored(rows, steps, tails, partners);
  out.values(signs, 1);
  out.seriesTable(table, rows.map((row) => row.length));
}

function readMirrored(reader, steps, partners) {
  const signs = reader.values(1);
  const rows = reader.seriesTable(steps);
  if (signs.length !== partners.filter((p) => p >= 0).length) throw new Error('the packed model has a damaged table');
  let next = 0;
  rows.forEach((row, r) => {
    if (partners[r] < 0) return;
    const sign = signs[next++];
    const half = halfCycleLater(rows[partners[r]]);
    rows[r] = row.map((v, i) => sign * half[i] + v);
  });
  return rows;
}

// Circular difference of delays (samples of `period`), in [-period/2, period/2).
const wrap = (v, period) => v - period * Math.floor(v / period + 0.5);

// The recorded range of motion's step (degrees of rotation vectors): the range check's slack is at
// least 1 degree.
const rangeStep = 0.1;

const frameKeys = ['childLocal', 'parentLocal'];
const styleKeys = ['channelCycles', 'flexionCalibration', 'delays', 'weights', 'dofMeans', 'channelDisplacement'];

/** Model JSON text -> bytes (header JSON, then integer tables). */
export function packModelV3(modelText, budget = packBudget, sections = null) {
  const mark = (name) => sections?.push([name, out.bytes.length]);
  const model = JSON.parse(modelText);
  const { perStyle, sources, emotion, dofs, skeleton, jointRange, ...rest } = model;
  const header = {
    ...rest,
    ground: JSON.parse(JSON.stringify(model.ground, (k, v) => (typeof v === 'number' ? round(v, 5) : v))),
    skeleton: {
      ...skeleton,
      joints: skeleton.joints.map((j) => ({ ...j, offset: j.offset.map(hundredths) })),
      endSites: skeleton.endSites.map((e) => ({ ...e, offset: e.offset.map(hundredths) })),
    },
    dofs: dofs.map((d) => Object.fromEntries(Object.entries(d).filter(([k]) => !frameKeys.includes(k)))),
    // Each style's own weights (model files since they were added; older ones use a_0 + C e_k).
    styleWeights: perStyle[0].weights !== undefined,
    // The recorded range of motion (model files since it was added; the readout's range check).
    jointRange: jointRange !== undefined,
    perStyle: perStyle.map((s) => ({
      style: s.style, cycleSeconds: round(s.cycleSeconds, 7), cyclesAveraged: s.cyclesAveraged,
      // The recorded cycles' stride and speed spread (the plausibility readout's data range).
      ...(s.strideRange && { strideRange: s.strideRange.map((v) => round(v, 4)), speedRange: s.speedRange.map((v) => round(v, 4)) }),
    })),
    sources: { bandLimit: sources.bandLimit, period: sources.period },
    packBudget: budget,
  };
  if (typeof header.preprocessing?.vaf === 'number') header.preprocessing.vaf = round(header.preprocessing.vaf, 6);
  const steps = tableSteps(header, budget);
  const out = new IntWriter();

  // The skeleton: names and channels (one letter each: X = Xposition, x = Xrotation) in the
  // header, parents and offsets (hundredths of a file unit) in the tables.
  mark('skeleton');
  const rounded = header.skeleton;
  header.skeleton = {
    ...rounded,
    joints: rounded.joints.map((j) => j.name),
    channels: rounded.joints.map((j) => j.channels.map(channelLetter).join('')),
    endSites: rounded.endSites.length,
  };
  for (const point of [...rounded.joints, ...rounded.endSites]) {
    out.write(point.parent);
    out.values(point.offset, 0.01);
  }

  mark('frames');
  // The DoFs' reference frames: quaternions when they are rotations, else the nine numbers.
  for (const d of dofs)
    for (const key of frameKeys) {
      const rotation = isRotation(d[key]);
      out.write(rotation ? 1 : 0);
      out.values(rotation ? toQuaternion(d[key]) : d[key].flat(), budget.frameStep);
    }

  // Sources, weights and delays move every flexion: their steps are those of the finest flexion.
  const period = sources.period;
  const bounds = sources.coefficients.map((c) => sourceBounds(c, period));
  let largestWeight = 0;
  for (let f = 0; f < emotion.neutralWeights.length; ++f) {
    largestWeight = Math.max(largestWeight, Math.abs(emotion.neutralWeights[f]) + emotion.styleEffects[f].reduce((a, v) => a + Math.abs(v), 0));
    if (header.styleWeights) for (const style of perStyle) largestWeight = Math.max(largestWeight, Math.abs(style.weights[f]));
  }
  const largestValue = Math.max(...bounds.map((b) => b.value));
  const steepest = Math.max(...bounds.map((b) => b.slope));
  const sourceStep = round((budget.share.sources * steps.flexion * period) / Math.max(largestWeight, 1e-9), 3);
  mark('sources');
  out.write(sources.coefficients.length);
  for (const row of sources.coefficients) out.series(row, sourceStep);
  const weightStep = round((budget.share.weights * steps.flexion) / Math.max(largestValue, 1e-9), 3);
  mark('emotion');
  out.values(emotion.neutralWeights, weightStep);
  for (const row of emotion.styleEffects) out.values(row, weightStep);
  const delayStep = round((budget.share.delays * steps.flexion) / Math.max(largestWeight * steepest, 1e-9), 3);

  // Per style: neutral as it is, the others as differences from neutral.
  const channelPartners = mirrorPartners(channelNames(skeleton));
  const dofPartners = mirrorPartners(dofs.map((d) => d.name));
  const neutral = perStyle[0];
  perStyle.forEach((style, k) => {
    const minus = (key, r, i) => (k === 0 ? 0 : (r === null ? neutral[key][i] : neutral[key][r][i]));
    mark(`${style.style}.channelCycles`);
    writeMirrored(out, style.channelCycles.map((row, c) => row.map((v, i) => v - minus('channelCycles', c, i))),
      k === 0 ? steps.channelSteps : steps.styleChannelSteps, k === 0 ? steps.channelTails : steps.styleChannelTails, channelPartners);
    mark(`${style.style}.flexionCalibration`);
    writeMirrored(out, style.flexionCalibration.map((row, d) => row.map((v, i) => v - minus('flexionCalibration', d, i))),
      steps.calibration, steps.calibrationTails, dofPartners);
    mark(`${style.style}.means, delays, displacement`);
    out.values(style.dofMeans.map((v, d) => v - minus('dofMeans', null, d)), steps.means);
    out.values(style.delays.map((v, f) => (k === 0 ? v : wrap(v - neutral.delays[f], period))), delayStep);
    if (header.styleWeights) out.values(style.weights.map((v, f) => v - minus('weights', null, f)), weightStep);
    out.values(style.channelDisplacement.map((v, c) => v - minus('channelDisplacement', null, c)), steps.position);
  });
  if (header.jointRange) {
    mark('jointRange');
    out.values(jointRange.flat(), rangeStep);
  }
  header.packSteps = { source: sourceStep, weight: weightStep, delay: delayStep };
  const result = concatBytes(header, out.bytes);
  // sections (for the size report): [name, offset in the result], the header first.
  sections?.forEach((section) => { section[1] += result.length - out.bytes.length; });
  sections?.unshift(['header JSON', 0]);
  return result;
}

/** Bytes of packModelV3 -> model JSON text for synthesizerFromJson. */
export function unpackModelV3(bytes) {
  const [header, reader] = splitHeader(bytes);
  const { packBudget: budget, packSteps, styleWeights, jointRange, ...model } = header;
  const { joints: names, channels, endSites, ...skeleton } = model.skeleton;
  const point = () => ({ parent: reader.read(), offset: reader.values(0.01) });
  model.skeleton = {
    ...skeleton,
    joints: names.map((name, j) => ({ name, channels: Array.from(channels[j], channelName), ...point() })),
    endSites: Array.from({ length: endSites }, point),
  };
  const steps = tableSteps(model, budget);
  const frames = model.dofs.map(() => ({}));
  for (const frame of frames)
    for (const key of frameKeys) {
      const rotation = reader.read() === 1;
      const values = reader.values(budget.frameStep);
      frame[key] = rotation ? fromQuaternion(values) : [values.slice(0, 3), values.slice(3, 6), values.slice(6, 9)];
    }
  model.dofs = model.dofs.map((d, i) => ({ ...d, ...frames[i] }));
  const coefficients = Array.from({ length: reader.count() }, () => reader.series(packSteps.source));
  model.sources = { ...model.sources, coefficients };
  const neutralWeights = reader.values(packSteps.weight);
  const styleEffects = neutralWeights.map(() => reader.values(packSteps.weight));
  model.emotion = { neutralWeights, styleEffects };
  const neutral = {};
  const channelPartners = mirrorPartners(channelNames(model.skeleton));
  const dofPartners = mirrorPartners(model.dofs.map((d) => d.name));
  model.perStyle = model.perStyle.map((style, k) => {
    const plus = (key, r, i) => (k === 0 ? 0 : (r === null ? neutral[key][i] : neutral[key][r][i]));
    const full = { ...style };
    full.channelCycles = readMirrored(reader, k === 0 ? steps.channelSteps : steps.styleChannelSteps, channelPartners).map((row, c) => row.map((v, i) => v + plus('channelCycles', c, i)));
    full.flexionCalibration = readMirrored(reader, steps.calibration, dofPartners).map((row, d) => row.map((v, i) => v + plus('flexionCalibration', d, i)));
    full.dofMeans = reader.values(steps.means).map((v, d) => v + plus('dofMeans', null, d));
    full.delays = reader.values(packSteps.delay).map((v, f) => v + plus('delays', null, f));
    if (styleWeights) full.weights = reader.values(packSteps.weight).map((v, f) => v + plus('weights', null, f));
    full.channelDisplacement = reader.values(steps.position).map((v, c) => v + plus('channelDisplacement', null, c));
    if (k === 0) for (const key of styleKeys) neutral[key] = full[key];
    return full;
  });
  if (jointRange) {
    const flat = reader.values(rangeStep);
    model.jointRange = Array.from({ length: flat.length / 6 }, (_, j) => flat.slice(6 * j, 6 * j + 6));
  }
  if (!reader.done()) throw new Error('the packed model has bytes left over');
  return JSON.stringify(model);
}
