// A whole stimulus set as one zip: per stimulus its CSV (2-D screen and 3-D positions of every dot
// in every frame) and BVH as the core wrote them, and its video and/or PNG frames; then the core's
// manifest.json and manifest.csv, the model file they name, the design, and media.csv (every video
// or PNG folder with its frame count, fps, size and SHA-256). The worker's StimulusStudio is reset
// first, so the manifest lists exactly this set.
import { renderStimulus, stimulusStem } from './render.js';
import { ZipWriter } from './zip-writer.js';

async function sha256Hex(bytes) {
  const digest = await crypto.subtle.digest('SHA-256', bytes);
  return [...new Uint8Array(digest)].map((b) => b.toString(16).padStart(2, '0')).join('');
}

/**
 * client: the stimulus worker's WasmClient, its model = modelText. media: {video: 'webm'|'mp4'|'', png}.
 * onProgress(fraction, id). Returns {blob, stimuli: [{id, frames, fps, csvSha256}], count}.
 */
export async function makeSet({ client, design, media, appVersion, modelText, modelFile = 'model.json', signal, onProgress = () => {} }) {
  const { stimuli } = await client.call('expand', { design });
  await client.call('reset');
  const zip = new ZipWriter();
  const mediaRows = ['id,file,format,frames,fps,width,height,sha256'];
  const made = [];
  const formats = [media.video, media.png ? 'png' : ''].filter(Boolean);
  for (let i = 0; i < stimuli.length; i++) {
    if (signal?.aborted) throw new Error('cancelled');
    const stimulus = { ...(await client.call('make', { design, index: i, bvh: true })), parameters: stimuli[i].parameters };
    zip.add(`${stimulus.id}.csv`, stimulus.csv);
    zip.add(`${stimulus.id}.bvh`, stimulus.bvh);
    for (const [f, format] of formats.entries()) {
      const files = await renderStimulus(stimulus, {
        format, appVersion, signal,
        onProgress: (k) => onProgress((i + (f + k / stimulus.frames) / Math.max(1, formats.length)) / stimuli.length, stimulus.id),
      });
      for (const { name, bytes } of files) zip.add(name, bytes);
      const { width, height } = stimulus.parameters;
      const file = format === 'png' ? `${stimulusStem(stimulus)}_png/` : files[0].name;
      const hash = format === 'png' ? '' : await sha256Hex(files[0].bytes);
      mediaRows.push([stimulus.id, file, format, stimulus.frames, stimulus.fps, width, height, hash].join(','));
    }
    made.push({ id: stimulus.id, frames: stimulus.frames, fps: stimulus.fps, csvSha256: stimulus.csvSha256 });
    onProgress((i + 1) / stimuli.length, stimulus.id);
  }
  const manifest = await client.call('manifest', { design, modelFile });
  zip.add('manifest.json', manifest.json);
  zip.add('manifest.csv', manifest.csv);
  zip.add(modelFile, modelText);
  zip.add('design.json', `${JSON.stringify(JSON.parse(design), null, 1)}\n`);
  if (formats.length) zip.add('media.csv', `${mediaRows.join('\n')}\n`);
  return { blob: await zip.finish(), stimuli: made, count: stimuli.length };
}
