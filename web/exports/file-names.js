// Names of exported files: they say what the file contains.

/** "angry-1.00_sad-0.50" style tag from a name → value map, dropping zeros. */
export function describeStyles(values) {
  const parts = Object.entries(values).filter(([, v]) => Math.abs(v) > 1e-9).map(([k, v]) => `${k}-${v.toFixed(2)}`);
  return parts.length ? parts.join('_') : 'neutral';
}

/** A name fit for a file name: a loaded file's extension dropped (only a real one: "angry-1.50" keeps its decimals). */
export function safeName(text) {
  return text.replace(/\.(bvh|json|csv|webm)$/i, '').replace(/[^A-Za-z0-9._-]+/g, '-').replace(/^-+|-+$/g, '') || 'walk';
}
