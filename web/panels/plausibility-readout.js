// The plausibility readout under the style sliders (issue #15, item 4): the grade of the walk the
// viewer shows (green / amber / red, in words as well as colour) with the reason, and every check
// in a details list. The report comes with each re-synthesised cycle (the core's
// plausibility.hpp measures that same cycle), so a slider move costs no extra synthesis.

const gradeWords = { green: 'plausible', amber: 'check', red: 'implausible' };

export class PlausibilityReadout {
  #root;
  #headline;
  #list;

  /** root: the empty readout element (hidden until a report arrives). */
  constructor(root) {
    this.#root = root;
    const details = document.createElement('details');
    const summary = document.createElement('summary');
    this.#headline = Object.assign(document.createElement('span'), { className: 'plausibility-headline' });
    summary.append(this.#headline);
    this.#list = Object.assign(document.createElement('ul'), { className: 'plausibility-checks' });
    details.append(summary, this.#list);
    root.replaceChildren(details);
    root.hidden = true;
  }

  /** report: the parsed plausibility JSON (docs/cli.md, anechoic-synth's plausibility), or null to hide. */
  show(report) {
    this.#root.hidden = !report;
    if (!report) return;
    this.#root.dataset.grade = report.grade;
    this.#headline.textContent = `Plausibility: ${report.grade} (${gradeWords[report.grade] ?? report.grade}) — ${report.summary}`;
    this.#list.replaceChildren(...report.checks.map((check) => {
      const item = Object.assign(document.createElement('li'), { className: `grade-${check.grade}` });
      item.textContent = `${check.grade}: ${check.name} — ${check.reason}`;
      item.dataset.check = check.name;
      return item;
    }));
  }
}
