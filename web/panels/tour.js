// A five-step guided tour for a first visit (a classroom): the data, the sources, Fig. 1, Fig. 2
// and the sliders. Each step opens the tab it talks about, outlines the live control or figure and
// explains it in a sentence or two, in a small non-modal dialog beside it. Skipping or finishing
// it is remembered (localStorage): it starts by itself only on a first visit; the "Tour" button
// starts it again.

export const tourKey = 'anechoic-lab.tour';

const figureCaptioned = (pattern) =>
  [...document.querySelectorAll('figure.plot')].find((f) => pattern.test(f.querySelector('figcaption')?.textContent ?? '')) ?? null;

// target(): the element to point at now (a figure once the analysis made it, else the control that makes it).
const steps = [
  {
    tab: 'tab-files', title: 'The data',
    text: 'These are the walks in use: 195 synthetic demo walks, or your own BVH files (“Open BVH files…” or drop them on the page). Each row shows a walk’s style and the gait cycles found in it.',
    target: () => document.querySelector('#files-panel .table-scroll'),
  },
  {
    tab: 'tab-analysis', title: 'The sources',
    text: 'Analyse fits every joint angle of every walk as a weighted sum of a few shared source signals, each with its own delay. The sources plot shows those signals over one gait cycle.',
    target: () => figureCaptioned(/^Source signals/) ?? document.getElementById('run-analysis'),
  },
  {
    tab: 'tab-analysis', title: 'Fig. 1: how many sources',
    text: 'Fig. 1 shows how much of the walks’ variance each method explains with 1, 2, 3… sources. With delays, three sources explain more than PCA or ICA can.',
    target: () => figureCaptioned(/Fig\. 1\b/) ?? document.getElementById('run-analysis'),
  },
  {
    tab: 'tab-analysis', title: 'Fig. 2: the delays',
    text: 'Fig. 2 shows each source’s delay at every joint: the same signal reaches different joints at different times in the cycle.',
    target: () => figureCaptioned(/Fig\. 2\b/) ?? document.getElementById('delays-note') ?? document.getElementById('run-analysis'),
  },
  {
    tab: null, title: 'The sliders',
    text: 'Each slider adds one emotional style to the neutral walk (0 = neutral, 1 = as recorded, 2 = exaggerated). The walker in the view changes as you move them.',
    target: () => {
      const sliders = document.getElementById('style-sliders');
      return sliders.childElementCount ? sliders : document.getElementById('styles-start');
    },
  },
];

function remembered() {
  try {
    return localStorage.getItem(tourKey) !== null;
  } catch {
    return false;
  }
}

function remember() {
  try {
    localStorage.setItem(tourKey, 'dismissed');
  } catch {
    // storage refused: the tour may show again on the next visit
  }
}

export class Tour {
  /** selectTab(id): opens a workflow tab; startButton: the "Tour" button. */
  constructor({ selectTab, startButton }) {
    this.selectTab = selectTab;
    this.index = -1;
    this.target = null;
    this.card = this.#makeCard();
    startButton.addEventListener('click', () => this.start());
    this.reposition = () => this.#place();
  }

  get open() {
    return this.index >= 0;
  }

  /** Starts by itself only if it was never finished or skipped here. */
  offer() {
    if (!remembered()) this.start();
  }

  start() {
    this.returnFocus = document.activeElement;
    document.body.append(this.card);
    window.addEventListener('resize', this.reposition);
    window.addEventListener('scroll', this.reposition, true);
    this.#show(0);
  }

  /** Skipped or finished: never shown by itself again. */
  close() {
    if (!this.open) return;
    remember();
    this.target?.classList.remove('tour-target');
    this.index = -1;
    this.card.remove();
    window.removeEventListener('resize', this.reposition);
    window.removeEventListener('scroll', this.reposition, true);
    delete document.body.dataset.tourStep;
    if (this.returnFocus?.isConnected) this.returnFocus.focus();
  }

  #makeCard() {
    const card = document.createElement('div');
    card.className = 'tour-card';
    card.id = 'tour';
    card.setAttribute('role', 'dialog');
    card.setAttribute('aria-labelledby', 'tour-title');
    card.setAttribute('aria-describedby', 'tour-text');
    card.innerHTML = `<p class="tour-count" id="tour-count"></p><h2 id="tour-title"></h2><p id="tour-text"></p>
      <div class="button-row"><button type="button" id="tour-back">Back</button><button type="button" id="tour-next" class="primary">Next</button>
      <button type="button" id="tour-skip">Skip the tour</button></div>`;
    const $ = (id) => card.querySelector(`#${id}`);
    $('tour-back').addEventListener('click', () => this.#show(this.index - 1));
    $('tour-next').addEventListener('click', () => (this.index === steps.length - 1 ? this.close() : this.#show(this.index + 1)));
    $('tour-skip').addEventListener('click', () => this.close());
    card.addEventListener('keydown', (event) => {
      if (event.key !== 'Escape') return;
      event.preventDefault();
      this.close();
    });
    return card;
  }

  #show(index) {
    const step = steps[index];
    this.index = index;
    if (step.tab) this.selectTab(step.tab);
    this.target?.classList.remove('tour-target');
    this.target = step.target();
    this.target?.classList.add('tour-target');
    this.target?.scrollIntoView({ block: 'nearest' });
    const $ = (id) => this.card.querySelector(`#${id}`);
    $('tour-count').textContent = `Step ${index + 1} of ${steps.length}`;
    $('tour-title').textContent = step.title;
    $('tour-text').textContent = step.text;
    $('tour-back').disabled = index === 0;
    $('tour-next').textContent = index === steps.length - 1 ? 'Done' : 'Next';
    document.body.dataset.tourStep = String(index + 1);
    this.#place();
    $('tour-next').focus();
  }

  // Beside the target: below it if there is room, else above, else over the bottom of the window.
  #place() {
    if (!this.open || !this.target) return;
    const box = this.target.getBoundingClientRect();
    const card = this.card.getBoundingClientRect();
    const margin = 8;
    const below = box.bottom + margin;
    const above = box.top - margin - card.height;
    let top = below + card.height <= innerHeight ? below : above >= 0 ? above : innerHeight - card.height - margin;
    top = Math.max(margin, top);
    const left = Math.min(Math.max(margin, box.left), innerWidth - card.width - margin);
    Object.assign(this.card.style, { top: `${top}px`, left: `${Math.max(margin, left)}px` });
  }
}
