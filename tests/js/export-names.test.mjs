// Export file names (web/exports/file-names.js): a style value's decimals are not an extension.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { safeName, describeStyles } from '../../web/exports/file-names.js';

test('safeName drops a file extension but keeps the decimals of a style value', () => {
  assert.equal(safeName(`synth_${describeStyles({ angry: 1.5, sad: 0 })}`), 'synth_angry-1.50');
  assert.equal(safeName(`synth_${describeStyles({ angry: 1.5, sad: -0.25 })}`), 'synth_angry-1.50_sad--0.25');
  assert.equal(safeName('a01_neutral_1.bvh'), 'a01_neutral_1');
  assert.equal(safeName('walk.BVH'), 'walk');
  assert.equal(safeName('compare_a01 angry 2_recorded-anechoic-pca'), 'compare_a01-angry-2_recorded-anechoic-pca');
  assert.equal(safeName('…'), 'walk');
});
