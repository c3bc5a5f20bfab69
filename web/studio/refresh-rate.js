// The display's real refresh rate, from requestAnimationFrame intervals, and whether a stimulus's
// frame rate divides it: when it does not, frames stay on screen for unequal numbers of refreshes.

/** Median interval of `count` animation frames, as Hz. `raf` is requestAnimationFrame (injectable for tests). */
export function measureRefreshRate(count = 60, raf = (f) => requestAnimationFrame(f)) {
  return new Promise((resolve) => {
    const stamps = [];
    const step = (t) => {
      stamps.push(t);
      if (stamps.length <= count) raf(step);
      else {
        const intervals = stamps.slice(1).map((s, i) => s - stamps[i]).sort((a, b) => a - b);
        const median = intervals[Math.floor(intervals.length / 2)];
        resolve({ hz: 1000 / median, medianMs: median, intervals: intervals.length });
      }
    };
    raf(step);
  });
}

/** Refreshes per stimulus frame and whether that is a whole number (within 1%, the jitter of a measured rate). */
export function fpsFit(fps, hz) {
  const perFrame = hz / fps;
  const whole = Math.round(perFrame);
  return { perFrame, divides: whole >= 1 && Math.abs(perFrame - whole) <= 0.01 * whole, whole };
}

/** The sentence the page shows before playback. */
export function describeFit(fps, hz) {
  const { perFrame, divides, whole } = fpsFit(fps, hz);
  const display = `This display refreshes at ${hz.toFixed(1)} Hz (measured)`;
  if (divides) return `${display}: ${fps} fps divides it, each frame is shown for ${whole} refresh${whole === 1 ? '' : 'es'}.`;
  if (perFrame < 1) return `${display}: ${fps} fps is faster than the display, so the preview skips frames (the exported files have every frame).`;
  return `${display}: ${fps} fps does not divide it (${perFrame.toFixed(2)} refreshes per frame), so the preview shows frames ` +
    `for unequal times (${Math.floor(perFrame)} or ${Math.ceil(perFrame)} refreshes); the exported files are exact. ` +
    `For an even preview choose a divisor of the refresh rate, e.g. ${(hz / whole).toFixed(1)} fps.`;
}
