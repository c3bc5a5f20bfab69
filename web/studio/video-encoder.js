// Frame-exact video: every frame drawn on an offscreen canvas of the stimulus's own size, handed to
// WebCodecs' VideoEncoder with its exact time k / fps (mediabunny's CanvasSource, latency mode
// 'quality': the encoder waits for each frame, none is dropped or repeated, however slow the machine)
// and muxed by mediabunny into WebM (VP9) or MP4 (H.264). Loaded on first use (mediabunny is ~260 kB).
import { Output, BufferTarget, WebMOutputFormat, Mp4OutputFormat, CanvasSource, canEncodeVideo, QUALITY_HIGH } from 'mediabunny';
import { videoFormats } from './video-formats.js';

const containers = { webm: () => new WebMOutputFormat(), mp4: () => new Mp4OutputFormat({ fastStart: 'in-memory' }) };

/** What this browser's VideoEncoder can encode at this size and rate: {webm: bool, mp4: bool} (isConfigSupported, via mediabunny). */
export async function encoderSupport(width, height, fps) {
  const out = {};
  for (const [key, { codec }] of Object.entries(videoFormats)) {
    try {
      out[key] = typeof VideoEncoder !== 'undefined' && await canEncodeVideo(codec, { width, height, frameRate: fps, quality: QUALITY_HIGH });
    } catch {
      out[key] = false;
    }
  }
  return out;
}

/**
 * Encodes `frames` frames of width x height at `fps`: draw(ctx, k) paints frame k; onProgress(k + 1)
 * after each. `signal` (AbortSignal) cancels: the output is dropped and the promise rejects with 'cancelled'.
 * Returns a Blob. `comment` goes into the file's metadata (frame count and rate).
 */
export async function encodeVideo({ format, width, height, fps, frames, draw, onProgress = () => {}, signal, comment = '' }) {
  const kind = videoFormats[format];
  if (!kind) throw new Error(`unknown video format '${format}'`);
  const canvas = new OffscreenCanvas(width, height);
  const ctx = canvas.getContext('2d', { alpha: false });
  const output = new Output({ format: containers[format](), target: new BufferTarget() });
  const source = new CanvasSource(canvas, { codec: kind.codec, quality: QUALITY_HIGH, keyFrameInterval: 1, latencyMode: 'quality' });
  output.addVideoTrack(source, { frameRate: fps });
  if (comment) output.setMetadataTags({ comment });
  await output.start();
  try {
    for (let k = 0; k < frames; k++) {
      if (signal?.aborted) throw new Error('cancelled');
      draw(ctx, k);
      await source.add(k / fps, 1 / fps);
      onProgress(k + 1);
    }
    await output.finalize();
  } catch (error) {
    await output.cancel().catch(() => {});
    throw error;
  }
  return new Blob([output.target.buffer], { type: kind.mime });
}

/** PNG images of every frame, [{name, bytes}] in frame order (names frame_00000.png ...). */
export async function encodePngFrames({ width, height, frames, draw, onProgress = () => {}, signal }) {
  const canvas = new OffscreenCanvas(width, height);
  const ctx = canvas.getContext('2d', { alpha: false });
  const digits = Math.max(5, String(frames - 1).length);
  const out = [];
  for (let k = 0; k < frames; k++) {
    if (signal?.aborted) throw new Error('cancelled');
    draw(ctx, k);
    const blob = await canvas.convertToBlob({ type: 'image/png' });
    out.push({ name: `frame_${String(k).padStart(digits, '0')}.png`, bytes: new Uint8Array(await blob.arrayBuffer()) });
    onProgress(k + 1);
  }
  return out;
}
