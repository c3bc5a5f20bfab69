// An independent measure of a walk's ground contact (issue #15): three.js BVHLoader forward
// kinematics, none of the project's C++. Per frame, the foot points (foot/ankle and toe bones of
// each side and their end sites) in world space; the ground is the 5th percentile of the
// per-frame lowest foot point; a foot is in stance when one of its points is within 3 cm of the
// ground; slip = the horizontal speed of the slowest planted point of the lower foot (frames
// where the lower foot is in stance); balance = min / max of the two feet's stance frames.
// Units: the core's guess from the leg length (hip -> knee -> ankle, mean of both sides; 0.84 m
// snapped to m, dm, cm, mm or inches within 20%, else that body scale: inferUnitScale in
// gait_cycles.cpp), so a CMU figure about 30 units tall is not read as centimetres. Files whose
// position channels repeat the joints' OFFSETs (Bandai) are read as the project reads them
// (the channels replace OFFSET; the stock loader adds both and doubles every bone).
//
//   node tests/support/walk-measure.mjs WALK.bvh...   prints one line per file
import { readFileSync } from 'node:fs';
import { Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';

const kStanceBand = 3; // cm

// Left / right from the usual naming schemes: Foot_L, LeftFoot, l_foot, LFoot.
function sideOf(name) {
  if (/(^|[^a-z])(left|l)([^a-z]|$)/i.test(name) || /^L[A-Z]/.test(name) || /_L$/i.test(name)) return 0;
  if (/(^|[^a-z])(right|r)([^a-z]|$)/i.test(name) || /^R[A-Z]/.test(name) || /_R$/i.test(name)) return 1;
  if (/left/i.test(name)) return 0;
  if (/right/i.test(name)) return 1;
  return -1;
}

function percentile(values, q) {
  const sorted = Float64Array.from(values).sort();
  return sorted.length ? sorted[Math.floor(q * (sorted.length - 1))] : NaN;
}

// BVHLoader's position tracks are offset + channel; where the channels equal the offsets (most
// non-root joints' first frame is twice the rest position) the channels alone are the position.
function replaceOffsetsWhenRepeated(tracks) {
  const moved = tracks.filter((t) => t.property === 'position' && t.bone.parent);
  const repeats = moved.filter((t) =>
    [0, 1, 2].every((a) => Math.abs(t.values[a] - 2 * t.bone.position.getComponent(a)) <=
      1e-4 * Math.max(1, Math.abs(t.values[a]))),
  );
  if (repeats.length * 2 <= moved.length) return;
  for (const t of moved)
    for (let i = 0; i < t.values.length; ++i) t.values[i] -= t.bone.position.getComponent(i % 3);
}

// Frames x points world positions of the foot points, and the up axis (Y for three.js' BVH).
function footTracks(text) {
  const { skeleton, clip } = new BVHLoader().parse(text);
  const bones = skeleton.bones;
  const byName = new Map(bones.map((b) => [b.name, b]));
  const points = [[], []];
  for (const bone of bones) {
    if (bone.name === 'ENDSITE' || !/foot|ankle|toe/i.test(bone.name)) continue;
    const side = sideOf(bone.name);
    if (side < 0) continue;
    points[side].push(bone);
    for (const child of bone.children) if (child.name === 'ENDSITE') points[side].push(child);
  }
  if (!points[0].length || !points[1].length) throw new Error('no left and right foot bones found');
  const tracks = clip.tracks.map((t) => {
    const [name, property] = t.name.split('.');
    return { bone: byName.get(name), property, values: t.values };
  });
  replaceOffsetsWhenRepeated(tracks);
  const frames = clip.tracks[0].times.length;
  const dt = frames > 1 ? clip.tracks[0].times[1] - clip.tracks[0].times[0] : 1;
  const root = bones[0];
  // The ankle: the side's foot bone whose parent is not a foot bone; then the knee and the hip.
  const chains = points.map((side) => {
    const ankle = side.find((b) => !side.includes(b.parent));
    return [ankle, ankle.parent, ankle.parent?.parent];
  });
  if (chains.some((chain) => chain.some((b) => !b))) throw new Error('no hip -> knee -> ankle chain above the feet');
  let leg = 0;
  const out = points.map((side) => side.map(() => new Float64Array(frames * 3)));
  const p = new Vector3();
  for (let f = 0; f < frames; ++f) {
    for (const { bone, property, values } of tracks) {
      if (property === 'position') bone.position.fromArray(values, f * 3);
      else bone.quaternion.fromArray(values, f * 4);
    }
    root.updateMatrixWorld(true);
    points.forEach((side, s) => side.forEach((bone, i) => bone.getWorldPosition(p).toArray(out[s][i], f * 3)));
    if (f === 0)
      for (const [ankle, knee, hip] of chains) {
        const [a, k, h] = [ankle, knee, hip].map((b) => b.getWorldPosition(new Vector3()));
        leg += (a.distanceTo(k) + k.distanceTo(h)) / 2;
      }
  }
  return { out, frames, dt, metresPerUnit: unitScale(leg) };
}

// Metres per file unit from the leg length in file units (the core's inferUnitScale).
export function unitScale(legUnits) {
  const scale = 0.84 / legUnits;
  for (const unit of [1, 0.1, 0.01, 0.001, 0.0254]) if (Math.abs(scale / unit - 1) < 0.2) return unit;
  return scale;
}

// { frames, slipMedian, slip90, balance, penetration, stance: [left, right], metresPerUnit } in cm, cm/s.
export function measureWalk(text) {
  const { out, frames, dt, metresPerUnit } = footTracks(text);
  const lowest = (f, s) => Math.min(...out[s].map((t) => t[f * 3 + 1]));
  const heights = [];
  for (let f = 0; f < frames; ++f) heights.push(Math.min(lowest(f, 0), lowest(f, 1)));
  const ground = percentile(heights, 0.05);
  const unit = 100 * metresPerUnit; // cm per file unit
  const band = kStanceBand / unit;
  const stance = [0, 0];
  const slips = [];
  let penetration = 0;
  for (let f = 0; f < frames; ++f) {
    penetration = Math.max(penetration, (ground - heights[f]) * unit);
    const low = [lowest(f, 0), lowest(f, 1)];
    for (let s = 0; s < 2; ++s) if (low[s] - ground <= band) ++stance[s];
    const s = low[0] <= low[1] ? 0 : 1;
    if (low[s] - ground > band || f === 0 || f === frames - 1) continue;
    let slowest = Infinity;
    for (const t of out[s]) {
      if (t[f * 3 + 1] - ground > band) continue;
      const dx = t[(f + 1) * 3] - t[(f - 1) * 3];
      const dz = t[(f + 1) * 3 + 2] - t[(f - 1) * 3 + 2];
      slowest = Math.min(slowest, (Math.hypot(dx, dz) / (2 * dt)) * unit);
    }
    slips.push(slowest);
  }
  return {
    frames,
    slipMedian: percentile(slips, 0.5),
    slip90: percentile(slips, 0.9),
    balance: Math.min(...stance) / Math.max(1, ...stance),
    penetration,
    stance,
    metresPerUnit,
  };
}

if (import.meta.url === `file://${process.argv[1]}`) {
  for (const file of process.argv.slice(2)) {
    const m = measureWalk(readFileSync(file, 'utf8'));
    console.log(
      `${file}\tslip median ${m.slipMedian.toFixed(1)} cm/s\t90th ${m.slip90.toFixed(1)} cm/s\t` +
        `balance ${m.balance.toFixed(2)}\tpenetration ${m.penetration.toFixed(1)} cm\tframes ${m.frames}`,
    );
  }
}
