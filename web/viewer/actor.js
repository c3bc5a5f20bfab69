// One figure on the stage: a motion (global joint positions per frame), drawn as a
// mannequin or as point lights, placed at a lateral slot, walking in place or travelling.
import * as THREE from 'three';
import { Mannequin } from './mannequin.js';
import { PointLights } from './point-lights.js';
import { bodyFrame, toYUp } from './body-frame.js';

export class Actor {
  /**
   * skeleton: {jointNames, parents}; motion: {positions, frameCount, frameTime, cyclic}.
   * The root track is the first joint whose position moves (a dummy root does not). The motion
   * is kept in the stage's Y-up coordinates (this.up: the file's up axis, inferred).
   */
  constructor(skeleton, motion, { mode = 'mannequin', color, points = {} } = {}) {
    this.skeleton = skeleton;
    this.group = new THREE.Group();
    this.mode = mode;
    this.color = color;
    this.pointOptions = { dotSize: 1.2, lines: false, ...points };
    this.slot = new THREE.Vector3();
    this.shift = new THREE.Vector3();
    this.setMotion(motion);
  }

  /** keepFigure: same skeleton, new poses (a re-synthesised cycle) — the meshes stay. */
  setMotion(motion, { keepFigure = false } = {}) {
    if (!keepFigure || !this.up) this.up = bodyFrame(this.skeleton, motion).up;
    this.motion = this.inWorld(motion);
    const { positions, frameCount } = this.motion;
    const joints = this.skeleton.parents.length;
    this.rootJoint = 0;
    for (let j = 0; j < joints; ++j) {
      const first = j * 3;
      const last = ((frameCount - 1) * joints + j) * 3;
      if (Math.hypot(positions[last] - positions[first], positions[last + 2] - positions[first + 2]) > 0 ||
          Math.abs(positions[last + 1] - positions[first + 1]) > 0) { this.rootJoint = j; break; }
    }
    const start = this.rootJoint * 3;
    const end = ((frameCount - 1) * joints + this.rootJoint) * 3;
    const scale = motion.cyclic ? frameCount / Math.max(1, frameCount - 1) : 0;
    this.travelPerLoop = new THREE.Vector3(positions[end] - positions[start], 0, positions[end + 2] - positions[start + 2]).multiplyScalar(scale);
    if (!keepFigure || !this.figure) this.rebuildFigure();
  }

  /** Another motion of this skeleton (file axes) in the stage's Y-up coordinates. */
  inWorld(motion) {
    return { ...motion, positions: toYUp(motion.positions, this.up) };
  }

  rebuildFigure() {
    if (this.figure) {
      this.group.remove(this.figure.group);
      this.figure.dispose();
    }
    this.figure = this.mode === 'points'
      ? new PointLights(this.skeleton, this.motion, { ...this.pointOptions, joints: this.pointJoints() })
      : new Mannequin(this.skeleton, this.motion, { color: this.color });
    this.group.add(this.figure.group);
  }

  setMode(mode) {
    if (mode === this.mode) return;
    this.mode = mode;
    this.rebuildFigure();
  }

  /**
   * Indices of the points that get dots: pointOptions.joints names them (null = the default
   * joints; names of another skeleton that match none of this one's also give the default).
   */
  pointJoints() {
    const names = this.pointOptions.joints;
    if (!names) return null;
    const indices = names.map((name) => this.skeleton.jointNames.indexOf(name)).filter((i) => i >= 0);
    return indices.length || !names.length ? indices : null;
  }

  setPointOptions(options) {
    const jointsChanged = 'joints' in options && options.joints !== this.pointOptions.joints;
    Object.assign(this.pointOptions, options);
    if (this.mode !== 'points') return;
    if (jointsChanged) {
      this.rebuildFigure();
      return;
    }
    this.figure.setDotSize(this.pointOptions.dotSize);
    this.figure.setLines(this.pointOptions.lines);
  }

  /** Horizontal root position at a frame (world units). */
  rootAt(frame) {
    const o = (frame * this.skeleton.parents.length + this.rootJoint) * 3;
    return new THREE.Vector3(this.motion.positions[o], 0, this.motion.positions[o + 2]);
  }

  /** Shows `frame` of loop `loop`. In place: the root stays over the slot. Returns the root's world position. */
  show(frame, loop, inPlace) {
    const base = frame * this.skeleton.parents.length * 3;
    const start = this.rootAt(0);
    if (inPlace) this.shift.copy(this.rootAt(frame)).sub(this.slot);
    else this.shift.copy(start).sub(this.slot).addScaledVector(this.travelPerLoop, -loop);
    this.figure.pose(this.motion.positions, base, this.shift);
    return this.rootAt(frame).sub(this.shift);
  }

  dispose() {
    this.figure?.dispose();
  }
}
