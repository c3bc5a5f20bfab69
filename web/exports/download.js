// Saving files: FileSaver.js (names: file-names.js).
import { saveAs } from 'file-saver';

export function download(content, fileName, type = 'text/plain') {
  const blob = content instanceof Blob ? content : new Blob([content], { type });
  saveAs(blob, fileName);
}
