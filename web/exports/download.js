// Saving files: FileSaver.js, with names that say what they contain.
import { saveAs } from 'file-saver';

export function download(content, fileName, type = 'text/plain') {
  const blob = content instanceof Blob ? content : new Blob([content], { type });
  saveAs(blob, fileName);
}

/** "angry-1.0_sad-0.5" style tag from a name → value map, dropping zeros. */
export function describeStyles(values) {
  const parts = Object.entries(values).filter(([, v]) => Math.abs(v) > 1e-9).map(([k, v]) => `${k}-${v.toFixed(2)}`);
  return parts.length ? parts.join('_') : 'neutral';
}

export function safeName(text) {
  return text.replace(/\.[^.]*$/, '').replace(/[^A-Za-z0-9._-]+/g, '-').replace(/^-+|-+$/g, '') || 'walk';
}
