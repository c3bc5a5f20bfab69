import { needsRoles } from './role-editor.js';
import { GridKeys } from './grid-keys.js';

// The Files panel: one row per file with what the parser found, a "use" checkbox, its label
// (actor, style, take: editable in place), and the file's diagnostics under it. Everything
// user-supplied is set as text, never as HTML. The table is one Tab stop; arrow keys move inside
// it (grid-keys.js), so 195 files do not stand between the keyboard and the rest of the page.

// A file name as text nodes with a line-break opportunity after each _ - /, so that a long
// name wraps between its parts ("a01_angry_" / "1.bvh") rather than in the middle of a word.
function breakableName(name) {
  return name.split(/(?<=[_\-/])/).flatMap((part, i) => (i ? [document.createElement('wbr'), document.createTextNode(part)] : [document.createTextNode(part)]));
}

const cycleColumn = 9; // use, file, actor, style, take, joints, frames, fps, secs, cycles

export class FileList {
  constructor({ table, summary, onSelect, onToggle, onLabel, onMapRoles }) {
    this.onMapRoles = onMapRoles;
    this.body = table.querySelector('tbody');
    this.grid = new GridKeys(table, { label: 'Files' });
    this.summary = summary;
    this.onSelect = onSelect;
    this.onToggle = onToggle;
    this.onLabel = onLabel;
    this.selectedId = null;
    this.styles = document.createElement('datalist');
    this.styles.id = 'known-styles';
    table.after(this.styles);
  }

  render(files) {
    const rows = [];
    // With the demo walks and the user's files both loaded, each name says which it is.
    const mixed = files.some((f) => f.demo) && files.some((f) => !f.demo);
    for (const file of files) {
      const row = document.createElement('tr');
      row.dataset.id = file.id;
      row.className = [file.summary ? '' : 'unusable', file.id === this.selectedId ? 'selected' : ''].join(' ').trim();
      const use = document.createElement('input');
      use.type = 'checkbox';
      use.checked = file.included && !!file.summary;
      use.disabled = !file.summary;
      use.setAttribute('aria-label', `use ${file.name} in the analysis`);
      use.addEventListener('change', () => this.onToggle(file.id, use.checked));
      const name = document.createElement('button');
      name.type = 'button';
      name.append(...breakableName(file.name));
      name.disabled = !file.summary;
      name.addEventListener('click', () => this.onSelect(file.id));
      const labelField = (field) => {
        const input = document.createElement('input');
        input.type = 'text';
        input.className = `label-${field}`;
        input.value = file[field] ?? '';
        if (field === 'style') input.setAttribute('list', 'known-styles');
        input.setAttribute('aria-label', `${field} label of ${file.name}`);
        if (file.labelError) input.setAttribute('aria-invalid', 'true');
        input.addEventListener('change', () => this.onLabel(file.id, field, input.value));
        return input;
      };
      const s = file.summary;
      const g = file.gait;
      const cycles = !s ? '—' : !g ? '…' : g.usable ? String(g.kept) : 'none';
      const cells = [use, name, labelField('actor'), labelField('style'), labelField('take'), s?.jointCount ?? '—', s?.frameCount ?? '—',
        s ? (1 / s.frameTime).toFixed(1) : '—', s ? (s.frameCount * s.frameTime).toFixed(1) : '—', cycles];
      cells.forEach((content, i) => {
        const cell = document.createElement('td');
        if (i === 1) cell.className = 'name';
        if (i === cycleColumn) {
          cell.className = g && !g.usable ? 'cycles unusable' : 'cycles';
          cell.title = !g ? 'looking for gait cycles…' : g.usable ? `${g.kept} of ${g.found} gait cycles kept` : g.reason;
        }
        if (content instanceof Node) cell.append(content);
        else cell.textContent = String(content);
        if (i === 1 && mixed) {
          cell.append(Object.assign(document.createElement('span'), {
            className: `origin-tag ${file.demo ? 'demo' : 'own'}`, textContent: file.demo ? 'demo' : 'yours' }));
        }
        if (i === 1 && (needsRoles(file) || file.roleEdits)) {
          const map = document.createElement('button');
          map.type = 'button';
          map.className = 'map-roles';
          map.textContent = file.roleEdits ? 'Roles edited' : 'Map joints…';
          map.setAttribute('aria-label', `map the joints of ${file.name}`);
          map.addEventListener('click', () => this.onMapRoles(file.id));
          cell.append(map);
        }
        row.append(cell);
      });
      rows.push(row);
      const notes = [...file.diagnostics];
      if (g && !g.usable) notes.push({ severity: 'warning', text: `${file.name}: no usable gait cycle: ${g.reason}` });
      if (file.labelError) notes.push({ severity: 'warning', text: `${file.name}: no label, not used in the analysis until one is typed in: ${file.labelError}` });
      if (notes.length) {
        const detail = document.createElement('tr');
        detail.className = 'diagnostics';
        const cell = document.createElement('td');
        cell.colSpan = cells.length;
        for (const d of notes) {
          const line = document.createElement('div');
          line.className = `diagnostic ${d.severity}`;
          line.textContent = d.text;
          cell.append(line);
        }
        detail.append(cell);
        rows.push(detail);
      }
    }
    const refocus = this.grid.hasFocus;
    this.body.replaceChildren(...rows);
    this.grid.refresh({ refocus });
    const known = [...new Set(files.map((f) => f.style).filter(Boolean))].sort();
    this.styles.replaceChildren(...known.map((k) => Object.assign(document.createElement('option'), { value: k })));
    const usable = files.filter((f) => f.summary).length;
    const included = files.filter((f) => f.summary && f.included && !f.labelError).length;
    const unlabelled = files.filter((f) => f.labelError).length;
    const broken = files.length - usable;
    this.summary.textContent = files.length
      ? `${files.length} file${files.length === 1 ? '' : 's'}: ${usable} loaded (${included} in use)` +
        (broken ? `, ${broken} with errors` : '') + (unlabelled ? `, ${unlabelled} without a label` : '') +
        (mixed ? `; ${files.filter((f) => f.demo).length} demo walks and ${files.filter((f) => !f.demo).length} of your files` : '')
      : 'No files yet.';
  }

  select(id) {
    this.selectedId = id;
    for (const row of this.body.querySelectorAll('tr[data-id]')) row.classList.toggle('selected', Number(row.dataset.id) === id);
  }
}
