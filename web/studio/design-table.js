// The design table: factors (a name, the parameter it sets, its levels) and repetitions, turned into
// the core's design document (docs/stimuli.md, "Design documents") around the form's base
// parameters. Levels are typed as a person writes them: "0, 0.5, 1", "troje15, all", or a JSON array
// (needed for factors without a parameter, whose levels are objects of parameters).

/** "0, 0.5, 1" -> [0, 0.5, 1]; "a, b" -> ['a', 'b']; '[{...}, {...}]' -> the array. Throws naming the factor. */
export function parseLevels(text, factor) {
  const trimmed = text.trim();
  if (trimmed.startsWith('[')) {
    let levels;
    try {
      levels = JSON.parse(trimmed);
    } catch (error) {
      throw new Error(`factor '${factor}': the levels are not a valid JSON array (${error.message})`);
    }
    if (!Array.isArray(levels)) throw new Error(`factor '${factor}': the levels must be an array`);
    return levels;
  }
  return trimmed.split(',').map((s) => s.trim()).filter(Boolean).map((s) => {
    if (/^(true|false)$/.test(s)) return s === 'true';
    return s !== '' && Number.isFinite(Number(s)) ? Number(s) : s;
  });
}

/** Factor parameters offered in the table ('' = levels are objects of parameters). */
export function parameterChoices(styles) {
  return [
    ...styles.map((s) => [`style.${s}`, `style: ${s}`]), ['display', 'show as (dots, mannequin)'],
    ['azimuthDeg', 'azimuth (°)'], ['elevationDeg', 'elevation (°)'], ['facingDeg', 'facing (°)'], ['dotSet', 'dot set'],
    ['projection', 'projection'], ['walkerHeight', 'walker height'], ['speed', 'speed (×)'], ['startPhase', 'start phase (cycles)'],
    ['fps', 'frame rate (fps)'], ['seed', 'seed'], ['', 'several parameters (levels: JSON objects)'],
  ];
}

function element(tag, props = {}, children = []) {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
}

export class DesignTable {
  #body;
  #styles = [];
  #onChange;

  constructor(table, { onChange }) {
    this.#body = table.tBodies[0];
    this.#onChange = onChange;
  }

  /** The model's styles (the style.* choices). */
  setStyles(styles) {
    this.#styles = styles;
    for (const row of this.#body.rows) this.#fillChoices(row.querySelector('select'), row.querySelector('select').value);
  }

  #fillChoices(select, value) {
    select.replaceChildren(...parameterChoices(this.#styles).map(([v, text]) => element('option', { value: v, textContent: text })));
    select.value = value;
  }

  /** Adds a factor row (`levels` as text). */
  addFactor({ name = '', parameter = 'azimuthDeg', levels = '' } = {}) {
    const n = this.#body.rows.length + 1;
    const nameInput = element('input', { type: 'text', value: name, ariaLabel: `factor ${n} name`, spellcheck: false });
    const select = element('select', { ariaLabel: `factor ${n} parameter` });
    this.#fillChoices(select, parameter);
    const levelsInput = element('input', { type: 'text', value: levels, ariaLabel: `factor ${n} levels`, spellcheck: false });
    const remove = element('button', { type: 'button', textContent: 'Remove', ariaLabel: `remove factor ${n}` });
    const row = element('tr', {}, [nameInput, select, levelsInput, remove].map((c) => element('td', {}, [c])));
    remove.addEventListener('click', () => {
      row.remove();
      this.#onChange();
    });
    for (const c of [nameInput, select, levelsInput]) c.addEventListener('change', () => this.#onChange());
    this.#body.append(row);
    this.#onChange();
  }

  /** Shows a design's factors (from a manifest). */
  fill(factors) {
    this.#body.replaceChildren();
    for (const f of factors) this.addFactor({ name: f.name, parameter: f.parameter ?? '', levels: JSON.stringify(f.levels) });
  }

  /** The factors as the core reads them. */
  factors() {
    return [...this.#body.rows].map((row) => {
      const [name, parameter, levels] = [...row.querySelectorAll('input, select')].map((c) => c.value);
      const factor = { name: name.trim(), levels: parseLevels(levels, name.trim()) };
      if (parameter) factor.parameter = parameter;
      return factor;
    });
  }
}
