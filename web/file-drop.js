// Files arrive by drag-and-drop (files or whole folders) or from file pickers; all end in onFiles(File[]).
export function acceptFiles({ zone, inputs, onFiles }) {
  const hasFiles = (event) => Array.from(event.dataTransfer?.types ?? []).includes('Files');
  zone.addEventListener('dragover', (event) => {
    if (!hasFiles(event)) return;
    event.preventDefault();
    event.dataTransfer.dropEffect = 'copy';
    zone.classList.add('dragging');
  });
  zone.addEventListener('dragleave', (event) => {
    if (event.target === zone) zone.classList.remove('dragging');
  });
  zone.addEventListener('drop', async (event) => {
    event.preventDefault();
    zone.classList.remove('dragging');
    const entries = Array.from(event.dataTransfer?.items ?? [], (item) => item.webkitGetAsEntry?.()).filter(Boolean);
    const files = entries.some((e) => e.isDirectory)
      ? (await Promise.all(entries.map(readEntry))).flat()
      : Array.from(event.dataTransfer?.files ?? []);
    if (files.length) onFiles(files);
  });
  for (const input of inputs) {
    input.addEventListener('change', () => {
      const files = Array.from(input.files ?? []);
      input.value = '';
      if (files.length) onFiles(files);
    });
  }
}

// A dropped folder: every file in it and its subfolders.
async function readEntry(entry) {
  if (entry.isFile) {
    const file = await new Promise((resolve, reject) => entry.file(resolve, reject));
    // A dropped folder's files have no webkitRelativePath: keep the path (the "folder per style" labels read it).
    file.relativePath = entry.fullPath.replace(/^\//, '');
    return [file];
  }
  const reader = entry.createReader();
  const children = [];
  for (;;) {
    const batch = await new Promise((resolve, reject) => reader.readEntries(resolve, reject));
    if (!batch.length) break;
    children.push(...batch);
  }
  return (await Promise.all(children.map(readEntry))).flat();
}

// Larger files would not fit the worker's memory next to their parsed values.
export const maxFileBytes = 200 * 2 ** 20;

/**
 * Dropped or picked files sorted for the file store: BVH files to parse ({name, text()}), errors
 * for BVH files over the size limit, and the count of other files (ignored).
 */
export function sortDropped(files) {
  const isBvh = (f) => /\.bvh$/i.test(f.name);
  const tooLarge = files.filter((f) => isBvh(f) && f.size > maxFileBytes);
  const bvh = files.filter((f) => isBvh(f) && f.size <= maxFileBytes)
    .map((f) => ({ name: f.webkitRelativePath || f.relativePath || f.name, text: () => f.text() }));
  return {
    bvh,
    problems: tooLarge.map((f) => ({ severity: 'error',
      text: `${f.name}: error: the file is ${(f.size / 2 ** 20).toFixed(0)} MB; the browser app reads BVH files up to 200 MB (use the command-line tool for larger ones)` })),
    ignored: files.length - bvh.length - tooLarge.length,
  };
}
