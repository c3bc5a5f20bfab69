// Real-time playback clock: which frame to show, at the motion's own frame rate.
export class Playback {
  constructor(frameCount, frameTime) {
    this.frameCount = frameCount;
    this.frameTime = frameTime;
    this.time = 0;
    this.playing = true;
    this.lastWallTime = null;
  }

  /** Advances by the wall time since the last tick (when playing) and returns the frame to show. */
  tick(wallTime) {
    if (this.playing && this.lastWallTime !== null) {
      this.time = (this.time + (wallTime - this.lastWallTime)) % (this.frameCount * this.frameTime);
    }
    this.lastWallTime = wallTime;
    return this.frame;
  }

  get frame() {
    return Math.min(this.frameCount - 1, Math.floor(this.time / this.frameTime + 1e-9));
  }

  seek(frame) {
    this.time = Math.max(0, Math.min(this.frameCount - 1, frame)) * this.frameTime;
  }
}
