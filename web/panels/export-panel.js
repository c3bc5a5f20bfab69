// The Export panel: video of the view and point-light marker CSV (more exports join as the model does).
import { recordCanvas } from '../exports/video.js';
import { pointLightCsv } from '../exports/point-light-csv.js';
import { download } from '../exports/download.js';
import { safeName } from '../exports/file-names.js';
import { parts } from './dom.js';

// markerMotion(): null, or {motion, tag} for the marker CSV instead of the frames shown (the
// synthesised walk at the asked frame rate and cycles; the tag goes into the file name).
export function wireExportPanel(root, { stage, viewer, currentName, setStatus, markerMotion = async () => null }) {
  const $ = parts(root);
  const videoButton = $('export-video');
  const pointsButton = $('export-points');
  const size = () => $('video-size').value.split('x').map(Number);

  videoButton.addEventListener('click', async () => {
    const seconds = Math.max(1, Math.min(60, Number($('video-seconds').value) || 4));
    const [width, height] = size();
    videoButton.disabled = true;
    setStatus(`Recording ${seconds} s of video at ${width}×${height}…`);
    try {
      const blob = await recordCanvas(viewer, { seconds, width, height });
      download(blob, `${safeName(currentName())}_${stage.mode}_${stage.view}_${width}x${height}_${seconds}s.webm`);
      setStatus(`Saved a ${(blob.size / 1e6).toFixed(1)} MB video`);
    } catch (error) {
      setStatus(`Video failed: ${error.message}`);
    } finally {
      videoButton.disabled = false;
    }
  });

  pointsButton.addEventListener('click', async () => {
    const [width, height] = size();
    const name = safeName(currentName());
    try {
      const other = await markerMotion();
      const csv = pointLightCsv(stage, { width, height, motion: other?.motion });
      download(csv, `${name}${other ? `_${other.tag}` : ''}_point-lights_${stage.view}-view_${stage.inPlace ? 'in-place' : 'travel'}.csv`, 'text/csv');
    } catch (error) {
      setStatus(`Marker CSV failed: ${error.message}`);
    }
  });

  return {
    enable(on) {
      videoButton.disabled = !on;
      pointsButton.disabled = !on;
    },
  };
}
