// The live preview: the stimulus's own frames (the core's screen coordinates) drawn smaller on a
// canvas in the panel, frame k shown from k / fps s after the start, looping. Before playback the
// display's refresh rate is measured and the page says whether the stimulus's fps divides it. A
// stimulus shown as a mannequin is drawn by mannequin-painter.js with the core's camera.
import { paintFrame } from './frame-painter.js';
import { measureRefreshRate, describeFit } from './refresh-rate.js';

export class Preview {
  #canvas;
  #timing;
  #stimulus = null;
  #running = false;
  #hz = null;
  #painter = null;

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

  /** Plays `stimulus`; returns, for a mannequin, how far (px) its joints land from the dots in frame 0. */
  async play(stimulus) {
    this.stop();
    this.#stimulus = stimulus;
    delete this.#canvas.dataset.frame;  // set again by this playback's first frame
    const { width, height } = stimulus.parameters;
    const scale = Math.min(1, 640 / width);
    this.#canvas.width = Math.round(width * scale);
    this.#canvas.height = Math.round(height * scale);
    const ctx = this.#canvas.getContext('2d', { alpha: false });
    let registration = null;
    if (stimulus.body) {
      const { MannequinPainter } = await import('./mannequin-painter.js');
      this.#painter = new MannequinPainter(stimulus);
      registration = this.#painter.registrationPx(0);
      this.#canvas.dataset.registrationPx = String(registration);
    } else {
      delete this.#canvas.dataset.registrationPx;
    }
    const painter = this.#painter;
    const paint = (k) => (painter ? painter.paint(ctx, k) : paintFrame(ctx, stimulus, k, scale));
    paint(0);
    this.#running = true;
    this.#timing.textContent = 'Measuring the display\'s refresh rate…';
    const { hz } = await measureRefreshRate();
    if (!this.#running || this.#stimulus !== stimulus) return registration;
    this.#hz = hz;
    this.#timing.textContent = describeFit(stimulus.fps, hz);
    this.#canvas.dataset.refreshHz = String(hz);
    const start = performance.now();
    const step = (now) => {
      if (!this.#running || this.#stimulus !== stimulus) return;
      const k = Math.floor(((now - start) / 1000) * stimulus.fps) % stimulus.frames;
      paint(k);
      this.#canvas.dataset.frame = String(k);
      requestAnimationFrame(step);
    };
    requestAnimationFrame(step);
    return registration;
  }

  stop() {
    this.#running = false;
    // No frame is playing: a test (or anyone) waiting for the next playback's first frame must not
    // see this one's (the next stimulus may take a while to make: the feet locked by default).
    delete this.#canvas.dataset.frame;
    this.#painter?.dispose();
    this.#painter = null;
  }
}
