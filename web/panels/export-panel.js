// The Export panel: video of the view and point-light marker CSV (more exports join as the model does).
import { recordCanvas } from '../exports/video.js';
import { pointLightCsv } from '../exports/point-light-csv.js';
import { download, safeName } from '../exports/download.js';
import { parts } from './dom.js';

export function wireExportPanel(root, { stage, viewer, currentName, setStatus }) {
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

  pointsButton.addEventListener('click', () => {
    const [width, height] = size();
    const csv = pointLightCsv(stage, { width, height });
    download(csv, `${safeName(currentName())}_point-lights_${stage.view}-view_${stage.inPlace ? 'in-place' : 'travel'}.csv`, 'text/csv');
  });

  return {
    enable(on) {
      videoButton.disabled = !on;
      pointsButton.disabled = !on;
    },
  };
}
