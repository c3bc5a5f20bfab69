// BVH files made by the tests themselves: a small walking stick figure, and broken variants.

const legs = ['Left', 'Right'];

/** A 9-joint figure whose legs and arms swing for `frames` frames at `fps`. */
export function walkingFigureBvh({ frames = 60, fps = 30, strideDegrees = 30 } = {}) {
  const lines = [];
  const joint = (depth, kind, name, offset, channels, body) => {
    const pad = '  '.repeat(depth);
    lines.push(`${pad}${kind} ${name}`, `${pad}{`, `${pad}  OFFSET ${offset.join(' ')}`);
    if (channels) lines.push(`${pad}  CHANNELS ${channels.length} ${channels.join(' ')}`);
    body?.(depth + 1);
    lines.push(`${pad}}`);
  };
  const endSite = (depth, offset) => {
    const pad = '  '.repeat(depth);
    lines.push(`${pad}End Site`, `${pad}{`, `${pad}  OFFSET ${offset.join(' ')}`, `${pad}}`);
  };
  const rot = ['Zrotation', 'Xrotation', 'Yrotation'];
  lines.push('HIERARCHY');
  joint(0, 'ROOT', 'Hips', [0, 0, 0], ['Xposition', 'Yposition', 'Zposition', ...rot], (d) => {
    for (const side of legs) {
      const x = side === 'Left' ? 10 : -10;
      joint(d, 'JOINT', `${side}UpLeg`, [x, -5, 0], rot, (d2) =>
        joint(d2, 'JOINT', `${side}Leg`, [0, -45, 0], rot, (d3) => endSite(d3, [0, -45, 0])));
    }
    joint(d, 'JOINT', 'Spine', [0, 10, 0], rot, (d2) => {
      joint(d2, 'JOINT', 'Head', [0, 45, 0], rot, (d3) => endSite(d3, [0, 20, 0]));
      for (const side of legs) {
        const x = side === 'Left' ? 18 : -18;
        joint(d2, 'JOINT', `${side}Arm`, [x, 35, 0], rot, (d3) => endSite(d3, [0, -55, 0]));
      }
    });
  });
  lines.push('MOTION', `Frames: ${frames}`, `Frame Time: ${(1 / fps).toFixed(6)}`);
  for (let f = 0; f < frames; ++f) {
    const phase = (2 * Math.PI * f) / frames;
    const swing = strideDegrees * Math.sin(phase);
    const values = [0, 95 + 2 * Math.cos(2 * phase), (100 * f) / frames, 0, 0, 0];
    // Order of joints: Hips, LeftUpLeg, LeftLeg, RightUpLeg, RightLeg, Spine, Head, LeftArm, RightArm
    values.push(0, swing, 0, 0, Math.max(0, -swing), 0);
    values.push(0, -swing, 0, 0, Math.max(0, swing), 0);
    values.push(0, 5, 0, 0, 0, 0);
    values.push(0, -swing * 0.8, 0, 0, swing * 0.8, 0);
    lines.push(values.map((v) => v.toFixed(4)).join(' '));
  }
  return `${lines.join('\n')}\n`;
}

/** The walking figure with a non-number at a known place: returns {text, line, column}. */
export function brokenBvh() {
  const good = walkingFigureBvh({ frames: 10 }).split('\n');
  const line = good.findIndex((l) => l.startsWith('Frame Time:')) + 3; // the second frame, 1-based
  const values = good[line - 1].split(' ');
  values[4] = 'oops';
  const column = values.slice(0, 4).join(' ').length + 2;
  good[line - 1] = values.join(' ');
  return { text: good.join('\n'), line, column };
}

// Rotation channel -> [its name in a Z-up file, sign]: the file axes are the Y-up ones turned
// +90 degrees about X (world Y becomes file Z, world Z becomes file -Y), so a local rotation R
// becomes T R T^-1: about X stays about X, about Y turns about Z, about Z turns about -Y.
const zUpRotation = { Xrotation: ['Xrotation', 1], Yrotation: ['Zrotation', 1], Zrotation: ['Yrotation', -1] };
const zUpPosition = { Xposition: ['Xposition', 1], Yposition: ['Zposition', 1], Zposition: ['Yposition', -1] };

/**
 * The same motion in other units and axes: every OFFSET and position channel times `scale`
 * (0.01 turns centimetres into metres, 1 / 2.54 into inches), and with `zUp` the whole
 * skeleton turned so that Z points up (each joint's global position is the Y-up one rotated).
 */
export function convertBvh(text, { scale = 1, zUp = false } = {}) {
  const lines = text.split(/\r?\n/);
  const channels = [];
  let inMotion = false;
  let framesStart = Infinity;
  const number = (v) => String(Number(v.toPrecision(10)));
  return lines.map((line, i) => {
    const words = line.trim().split(/\s+/);
    if (!inMotion) {
      if (words[0] === 'OFFSET') {
        const [x, y0, z0] = words.slice(1, 4).map(Number);
        const [y, z] = zUp ? [-z0, y0] : [y0, z0];
        return `${line.match(/^\s*/)[0]}OFFSET ${[x, y, z].map((v) => number(v * scale)).join(' ')}`;
      }
      if (words[0] === 'CHANNELS') {
        const names = words.slice(2);
        channels.push(...names);
        if (!zUp) return line;
        const renamed = names.map((n) => (zUpRotation[n] ?? zUpPosition[n])[0]);
        return `${line.match(/^\s*/)[0]}CHANNELS ${names.length} ${renamed.join(' ')}`;
      }
      if (words[0] === 'MOTION') inMotion = true;
      return line;
    }
    if (words[0] === 'Frame' && words[1] === 'Time:') framesStart = i + 1;
    if (i < framesStart || !line.trim()) return line;
    return words.map((v, c) => {
      const name = channels[c];
      const isPosition = name.endsWith('position');
      const sign = zUp ? (isPosition ? zUpPosition : zUpRotation)[name][1] : 1;
      return number(Number(v) * sign * (isPosition ? scale : 1));
    }).join(' ');
  }).join('\n');
}
