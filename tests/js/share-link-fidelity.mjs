// How far a shared model's stimulus is from the original's, in the units of the share-link
// budget: poses relative to the pelvis in cm of a 1.7 m body (the body's height measured on the
// original's cycle), the root path and the cycle duration as fractions (of the stride, of the
// duration; rootPath: the largest distance between the two roots along the cycle, stride: of
// the stride vectors). Checked for neutral, each one-hot style and one blend (0.6, 0.4, -0.3 of the first three sliders).
export const framesPerCycle = 40;

export function styleVectors(styles) {
  const vectors = [{ name: 'neutral', e: styles.map(() => 0) }];
  styles.forEach((name, k) => vectors.push({ name, e: styles.map((_, i) => (i === k ? 1 : 0)) }));
  vectors.push({ name: 'blend', e: styles.map((_, i) => [0.6, 0.4, -0.3][i] ?? 0) });
  return vectors;
}

/** Worst differences of `shared` from `original` (two Synthesizer handles) over the style vectors;
 *  pelvis: the point of the joint that carries the body (the model's skeleton.translationJoint).
 *  The feet are locked by default, and the lock's stance decisions are thresholds of the model
 *  that a lossy packing moves: a share link carries the sender's lock for its walk, so `shared`
 *  is given `lock(e)` (the sender's lockEffect for e, by default straight from `original`) before
 *  each vector e is compared; lock = null compares each model's own lock. */
export function stimulusDifference(original, shared, { pelvisPoint = 0, vectors = styleVectors(original.styles()), lock = (e) => original.lockEffect(e) } = {}) {
  const points = original.pointCount();
  const worst = { poseCm: 0, rootPath: 0, stride: 0, cycleSeconds: 0, where: '' };
  for (const { name, e } of vectors) {
    const effect = lock?.(e);
    if (effect?.rows > 0) shared.shareLock(e, effect);
    const a = original.pointPositions(e, framesPerCycle), b = shared.pointPositions(e, framesPerCycle);
    let low = Infinity, high = -Infinity, pose = 0, root = 0;
    for (let f = 0; f < framesPerCycle; ++f) {
      const frame = f * points * 3, pelvis = frame + pelvisPoint * 3;
      root = Math.max(root, Math.hypot(...[0, 1, 2].map((c) => a[pelvis + c] - b[pelvis + c])));
      for (let p = 0; p < points; ++p) {
        const i = frame + p * 3;
        pose = Math.max(pose, Math.hypot(...[0, 1, 2].map((c) => a[i + c] - a[pelvis + c] - (b[i + c] - b[pelvis + c]))));
        low = Math.min(low, a[i + 1]);
        high = Math.max(high, a[i + 1]);
      }
    }
    const strideA = original.stride(e), strideB = shared.stride(e);
    const stride = Math.hypot(...strideA);
    worst.stride = Math.max(worst.stride, Math.hypot(...[0, 1, 2].map((c) => strideA[c] - strideB[c])) / stride);
    const poseCm = (pose / (high - low)) * 170;
    if (poseCm > worst.poseCm) [worst.poseCm, worst.where] = [poseCm, name];
    worst.rootPath = Math.max(worst.rootPath, root / stride);
    worst.cycleSeconds = Math.max(worst.cycleSeconds, Math.abs(shared.cycleSeconds(e) / original.cycleSeconds(e) - 1));
  }
  return worst;
}
