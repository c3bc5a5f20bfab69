// A table as one Tab stop (the WAI-ARIA grid pattern): a roving tabindex leaves exactly one of its
// cells in the Tab order, and the arrow keys move between cells. Each enabled control of a row
// (checkbox, button, text field) is a cell of its own, a cell without one is focused itself, so
// a screen reader reads every value. Text fields take the arrow keys only while editing: Enter or
// F2 starts (as does typing a character), Enter, Escape or F2 ends it.

const pageRows = 10;

/** The focusable cells of a row, in reading order: its enabled controls, else the cell itself. */
function rowItems(row) {
  return [...row.cells].flatMap((cell) => {
    const controls = [...cell.querySelectorAll('input, button, select, a[href]')].filter((c) => !c.disabled);
    return controls.length ? controls : [cell];
  });
}

const isTextField = (el) => el.tagName === 'INPUT' && !['checkbox', 'radio', 'button', 'range'].includes(el.type);

export class GridKeys {
  #body;
  #row = 0; // the position of the one cell in the Tab order
  #column = 0;

  /** table: a <table> whose tbody rows are the grid's rows; label: what the grid is, for screen readers. */
  constructor(table, { label }) {
    this.#body = table.tBodies[0];
    table.setAttribute('role', 'grid');
    table.setAttribute('aria-label', label);
    this.#body.addEventListener('keydown', (event) => this.#key(event));
    this.#body.addEventListener('focusin', (event) => this.#focused(event.target));
    this.#body.addEventListener('focusout', (event) => delete event.target.dataset.editing);
  }

  get #rows() {
    return [...this.#body.rows];
  }

  /**
   * After the rows were replaced: the same cell (by row position) is the Tab stop again, every
   * other one is out of the Tab order, and focus returns to it when it was in the table before.
   */
  refresh({ refocus = false } = {}) {
    const rows = this.#rows;
    for (const row of rows) for (const item of rowItems(row)) item.tabIndex = -1;
    if (!rows.length) return;
    this.#row = Math.min(this.#row, rows.length - 1);
    const target = this.#item(this.#row, this.#column);
    target.tabIndex = 0;
    if (refocus) target.focus({ preventScroll: true });
  }

  /** Whether the focus is on one of the grid's cells (read before replacing its rows). */
  get hasFocus() {
    return this.#body.contains(document.activeElement);
  }

  #item(row, column) {
    const items = rowItems(this.#rows[row]);
    return items[Math.max(0, Math.min(column, items.length - 1))];
  }

  #focused(target) {
    const row = this.#rows.findIndex((r) => r.contains(target));
    if (row < 0) return;
    const column = rowItems(this.#rows[row]).indexOf(target);
    if (column < 0) return;
    for (const el of this.#body.querySelectorAll('[tabindex="0"]')) if (el !== target) el.tabIndex = -1;
    target.tabIndex = 0;
    this.#row = row;
    // A row with fewer cells (a file's diagnostics) keeps the column for the rows after it.
    if (rowItems(this.#rows[row]).length > 1 || column > 0) this.#column = column;
  }

  #key(event) {
    const target = event.target;
    const rows = this.#rows;
    const row = rows.findIndex((r) => r.contains(target));
    if (row < 0 || event.altKey || event.metaKey) return;
    if (isTextField(target) && this.#editKey(event, target)) return;
    const last = rows.length - 1;
    const width = (r) => rowItems(rows[r]).length;
    const column = rowItems(rows[row]).indexOf(target);
    const ctrl = event.ctrlKey;
    // [row, column or null (the column kept from before)]
    const moves = {
      ArrowRight: [row, Math.min(column + 1, width(row) - 1)],
      ArrowLeft: [row, Math.max(column - 1, 0)],
      ArrowDown: [Math.min(row + 1, last), null],
      ArrowUp: [Math.max(row - 1, 0), null],
      PageDown: [Math.min(row + pageRows, last), null],
      PageUp: [Math.max(row - pageRows, 0), null],
      Home: ctrl ? [0, 0] : [row, 0],
      End: ctrl ? [last, width(last) - 1] : [row, width(row) - 1],
    };
    const move = moves[event.key];
    if (!move || (ctrl && !['Home', 'End'].includes(event.key))) return;
    event.preventDefault();
    const [r, c] = move;
    if (c !== null) this.#column = c;
    const item = this.#item(r, this.#column);
    item.focus();
    item.scrollIntoView({ block: 'nearest', inline: 'nearest' });
  }

  /** A text field's own keys: true when the key was for the field (editing), not for moving. */
  #editKey(event, field) {
    const editing = field.dataset.editing === 'true';
    if (event.key === 'Enter' || event.key === 'F2' || (editing && event.key === 'Escape')) {
      // Enter keeps its own job too: the browser commits the typed label (a change event).
      if (event.key === 'F2') event.preventDefault();
      if (editing) delete field.dataset.editing;
      else field.dataset.editing = 'true';
      return true;
    }
    if (editing) return true;
    if (event.key.length === 1 && !event.ctrlKey) {
      field.dataset.editing = 'true'; // typing starts editing, as in a spreadsheet
      return true;
    }
    return false;
  }
}
