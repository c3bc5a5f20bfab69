// One slider per non-neutral style (−1 … 2): every move re-synthesises one cycle in the
// worker and the walker changes at the next frame. Requests are coalesced: while one is in
// flight only the latest slider values are kept.
export class StyleSliders {
  constructor({ container, resetButton, empty, onValues }) {
    this.container = container;
    this.resetButton = resetButton;
    this.empty = empty;
    this.onValues = onValues;
    this.styles = [];
    this.inputs = [];
    resetButton.addEventListener('click', () => this.setValues(this.styles.map(() => 0), true));
  }

  build(styles, values = null) {
    this.styles = styles;
    this.inputs = styles.map((style, i) => {
      const wrap = document.createElement('div');
      wrap.className = 'style-slider';
      // The label holds only the style's name, so the slider is named "angry", not "angry 0.00".
      const head = document.createElement('div');
      head.className = 'style-slider-head';
      const label = document.createElement('label');
      label.htmlFor = `style-${i}`;
      label.textContent = style;
      const out = document.createElement('output');
      out.htmlFor = `style-${i}`;
      head.append(label, out);
      const input = document.createElement('input');
      input.type = 'range';
      input.id = `style-${i}`;
      input.min = '-1';
      input.max = '2';
      input.step = '0.05';
      input.value = String(values?.[i] ?? 0);
      input.dataset.style = style;
      const show = () => { out.textContent = Number(input.value).toFixed(2); };
      show();
      input.addEventListener('input', () => {
        show();
        this.onValues(this.values);
      });
      wrap.append(head, input);
      return { input, wrap, show };
    });
    this.container.replaceChildren(...this.inputs.map((i) => i.wrap));
    this.empty.hidden = styles.length > 0;
    this.resetButton.disabled = !styles.length;
  }

  get values() {
    return this.inputs.map(({ input }) => Number(input.value));
  }

  /** {style: value} for file names and share links. */
  get named() {
    return Object.fromEntries(this.styles.map((s, i) => [s, this.values[i]]));
  }

  setValues(values, notify = false) {
    this.inputs.forEach(({ input, show }, i) => {
      input.value = String(values[i] ?? 0);
      show();
    });
    if (notify) this.onValues(this.values);
  }
}

/** Runs `task(latest)` one at a time, always with the newest argument. */
export function coalesce(task) {
  let running = false;
  let pending = null;
  return async function request(argument) {
    pending = argument;
    if (running) return;
    running = true;
    try {
      while (pending !== null) {
        const next = pending;
        pending = null;
        await task(next);
      }
    } finally {
      running = false;
    }
  };
}
