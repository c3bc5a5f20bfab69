// The Files panel's label rule: how every file gets its actor, style and take — the command line's
// rules (`anechoic analyze --labels RULE|FILE`), applied in the worker by the same C++ code
// (parseLabels, labelsFromFile); nothing is parsed here. Single files are corrected in the table.
import { parts } from './dom.js';

const explanations = {
  '': 'The default guess from the name: <actor>_<style>_<take>, <style>_<take> or <style> (Bandai’s dataset-1_walk_<style>_<take> too).',
  style_actor_take: 'neutral_01_000.bvh → style neutral, actor 01, take 000 (the last part is the take, the one before it the actor, the rest the style).',
  actor_style_take: 'a01_angry_2.bvh → actor a01, style angry, take 2 (the first part is the actor, the last the take, the rest the style).',
  folder: 'sad/a01_2.bvh → style sad (the file’s folder), actor a01, take 2: open or drop a folder holding one folder per style.',
  pattern: 'A template with {actor}, {style}, {take} and * (anything), e.g. {actor}-{style}-T{take}, or a regular expression with named groups ' +
    '(?<style>…), (?<actor>…), (?<take>…). It must match the whole name without .bvh.',
  file: 'A CSV file with a header naming the columns file and style (actor and take optional), or JSON: [{"file", "style", "actor", "take"}].',
};

/** Wires the label rule controls inside `root` (the Files panel) to the file store. */
export function wireLabelControls(root, { store }) {
  const $ = parts(root);
  const kind = $('label-kind');
  const pattern = $('label-pattern');
  const file = $('label-file');
  const status = $('label-status');
  const explanation = document.createElement('p');
  explanation.className = 'help';
  explanation.id = 'label-explanation';
  kind.closest('.row').after(explanation);
  kind.setAttribute('aria-describedby', explanation.id);

  const showKind = () => {
    $('label-pattern-row').hidden = kind.value !== 'pattern';
    $('label-file-row').hidden = kind.value !== 'file';
    explanation.textContent = `${explanations[kind.value]} The same rules as the command line’s analyze --labels. ` +
      'Labelling all files replaces edits made in the table.';
  };
  kind.addEventListener('change', () => {
    showKind();
    status.textContent = '';
  });

  async function request() {
    if (kind.value === 'file') {
      const chosen = file.files?.[0];
      if (!chosen) throw new Error('choose a label file first');
      return { table: { fileName: chosen.name, text: await chosen.text() } };
    }
    if (kind.value === 'pattern') {
      if (!pattern.value.trim()) throw new Error('type a template or a regular expression first');
      return { rule: pattern.value.trim() };
    }
    return { rule: kind.value };
  }

  $('label-apply').addEventListener('click', async () => {
    pattern.removeAttribute('aria-invalid');
    if (!store.files.length) {
      status.textContent = 'No files to label yet.';
      return;
    }
    try {
      const { labelled, unmatched } = await store.applyLabels(await request());
      status.textContent = `${labelled} of ${labelled + unmatched.length} files labelled.` +
        (unmatched.length ? ` ${unmatched.length} did not match: they have no label and are left out of the analysis (marked in the table), ` +
          `e.g. ${unmatched[0].name}: ${unmatched[0].labelError}` : '');
    } catch (error) {
      if (kind.value === 'pattern') pattern.setAttribute('aria-invalid', 'true');
      status.textContent = `Not applied: ${error.message}`;
    }
  });

  /** The controls as the store's rule says (after a restored session). */
  function sync() {
    const { rule = '', table = null } = store.labelRule;
    kind.value = table ? 'file' : rule in explanations && rule !== 'pattern' && rule !== 'file' ? rule : 'pattern';
    if (kind.value === 'pattern') pattern.value = rule;
    showKind();
    status.textContent = table ? `Labels from ${table.fileName}.` : '';
  }
  sync();
  return { sync };
}
