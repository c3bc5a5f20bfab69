// Files opened or dropped while the demo walks are loaded: the person chooses to replace the demo
// with them or to add them to it (never mixed silently). Resolves 'replace', 'add' or 'cancel'.
import { part } from './dom.js';

export function askHowToAdd(dialog, count) {
  part(dialog, 'add-dialog-count').textContent = `${count} file${count === 1 ? '' : 's'}`;
  return new Promise((resolve) => {
    dialog.addEventListener('close', () => resolve(dialog.returnValue || 'cancel'), { once: true });
    dialog.returnValue = '';
    dialog.showModal();
  });
}
