// Corpora like the paper's made from real walks (issue #15, item 6): a BVH turned about the
// vertical (Y) axis and scaled as another "actor" would be. The joint that carries the body (the
// first joint whose position channels move, e.g. Bandai's Hips under the dummy joint_Root) gets
// its positions turned and its rotation pre-multiplied by the turn; every OFFSET and every
// position channel is multiplied by the scale. The turned walk is the same walk in world
// coordinates, heading elsewhere; nothing of the project's C++ is used. retimeBvh plays a walk
// faster or slower: another tempo of the same poses, a stand-in "style" for a corpus of one walk.
import { Euler, Quaternion, Vector3 } from 'three';

const axisOf = { X: new Vector3(1, 0, 0), Y: new Vector3(0, 1, 0), Z: new Vector3(0, 0, 1) };

function parseHierarchy(lines) {
  const joints = [];
  let column = 0;
  for (const line of lines) {
    const words = line.trim().split(/\s+/);
    if (words[0] === 'CHANNELS') {
      const channels = words.slice(2);
      joints.push({ first: column, channels });
      column += channels.length;
    }
  }
  return joints;
}

/**
 * The BVH text `text` turned by `degrees` about +Y and scaled by `scale` (bone offsets and
 * translations). Throws when the file has no moving position channels.
 */
export function turnAndScaleBvh(text, { degrees = 0, scale = 1 } = {}) {
  const lines = text.split(/\r?\n/);
  const motionAt = lines.findIndex((l) => l.trim() === 'MOTION');
  if (motionAt < 0) throw new Error('no MOTION section');
  const joints = parseHierarchy(lines.slice(0, motionAt));
  const frameLines = [];
  for (let i = motionAt + 3; i < lines.length; ++i) if (lines[i].trim()) frameLines.push(i);
  const frames = frameLines.map((i) => lines[i].trim().split(/\s+/).map(Number));
  const positions = (j) => joints[j].channels.map((c, k) => (c.endsWith('position') ? k : -1)).filter((k) => k >= 0);
  const carrier = joints.findIndex(
    (j, index) => positions(index).length === 3 && frames.some((f) => positions(index).some((k) => f[j.first + k] !== frames[0][j.first + k])),
  );
  if (carrier < 0) throw new Error('no joint with moving position channels');
  const turn = new Quaternion().setFromAxisAngle(axisOf.Y, (degrees * Math.PI) / 180);
  const out = lines.slice(0, motionAt + 3).map((line) => {
    const m = /^(\s*OFFSET\s+)(\S+)\s+(\S+)\s+(\S+)(.*)$/.exec(line);
    return m ? `${m[1]}${[m[2], m[3], m[4]].map((v) => Number(v) * scale).join(' ')}` : line;
  });
  const c = joints[carrier];
  const rotations = c.channels.map((name, k) => (name.endsWith('rotation') ? k : -1)).filter((k) => k >= 0);
  const order = rotations.map((k) => c.channels[k][0]).join('');
  for (const f of frames) {
    joints.forEach((j, index) => positions(index).forEach((k) => (f[j.first + k] *= scale)));
    const [px, py, pz] = positions(carrier).map((k) => c.first + k);
    const p = new Vector3(f[px], f[py], f[pz]).applyQuaternion(turn);
    [f[px], f[py], f[pz]] = [p.x, p.y, p.z];
    if (rotations.length === 3) {
      const q = new Quaternion();
      for (const k of rotations)
        q.multiply(new Quaternion().setFromAxisAngle(axisOf[c.channels[k][0]], (f[c.first + k] * Math.PI) / 180));
      const e = new Euler().setFromQuaternion(turn.clone().multiply(q), order);
      rotations.forEach((k, i) => (f[c.first + k] = (e[order[i].toLowerCase()] * 180) / Math.PI));
    }
    out.push(f.map((v) => Number(v.toFixed(6))).join(' '));
  }
  return out.join('\n') + '\n';
}

/**
 * The BVH text `text` played `factor` times as fast (factor 1.3: a brisker walk of the same poses),
 * at the same frame time: frames resampled by linear interpolation, each channel the short way
 * round between neighbouring frames (an angle from 179 to -179 degrees passes 180, not 0).
 */
export function retimeBvh(text, factor) {
  const lines = text.split(/\r?\n/);
  const motionAt = lines.findIndex((l) => l.trim() === 'MOTION');
  if (motionAt < 0) throw new Error('no MOTION section');
  if (!(factor > 0)) throw new Error(`retimeBvh: factor ${factor} must be positive`);
  const frames = lines.slice(motionAt + 3).filter((l) => l.trim()).map((l) => l.trim().split(/\s+/).map(Number));
  const out = [];
  for (let t = 0; t <= frames.length - 1; t += factor) {
    const i = Math.floor(t);
    const f = t - i;
    if (f === 0) {
      out.push(frames[i].join(' '));
      continue;
    }
    out.push(frames[i].map((a, k) => {
      const d = frames[i + 1][k] - a;
      return Number((a + f * (d > 180 ? d - 360 : d < -180 ? d + 360 : d)).toFixed(6));
    }).join(' '));
  }
  return [...lines.slice(0, motionAt + 1), `Frames: ${out.length}`, lines[motionAt + 2], ...out].join('\n') + '\n';
}
