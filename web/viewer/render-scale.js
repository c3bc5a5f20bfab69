// Adaptive resolution: when frames take longer than the budget (1/60 s), render fewer pixels.
// Fed one frame interval at a time; decides on the median of a window of frames, so one slow
// frame (a garbage collection, a worker message) does not change the scale.

/** Render scales tried from full resolution down to the floor (fractions of the base pixel ratio). */
export const renderScales = [1, 0.85, 0.7, 0.6, 0.5];

export class RenderScale {
  /**
   * budgetMs: the frame time to meet; windowFrames: frames per decision; upAfter: windows within
   * budget before a step back up is tried (doubles whenever a step up has to be taken back, so
   * that a scale that cannot hold is not retried over and over).
   */
  constructor({ budgetMs = 1000 / 60, windowFrames = 30, upAfter = 4, scales = renderScales } = {}) {
    this.budgetMs = budgetMs;
    this.windowFrames = windowFrames;
    this.upAfter = upAfter;
    this.scales = scales;
    this.index = 0;
    this.window = [];
    this.windowsWithinBudget = 0;
    this.steppedUp = false;
    this.held = false;
  }

  get scale() {
    return this.scales[this.index];
  }

  /** on: full resolution, whatever the frame times, until released (a view that must not change: a stimulus). */
  holdFull(on) {
    this.held = on;
    if (on) this.index = 0;
    this.reset();
  }

  /** Forgets the frames so far (after a resize, or while rendering at a fixed size). */
  reset() {
    this.window.length = 0;
    this.windowsWithinBudget = 0;
  }

  /** One frame interval in ms. Returns true when the scale changed. */
  sample(frameMs) {
    if (this.held) return false;
    // A gap this long is a hidden tab or a paused page, not a slow frame.
    if (!(frameMs > 0) || frameMs > 1000) {
      this.reset();
      return false;
    }
    this.window.push(frameMs);
    if (this.window.length < this.windowFrames) return false;
    const median = [...this.window].sort((a, b) => a - b)[this.window.length >> 1];
    this.window.length = 0;
    // Frames synchronised to a 60 Hz display arrive every 16.7 ms with jitter: 20% over is a miss.
    if (median > 1.2 * this.budgetMs) {
      this.windowsWithinBudget = 0;
      if (this.index === this.scales.length - 1) return false;
      this.index++;
      if (this.steppedUp) this.upAfter = Math.min(this.upAfter * 2, 256);
      this.steppedUp = false;
      return true;
    }
    if (median > 1.05 * this.budgetMs || this.index === 0) return false;
    if (++this.windowsWithinBudget < this.upAfter) return false;
    this.windowsWithinBudget = 0;
    this.index--;
    this.steppedUp = true;
    return true;
  }
}
