// The studio's parameter form, made from parameter-fields.js: fill(parameters) shows the core's
// values, read() gives the parameters as typed (numbers that do not parse are passed on as text,
// so the core's reader names the field that is wrong).
import { parameterGroups, dotOnlyFields } from './parameter-fields.js';

const idOf = (name) => `stim-${name}`;

function element(tag, props = {}, children = []) {
  const e = Object.assign(document.createElement(tag), props);
  e.append(...children);
  return e;
}

function input(field) {
  if (field.kind === 'choice') {
    return element('select', { id: idOf(field.name) }, field.options.map(([value, text]) => element('option', { value, textContent: text })));
  }
  if (field.kind === 'flag') return element('input', { id: idOf(field.name), type: 'checkbox' });
  if (field.kind === 'colour') return element('input', { id: idOf(field.name), type: 'color' });
  if (field.kind === 'number') return element('input', { id: idOf(field.name), type: 'number', step: String(field.step), inputMode: 'decimal' });
  return element('input', { id: idOf(field.name), type: 'text', spellcheck: false });
}

function row(field) {
  const control = input(field);
  if (field.help) control.title = field.help;
  const unit = field.unit ? ` (${field.unit})` : '';
  if (field.kind === 'flag') return element('div', { className: 'row' }, [element('label', {}, [control, ` ${field.label}`])]);
  const parts = [element('label', { htmlFor: control.id, textContent: `${field.label}${unit}` }), control];
  if (field.withUnit) {
    parts.push(element('select', { id: idOf(field.withUnit), ariaLabel: `${field.label} unit` },
      field.units.map(([value, text]) => element('option', { value, textContent: text }))));
  }
  return element('div', { className: 'row' }, parts);
}

const asNumber = (text) => (text.trim() !== '' && Number.isFinite(Number(text)) ? Number(text) : text);

export class DisplayForm {
  constructor(root) {
    this.root = root;
    root.replaceChildren(...parameterGroups.map(([legend, fields]) =>
      element('fieldset', {}, [element('legend', { textContent: legend }), ...fields.map(row)])));
    this.fields = parameterGroups.flatMap(([, fields]) => fields);
    const note = element('p', { id: 'stim-display-note', className: 'help', textContent: 'Mannequin: the walker\'s body, drawn by ' +
      'the dots\' camera at the dots\' frame times; inversion, mirroring, facing and travel apply to it. Spatial and phase ' +
      'scrambling, limited-lifetime dots and noise dots are manipulations of dots only: they are off with the mannequin.' });
    this.#control('display').closest('.row').after(note);
    this.#control('display').addEventListener('change', () => this.#showDisplay(true));
  }

  // The dot-only manipulations are disabled with the mannequin (and switched off when it is chosen).
  #showDisplay(chosen) {
    const body = this.#control('display').value === 'mannequin';
    for (const name of dotOnlyFields) {
      const control = this.#control(name);
      control.disabled = body;
      if (body && chosen && control.type === 'checkbox' && name !== 'noisePhase') control.checked = false;
      if (body && chosen && (name === 'lifetimeDots' || name === 'noiseDots')) control.value = '0';
    }
  }

  #control(name) {
    return this.root.querySelector(`#${idOf(name)}`);
  }

  /** Shows `parameters` (the core's JSON of one stimulus). */
  fill(parameters) {
    for (const field of this.fields) {
      const control = this.#control(field.name);
      const value = parameters[field.name];
      if (field.kind === 'flag') control.checked = Boolean(value);
      else if (field.kind === 'list' || field.kind === 'triple') control.value = value.join(', ');
      else control.value = String(value);
      if (field.withUnit) this.#control(field.withUnit).value = parameters[field.withUnit];
    }
    this.#showDisplay(false);
  }

  /** The parameters as the person set them (every field). */
  read() {
    const out = {};
    for (const field of this.fields) {
      const control = this.#control(field.name);
      const text = control.value;
      if (field.kind === 'flag') out[field.name] = control.checked;
      else if (field.kind === 'number') out[field.name] = asNumber(text);
      else if (field.kind === 'list') out[field.name] = text.split(',').map((s) => s.trim()).filter(Boolean);
      else if (field.kind === 'triple') out[field.name] = text.split(',').map((s) => asNumber(s));
      else out[field.name] = text;
      if (field.withUnit) out[field.withUnit] = this.#control(field.withUnit).value;
    }
    return out;
  }
}
