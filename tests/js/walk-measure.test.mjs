// The independent walk measure of issue #15 (tests/support/walk-measure.mjs) on figures with a
// known answer (three.js keeps keyframes as float32: 1e-3 cm/s), and on the recorded Bandai
// walks (the range for real data).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { measureWalk } from '../support/walk-measure.mjs';
import { sharedData } from '../support/wasm.mjs';

// Two legs hanging from a root that moves at `speed` cm/s along Z at 100 fps; the right foot
// is lifted by `lift` cm (its hip higher).
function slidingFigure({ speed, lift = 0, frames = 50 }) {
  const rot = 'Zrotation Xrotation Yrotation';
  const leg = (side, x, y) => `  JOINT ${side}UpLeg
  {
    OFFSET ${x} ${y} 0
    CHANNELS 3 ${rot}
    JOINT ${side}Foot
    {
      OFFSET 0 -80 0
      CHANNELS 3 ${rot}
      End Site
      {
        OFFSET 0 -8 12
      }
    }
  }`;
  const lines = ['HIERARCHY', 'ROOT Hips', '{', '  OFFSET 0 0 0', `  CHANNELS 6 Xposition Yposition Zposition ${rot}`];
  lines.push(leg('Left', 10, 0), leg('Right', -10, lift), '}', 'MOTION', `Frames: ${frames}`, 'Frame Time: 0.01');
  for (let f = 0; f < frames; ++f) lines.push(`0 88 ${speed * f * 0.01} ${Array(15).fill(0).join(' ')}`);
  return lines.join('\n') + '\n';
}

test('a figure sliding on both feet slips at its speed, both feet in stance', () => {
  const m = measureWalk(slidingFigure({ speed: 40 }));
  assert.ok(Math.abs(m.slipMedian - 40) < 1e-3, `${m.slipMedian}`);
  assert.ok(Math.abs(m.slip90 - 40) < 1e-3, `${m.slip90}`);
  assert.equal(m.balance, 1);
  assert.equal(m.penetration, 0);
});

test('a standing figure does not slip; a foot held 10 cm up is never in stance', () => {
  const m = measureWalk(slidingFigure({ speed: 0, lift: 10 }));
  assert.equal(m.slipMedian, 0);
  assert.equal(m.balance, 0);
  assert.deepEqual(m.stance, [50, 0]);
});

const bandai = join(sharedData, 'bandai-d1-walk');
test('recorded Bandai walks: the issue measured 1-7 cm/s median, 6-32 cm/s at the 90th percentile', {
  skip: existsSync(bandai) ? false : `shared data absent at ${sharedData}`,
}, () => {
  for (const style of ['normal_001', 'angry_001', 'sad_001', 'old_001', 'proud_001']) {
    const m = measureWalk(readFileSync(join(bandai, `dataset-1_walk_${style}.bvh`), 'utf8'));
    assert.ok(m.slipMedian < 7 && m.slip90 < 35, `${style}: ${m.slipMedian} / ${m.slip90}`);
    assert.ok(m.balance > 0.8, `${style}: balance ${m.balance}`);
    assert.ok(m.penetration < 1, `${style}: penetration ${m.penetration}`);
  }
});
