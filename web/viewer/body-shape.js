// Which bones to draw and how thick: from the skeleton's geometry over the motion, with
// names only as a hint for thickness.

/** Per joint: is the bone from its parent real (rigid, non-zero), its mean length. */
export function rigidBones(parents, positions, frameCount) {
  const jointCount = parents.length;
  const step = Math.max(1, Math.floor(frameCount / 50));
  return Array.from(parents, (parent, j) => {
    if (parent < 0) return { drawn: false, length: 0 };
    let sum = 0;
    let sumSquares = 0;
    let samples = 0;
    for (let f = 0; f < frameCount; f += step) {
      const a = (f * jointCount + parent) * 3;
      const b = (f * jointCount + j) * 3;
      const length = Math.hypot(positions[b] - positions[a], positions[b + 1] - positions[a + 1], positions[b + 2] - positions[a + 2]);
      sum += length;
      sumSquares += length * length;
      samples++;
    }
    const mean = sum / samples;
    const spread = Math.sqrt(Math.max(0, sumSquares / samples - mean * mean));
    // A bone whose length changes is a translation channel (e.g. a dummy root above the hips), not a limb.
    return { drawn: mean > 0 && spread < 0.01 * mean, length: mean };
  });
}

const thickness = [
  [/head/i, 0.055],
  [/neck/i, 0.03],
  [/spine|chest|torso|hip|pelvis|waist|abdomen|back/i, 0.065],
  [/thigh|upleg|upperleg|up_leg|femur/i, 0.05],
  [/shin|leg|knee|calf|tibia/i, 0.038],
  [/foot|ankle|toe/i, 0.028],
  [/collar|clavicle|shoulder/i, 0.03],
  [/upperarm|uparm|arm$|_arm|humerus/i, 0.032],
  [/forearm|lowerarm|elbow|lowarm/i, 0.026],
  [/hand|wrist|finger|thumb/i, 0.02],
];

/** Capsule radius for the bone ending at `childName`, as a fraction of body height. */
export function boneRadius(parentName, childName) {
  for (const [pattern, radius] of thickness) if (pattern.test(parentName)) return radius;
  for (const [pattern, radius] of thickness) if (pattern.test(childName)) return radius * 0.9;
  return 0.03;
}

/**
 * Height of the figure (Y-up positions): the median over frames of the joints' vertical extent,
 * for scaling shapes and the camera (a first frame in another pose does not set it).
 */
export function bodyHeight(positions, jointCount, frameCount = 1) {
  const step = Math.max(1, Math.floor(frameCount / 50));
  const extents = [];
  for (let f = 0; f < frameCount; f += step) {
    let min = Infinity;
    let max = -Infinity;
    for (let j = 0; j < jointCount; ++j) {
      const y = positions[(f * jointCount + j) * 3 + 1];
      min = Math.min(min, y);
      max = Math.max(max, y);
    }
    extents.push(max - min);
  }
  extents.sort((a, b) => a - b);
  return Math.max(extents[Math.floor(extents.length / 2)], 1e-6);
}
