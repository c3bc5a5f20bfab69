// Real-time playback clock at the motion's own frame rate, with a speed factor.
// Time runs on past the end so that a cyclic walk can keep travelling loop after loop.
export class Playback {
  constructor(frameCount, frameTime) {
    this.frameCount = frameCount;
    this.frameTime = frameTime;
    this.time = 0;
    this.speed = 1;
    this.playing = true;
    this.lastWallTime = null;
  }

  get duration() {
    return this.frameCount * this.frameTime;
  }

  /** Advances by the wall time since the last tick (when playing). */
  tick(wallTime) {
    if (this.playing && this.lastWallTime !== null) this.time += (wallTime - this.lastWallTime) * this.speed;
    this.lastWallTime = wallTime;
  }

  /** Completed loops so far. */
  get loop() {
    return Math.floor(this.time / this.duration + 1e-12);
  }

  get frame() {
    const inLoop = this.time - this.loop * this.duration;
    return Math.min(this.frameCount - 1, Math.floor(inLoop / this.frameTime + 1e-9));
  }

  seek(frame) {
    this.time = this.loop * this.duration + Math.max(0, Math.min(this.frameCount - 1, frame)) * this.frameTime;
  }

  /** Same motion length, new content (e.g. a re-synthesised cycle): keep the phase. */
  retime(frameCount, frameTime) {
    const phase = (this.time - this.loop * this.duration) / this.duration;
    const loop = this.loop;
    this.frameCount = frameCount;
    this.frameTime = frameTime;
    this.time = (loop + phase) * this.duration;
  }
}
