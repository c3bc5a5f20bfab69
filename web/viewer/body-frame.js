// The figure's up axis and height, inferred from its joint positions alone, so that the stage
// (camera distance, grid, mannequin proportions, dot size) fits a skeleton in any unit (metres,
// centimetres, inches, CMU's 5.7 cm) with Y or Z (or X) up. The stage works in Y-up world
// coordinates: toYUp() rotates a Z-up (or X-up, or upside-down) motion into them.

const headName = /head/i;
const footName = /foot|ankle|toe/i;
const sampledFrames = 50;

function framesToSample(frameCount) {
  const step = Math.max(1, Math.floor(frameCount / sampledFrames));
  const frames = [];
  for (let f = 0; f < frameCount; f += step) frames.push(f);
  return frames;
}

const median = (values) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.floor(sorted.length / 2)];
};

/** Per sampled frame, the extent of the joints along each axis: [[dx, dy, dz], ...]. */
function frameExtents(positions, pointCount, frames) {
  return frames.map((f) => {
    const lo = [Infinity, Infinity, Infinity];
    const hi = [-Infinity, -Infinity, -Infinity];
    for (let j = 0; j < pointCount; ++j)
      for (let a = 0; a < 3; ++a) {
        const v = positions[(f * pointCount + j) * 3 + a];
        if (v < lo[a]) lo[a] = v;
        if (v > hi[a]) hi[a] = v;
      }
    return hi.map((h, a) => h - lo[a]);
  });
}

/** The mean of the named points minus the mean of the other named points, over the sampled frames. */
function headAboveFeet(names, positions, pointCount, frames) {
  const heads = names.flatMap((n, j) => (headName.test(n) ? [j] : []));
  const feet = names.flatMap((n, j) => (footName.test(n) ? [j] : []));
  if (!heads.length || !feet.length) return null;
  const sum = [0, 0, 0];
  for (const f of frames)
    for (let a = 0; a < 3; ++a) {
      const mean = (list) => list.reduce((s, j) => s + positions[(f * pointCount + j) * 3 + a], 0) / list.length;
      sum[a] += mean(heads) - mean(feet);
    }
  return sum;
}

/**
 * {up: {axis: 0|1|2, sign: 1|-1}, height}: the file axis that points up and the body's height
 * along it (the median over frames of the joints' extent, in file units). Up is the line from
 * the feet to the head when joint names say which is which (head, foot/ankle/toe), else the axis
 * along which a standing or walking body is longest, positive.
 */
export function bodyFrame({ jointNames = [], parents }, { positions, frameCount }) {
  const pointCount = parents.length;
  const frames = framesToSample(frameCount);
  const extents = frameExtents(positions, pointCount, frames);
  const typical = [0, 1, 2].map((a) => median(extents.map((e) => e[a])));
  let axis = typical.indexOf(Math.max(...typical));
  let sign = 1;
  const line = headAboveFeet(jointNames, positions, pointCount, frames);
  if (line) {
    const magnitudes = line.map(Math.abs);
    const strongest = magnitudes.indexOf(Math.max(...magnitudes));
    if (magnitudes[strongest] > 0) {
      axis = strongest;
      sign = Math.sign(line[strongest]);
    }
  }
  return { up: { axis, sign }, height: Math.max(typical[axis], 1e-6) };
}

/**
 * Positions (frames x points x 3) in Y-up coordinates: the same array when the file is Y-up,
 * else a rotated copy (a proper rotation: the figure is not mirrored).
 */
export function toYUp(positions, { axis, sign }) {
  if (axis === 1 && sign === 1) return positions;
  const out = new Float64Array(positions.length);
  for (let i = 0; i < positions.length; i += 3) {
    const x = positions[i];
    const y = positions[i + 1];
    const z = positions[i + 2];
    if (axis === 2 && sign === 1) [out[i], out[i + 1], out[i + 2]] = [x, z, -y]; // -90 degrees about X
    else if (axis === 2) [out[i], out[i + 1], out[i + 2]] = [x, -z, y]; // +90 degrees about X
    else if (axis === 0 && sign === 1) [out[i], out[i + 1], out[i + 2]] = [-y, x, z]; // +90 degrees about Z
    else if (axis === 0) [out[i], out[i + 1], out[i + 2]] = [y, -x, z]; // -90 degrees about Z
    else [out[i], out[i + 1], out[i + 2]] = [x, -y, -z]; // Y down: 180 degrees about X
  }
  return out;
}
