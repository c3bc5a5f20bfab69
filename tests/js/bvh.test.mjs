// The wasm BVH parser from JS: diagnostics cross the boundary intact, bytes and strings give
// the same motion, the writer round-trips, and on every case where three.js BVHLoader throws
// or is silently wrong (../shared/data/README.md) we read the data or say what is wrong.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, existsSync } from 'node:fs';
import { join } from 'node:path';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { loadWasm, sharedData } from '../support/wasm.mjs';

const wasm = await loadWasm();
const edge = join(sharedData, 'bvh-edge');
const skip = existsSync(edge) ? false : `shared data absent at ${sharedData}`;

const small = [
  'HIERARCHY', 'ROOT Hips', '{', '  OFFSET 0 0 0', '  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation',
  '  JOINT Knee', '  {', '    OFFSET 0 -10 0', '    CHANNELS 3 Zrotation Xrotation Yrotation',
  '    End Site', '    {', '      OFFSET 0 -10 0', '    }', '  }', '}',
  'MOTION', 'Frames: 2', 'Frame Time: 0.5', '0 90 0 0 0 0 0 0 0', '5 90 0 90 0 0 0 0 90', '',
].join('\n');

function parse(text, name = 'test.bvh') {
  const { motion, diagnostics } = wasm.parseBvh(text, name);
  const summary = motion
    ? { frames: motion.frameCount, joints: motion.jointNames(), values: Array.from(motion.channelValues()) }
    : null;
  motion?.delete();
  return { summary, diagnostics };
}

// What three.js makes of a text: an exception, or its frame count, bone names, duration and
// the first keyframe value of each track.
function three(text) {
  const quiet = { error: console.error, warn: console.warn };
  let complaints = 0;
  console.error = console.warn = () => { complaints += 1; };
  try {
    const { skeleton, clip } = new BVHLoader().parse(text);
    return { frames: clip.tracks[0].times.length, duration: clip.duration, bones: skeleton.bones.map((b) => b.name),
      values: clip.tracks.flatMap((t) => Array.from(t.values)), complaints };
  } catch (error) {
    return { threw: error.message };
  } finally {
    Object.assign(console, quiet);
  }
}

const read = (file) => readFileSync(join(edge, file), 'utf8');

test('diagnostics cross to JS with file, line, column, severity and text', () => {
  const { summary, diagnostics } = parse(small.replace('5 90 0 90 0 0 0 0 90', '5 90 0 90 0 0 0 0 9,5'), 'broken.bvh');
  assert.equal(summary, null);
  assert.deepEqual(diagnostics, [{
    severity: 'error', file: 'broken.bvh', line: 20, column: 19,
    message: "frame 2, Yrotation of joint 'Knee': '9,5' uses a decimal comma; BVH needs a decimal point (9.5)",
    text: "broken.bvh:20:19: error: frame 2, Yrotation of joint 'Knee': '9,5' uses a decimal comma; BVH needs a decimal point (9.5)",
  }]);
  // readBvh throws a JS Error carrying the same text.
  assert.throws(() => wasm.readBvh(small.replace('5 90 0 90', '5 90 0 nan'), 'nan.bvh'),
    { message: "nan.bvh:20:8: error: frame 2, Zrotation of joint 'Hips': 'nan' is NaN (not a number); every value must be a finite number" });
  // A warning comes with a usable motion.
  const cut = parse(small.slice(0, small.indexOf(' 0 0 90')), 'cut.bvh');
  assert.equal(cut.summary.frames, 1);
  assert.equal(cut.diagnostics.length, 1);
  assert.equal(cut.diagnostics[0].severity, 'warning');
  assert.equal(cut.diagnostics[0].line, 20);
});

test('parseBvhBytes reads UTF-8 bytes to the same motion as parseBvh reads the string', () => {
  const text = '\uFEFF' + small.replace('ROOT Hips', 'ROOT Hüfte:ß').replaceAll('\n', '\r\n');
  const fromString = wasm.parseBvh(text, 's.bvh');
  const fromBytes = wasm.parseBvhBytes(new TextEncoder().encode(text), 'b.bvh');
  try {
    assert.deepEqual(fromBytes.diagnostics, []);
    assert.deepEqual(fromBytes.motion.jointNames(), ['Hüfte:ß', 'Knee']);
    assert.deepEqual(fromBytes.motion.jointNames(), fromString.motion.jointNames());
    assert.deepEqual(fromBytes.motion.channelValues(), fromString.motion.channelValues());
  } finally {
    fromString.motion.delete();
    fromBytes.motion.delete();
  }
  const broken = wasm.parseBvhBytes(new TextEncoder().encode('HIERARCHY\nROOT A\n{\n'), 'x.bvh');
  assert.equal(broken.motion, null);
  assert.match(broken.diagnostics[0].text, /^x\.bvh:4:1: error: unbalanced braces: the file ends inside joint 'A'/);
});

test('toBvh round-trips through three.js and our parser', () => {
  const { motion } = wasm.parseBvh(small, 'small.bvh');
  try {
    const written = motion.toBvh(9);
    const again = parse(written);
    assert.deepEqual(again.diagnostics, []);
    assert.deepEqual(again.summary.values, Array.from(motion.channelValues()));
    const theirs = three(written);
    assert.equal(theirs.frames, 2);
    assert.deepEqual(theirs.bones, ['Hips', 'Knee', 'ENDSITE']);
  } finally {
    motion.delete();
  }
});

// ---- every case of ../shared/data/README.md where three.js fails ----------------------

test('missing MOTION: three.js throws, we name the line', { skip }, () => {
  const text = read('synthetic/synthetic_missing_motion.bvh');
  assert.ok(three(text).threw);
  const { diagnostics } = parse(text);
  assert.equal(diagnostics[0].line, 119);
  assert.match(diagnostics[0].message, /no MOTION section/);
});

test('zero frames: three.js throws, we say there is no motion', { skip }, () => {
  const text = read('synthetic/synthetic_zero_frames.bvh');
  assert.ok(three(text).threw);
  const { summary, diagnostics } = parse(text);
  assert.equal(summary, null);
  assert.equal(diagnostics[0].line, 120);
  assert.match(diagnostics[0].message, /declares 0 frames and holds none/);
});

test('truncated files: three.js throws, we keep the complete frames and warn', { skip }, () => {
  for (const [file, frames, line] of [
    ['derived/derived_truncated__threejs_pirouette_4bd7c4d_declares592_has3.bvh', 3, 123],
    ['synthetic/synthetic_truncated_last_frame.bvh', 1, 123],
    ['synthetic/synthetic_frames_declared_gt_lines.bvh', 2, 120],
  ]) {
    const text = read(file);
    assert.ok(three(text).threw, file);
    const { summary, diagnostics } = parse(text);
    assert.equal(summary.frames, frames, file);
    assert.equal(diagnostics.length, 1, file);
    assert.equal(diagnostics[0].severity, 'warning', file);
    assert.equal(diagnostics[0].line, line, file);
  }
});

test('multiple roots: three.js throws, we read both skeletons and their columns', { skip }, () => {
  const text = read('synthetic/synthetic_multiple_roots.bvh');
  assert.ok(three(text).threw);
  const { summary, diagnostics } = parse(text);
  assert.deepEqual(diagnostics, []);
  assert.equal(summary.joints.length, 36);
  assert.equal(summary.joints[18], 'Hips2');
  assert.equal(summary.values.length, 2 * 114);
});

test('all frames on one line: three.js throws, we count values and read both frames', { skip }, () => {
  const text = read('synthetic/synthetic_frames_on_one_line.bvh');
  assert.ok(three(text).threw);
  const ours = parse(text).summary;
  const reference = parse(read('real/blank_lines_tab_separated_2frames__bvhio_example.bvh')).summary;
  assert.equal(ours.frames, 2);
  assert.deepEqual(ours.values, reference.values);
});

test('decimal commas: three.js silently gives duration 0, we say "decimal comma" and where', { skip }, () => {
  const text = read('synthetic/synthetic_comma_decimals.bvh');
  const theirs = three(text);
  assert.ok(theirs.threw || theirs.duration === 0, JSON.stringify(theirs));
  const { summary, diagnostics } = parse(text);
  assert.equal(summary, null);
  assert.equal(diagnostics[0].line, 121);
  assert.equal(diagnostics[0].column, 13);
  assert.match(diagnostics[0].message, /decimal comma/);
});

test('NaN values: three.js silently keeps NaN, we give an error naming line and column', { skip }, () => {
  const text = read('synthetic/synthetic_nan_values.bvh');
  const theirs = three(text);
  assert.ok(!theirs.threw);
  const { summary, diagnostics } = parse(text);
  assert.equal(summary, null);
  assert.equal(diagnostics[0].severity, 'error');
  assert.equal(diagnostics[0].line, 122);
  assert.equal(diagnostics[0].column, 18);
  assert.match(diagnostics[0].message, /'nan' is NaN/);
});

test('lower-case keywords: three.js r187 logs errors (yet computes the data), we read them as keywords', { skip }, () => {
  // ../shared/data/README.md calls three.js silently wrong here; r187 in fact gets the same
  // values but logs "Expected OFFSET/CHANNELS/MOTION" errors. We accept the keywords outright.
  const text = read('synthetic/synthetic_lowercase_keywords.bvh');
  const referenceText = read('real/blank_lines_tab_separated_2frames__bvhio_example.bvh');
  const theirs = three(text);
  assert.ok(theirs.complaints > 0);
  assert.equal(three(referenceText).complaints, 0);
  const ours = parse(text);
  assert.deepEqual(ours.diagnostics, []);
  assert.deepEqual(ours.summary, parse(referenceText).summary);
});

test('fewer frames declared than present: three.js silently drops frames, we read all and warn', { skip }, () => {
  const text = read('synthetic/synthetic_frames_declared_lt_lines.bvh');
  assert.equal(three(text).frames, 1);
  const { summary, diagnostics } = parse(text);
  assert.equal(summary.frames, 2);
  assert.equal(diagnostics[0].severity, 'warning');
  assert.match(diagnostics[0].message, /declares 1 frame but holds 2/);
});
