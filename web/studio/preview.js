// The live preview: the stimulus's own frames (the core's screen coordinates) drawn smaller on a
// canvas in the panel, frame k shown from k / fps s after the start, looping. Before playback the
// display's refresh rate is measured and the page says whether the stimulus's fps divides it.
import { paintFrame } from './frame-painter.js';
import { measureRefreshRate, describeFit } from './refresh-rate.js';

export class Preview {
  #canvas;
  #timing;
  #stimulus = null;
  #running = false;
  #hz = null;

  constructor(canvas, timing) {
    this.#canvas = canvas;
    this.#timing = timing;
  }

  get playing() {
    return this.#running;
  }

  /** The measured refresh rate (Hz), null before the first playback. */
  get refreshHz() {
    return this.#hz;
  }

  async play(stimulus) {
    this.stop();
    this.#stimulus = stimulus;
    const { width, height } = stimulus.parameters;
    const scale = Math.min(1, 640 / width);
    this.#canvas.width = Math.round(width * scale);
    this.#canvas.height = Math.round(height * scale);
    const ctx = this.#canvas.getContext('2d', { alpha: false });
    paintFrame(ctx, stimulus, 0, scale);
    this.#running = true;
    this.#timing.textContent = 'Measuring the display\'s refresh rate…';
    const { hz } = await measureRefreshRate();
    if (!this.#running || this.#stimulus !== stimulus) return;
    this.#hz = hz;
    this.#timing.textContent = describeFit(stimulus.fps, hz);
    this.#canvas.dataset.refreshHz = String(hz);
    const start = performance.now();
    const step = (now) => {
      if (!this.#running || this.#stimulus !== stimulus) return;
      const k = Math.floor(((now - start) / 1000) * stimulus.fps) % stimulus.frames;
      paintFrame(ctx, stimulus, k, scale);
      this.#canvas.dataset.frame = String(k);
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
  }

  stop() {
    this.#running = false;
  }
}
