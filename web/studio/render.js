// One made stimulus (the core's screen coordinates) to its files: a WebM or MP4 video or a PNG
// sequence, every frame drawn offscreen at the stimulus's own size, as dots or (display mannequin)
// as the body seen by the dots' camera. Every name states the frame count and rate, and so does the
// video's metadata comment.
import { paintFrame } from './frame-painter.js';
import { videoFormats } from './video-formats.js';

/** `s001_90frames_30fps`: what every file of a stimulus is named after. */
export function stimulusStem(stimulus) {
  return `${stimulus.id}_${stimulus.frames}frames_${stimulus.fps}fps`;
}

/** The sentence the video's metadata carries. */
export function timingComment(stimulus, appVersion) {
  const { width, height } = stimulus.parameters;
  return `${stimulus.id}: ${stimulus.frames} frames at ${stimulus.fps} fps (frame k at k/${stimulus.fps} s), ` +
    `${width}x${height} px, shown as ${stimulus.body ? 'a mannequin' : 'dots'}, made by Anechoic Lab ${appVersion}`;
}

/**
 * format: 'webm' | 'mp4' | 'png'. Returns [{name, bytes}] (one video file, or one PNG per frame
 * in a folder named after the stimulus).
 */
export async function renderStimulus(stimulus, { format, appVersion, signal, onProgress }) {
  const { width, height } = stimulus.parameters;
  const painter = stimulus.body ? new (await import('./mannequin-painter.js')).MannequinPainter(stimulus) : null;
  const draw = painter ? (ctx, k) => painter.paint(ctx, k) : (ctx, k) => paintFrame(ctx, stimulus, k);
  const job = { width, height, fps: stimulus.fps, frames: stimulus.frames, signal, onProgress, draw };
  const stem = stimulusStem(stimulus);
  try {
    const { encodeVideo, encodePngFrames } = await import('./video-encoder.js');
    if (format === 'png') {
      const frames = await encodePngFrames(job);
      return frames.map(({ name, bytes }) => ({ name: `${stem}_png/${name}`, bytes }));
    }
    const blob = await encodeVideo({ ...job, format, comment: timingComment(stimulus, appVersion) });
    return [{ name: `${stem}.${videoFormats[format].extension}`, bytes: new Uint8Array(await blob.arrayBuffer()) }];
  } finally {
    painter?.dispose();
  }
}
