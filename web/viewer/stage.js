// The stage: actors side by side, one playback clock, camera presets relative to the
// walking direction, and a camera that follows the walkers when they travel.
import * as THREE from 'three';
import { Actor } from './actor.js';
import { Playback } from './playback.js';
import { bodyHeight } from './body-shape.js';
import { defaultPointJoints } from './point-lights.js';

// The page's frame readout (a range input and a text) repainted on every drawn frame cost the
// renderer process about 10 ms of CPU per frame in software rendering: 15 updates a second suffice.
const readoutInterval = 1 / 15;

const presets = {
  // direction of the camera from the target, in (forward, up, lateral) body axes
  side: [0, 0.25, 1],
  front: [1, 0.25, 0],
  '45': [0.7, 0.2, 0.7],
  top: [0.001, 1, 0],
};

/** The visitor's system asks for reduced motion (prefers-reduced-motion: reduce). */
export const prefersReducedMotion = () => globalThis.matchMedia?.('(prefers-reduced-motion: reduce)').matches ?? false;

export class Stage {
  constructor(viewer) {
    this.viewer = viewer;
    this.actors = [];
    this.playback = null;
    this.travelInPlace = true;
    this.mode = 'mannequin';
    this.pointOptions = { dotSize: 1.2, lines: false, joints: null }; // joints: names with dots, null = default
    this.view = 'side';
    this.speed = 1; // playback speed factor, kept across motions
    this.shown = null; // what the actors show (frame, loop, travel): a tick that changes none of it draws nothing
    this.forward = new THREE.Vector3(0, 0, 1);
    this.height = 1;
    this.middleY = 0.5;
    this.lastCenter = null;
    this.onFrame = () => {};
    this.readout = { frame: null, time: -Infinity };
    // Captions over the actors (the compare view's "original / anechoic / PCA"), as text.
    this.labels = document.createElement('div');
    this.labels.className = 'actor-labels';
    viewer.renderer.domElement.after(this.labels);
    viewer.onFrame = (time) => this.#tick(time);
  }

  /** Something shown changed outside the clock (motion, display, dots, travel): draw it at the next frame. */
  changed() {
    this.shown = null;
    this.viewer.invalidate();
  }

  get inPlace() {
    return this.travelInPlace;
  }

  set inPlace(on) {
    this.travelInPlace = on;
    this.changed();
  }

  /** Replaces all actors. entries: [{skeleton, motion, color?, label?}], placed side by side across the view. */
  setActors(entries) {
    this.changed();
    for (const actor of this.actors) {
      this.viewer.scene.remove(actor.group);
      actor.dispose();
    }
    this.actors = entries.map(({ skeleton, motion, color }) => new Actor(skeleton, motion, { mode: this.mode, color, points: this.pointOptions }));
    this.labels.replaceChildren(...entries.filter((e) => e.label).map(({ label }) => {
      const caption = document.createElement('div');
      caption.className = 'actor-label';
      caption.textContent = label;
      return caption;
    }));
    this.labelled = entries.map((e) => Boolean(e.label));
    const first = entries[0];
    if (!first) {
      this.playback = null;
      return;
    }
    const joints = first.skeleton.parents.length;
    const { positions, frameCount } = this.actors[0].motion; // Y-up, whatever the file's axes
    this.height = bodyHeight(positions, joints, frameCount);
    this.middleY = Array.from({ length: joints }, (_, j) => positions[j * 3 + 1])
      .reduce((a, b) => [Math.min(a[0], b), Math.max(a[1], b)], [Infinity, -Infinity]).reduce((a, b) => (a + b) / 2);
    this.lastCenter = null;
    this.readout.frame = null;
    const travel = this.actors[0].rootAt(frameCount - 1).sub(this.actors[0].rootAt(0));
    if (travel.length() > 0.05 * this.height) this.forward.copy(travel.normalize());
    for (const actor of this.actors) this.viewer.scene.add(actor.group);
    const keep = this.playback;
    this.playback = new Playback(frameCount, first.motion.frameTime);
    this.playback.speed = this.speed;
    // The first clip waits for Play when the system asks for reduced motion; after that the
    // viewer's own state (the Play button) carries over from clip to clip.
    this.playback.playing = keep ? keep.playing : !prefersReducedMotion();
    let ground = Infinity;
    for (let i = 1; i < positions.length; i += 3) ground = Math.min(ground, positions[i]);
    this.viewer.setGround(this.height, ground);
    this.setView(this.view);
  }

  /** New motion content for one actor (same skeleton), keeping the phase of the clock. */
  updateMotion(index, motion) {
    this.changed();
    this.actors[index].setMotion(motion, { keepFigure: true });
    if (index === 0) this.playback.retime(motion.frameCount, motion.frameTime);
    this.readout.frame = null;
  }

  setMode(mode) {
    this.mode = mode;
    for (const actor of this.actors) actor.setMode(mode);
    this.viewer.setDarkRoom(mode === 'points');
    this.changed();
  }

  setSpeed(speed) {
    this.speed = speed;
    if (this.playback) this.playback.speed = speed;
  }

  /** How the walk is shown (display, dots, camera preset, travel, speed): saved in sessions and share links. */
  viewState() {
    const { dotSize, lines, joints } = this.pointOptions;
    return { mode: this.mode, view: this.view, inPlace: this.inPlace, speed: this.speed, dotSize, lines, pointJoints: joints };
  }

  /** Applies a viewState(); missing fields take the defaults (older links and sessions). */
  applyViewState({ mode = 'mannequin', view = 'side', inPlace = true, speed = 1, dotSize = 1.2, lines = false, pointJoints = null } = {}) {
    this.setPointOptions({ dotSize, lines, joints: pointJoints });
    this.setMode(mode);
    this.inPlace = inPlace;
    this.setSpeed(speed);
    this.setView(presets[view] ? view : 'side');
  }

  setPointOptions(options) {
    Object.assign(this.pointOptions, options);
    for (const actor of this.actors) actor.setPointOptions(options);
    this.changed();
  }

  /** The first actor's points: {names, defaults, selected} (indices), for the joint checkboxes; null with no actor. */
  pointJointChoices() {
    const actor = this.actors[0];
    if (!actor) return null;
    const { skeleton, motion } = actor;
    const defaults = defaultPointJoints(skeleton.parents, motion.positions, motion.frameCount);
    return { names: skeleton.jointNames, defaults, selected: actor.pointJoints() ?? defaults };
  }

  setView(name) {
    this.view = name;
    const [f, u, l] = presets[name];
    const lateral = new THREE.Vector3().crossVectors(new THREE.Vector3(0, 1, 0), this.forward).normalize();
    const direction = new THREE.Vector3().addScaledVector(this.forward, f).addScaledVector(new THREE.Vector3(0, 1, 0), u)
      .addScaledVector(lateral, l).normalize();
    // Actors stand in a row across the screen (left to right in entry order), whatever the preset.
    const across = new THREE.Vector3(direction.x, 0, direction.z);
    if (across.lengthSq() < 1e-4) across.copy(this.forward);
    across.normalize().applyAxisAngle(new THREE.Vector3(0, 1, 0), Math.PI / 2);
    this.actors.forEach((actor, i) => actor.slot.copy(across).multiplyScalar((i - (this.actors.length - 1) / 2) * this.height * 0.8));
    // Far enough for the whole row (and a body's width each side) to fit the view's width.
    const { fov, aspect } = this.viewer.camera;
    const halfWidth = (this.actors.length - 1) * this.height * 0.4 + this.height * 0.6;
    const distance = Math.max(this.height * 3.2, halfWidth / (Math.tan(THREE.MathUtils.degToRad(fov / 2)) * aspect));
    const center = this.lastCenter ?? new THREE.Vector3(0, this.middleY, 0);
    this.viewer.lookAt(center, direction, distance);
  }

  /** One animation frame: shows the clock's frame; true when the picture changed. */
  #tick(time) {
    if (!this.playback) return false;
    this.playback.tick(time);
    const { frame, loop } = this.playback;
    const shown = `${frame} ${loop} ${this.inPlace}`;
    // A changed camera also moves the captions (viewer.dirty: the frame is drawn anyway).
    if (shown === this.shown && !this.viewer.dirty) return false;
    this.shown = shown;
    const center = new THREE.Vector3();
    const roots = this.actors.map((actor) => actor.show(frame % actor.motion.frameCount, loop, this.inPlace));
    for (const root of roots) center.add(root);
    this.#placeLabels(roots);
    center.divideScalar(this.actors.length).setY(this.middleY);
    if (this.lastCenter) this.viewer.follow(center.clone().sub(this.lastCenter));
    this.viewer.centerGrid(center);
    this.lastCenter = center;
    // A changed frame is reported at once when paused (scrubbing), at most 15 times a second when playing.
    const { readout } = this;
    if (frame !== readout.frame && (!this.playback.playing || time - readout.time >= readoutInterval)) {
      readout.frame = frame;
      readout.time = time;
      this.onFrame(frame, this.playback);
    }
    return true;
  }

  // Each caption just above its actor's head, in CSS pixels of the canvas.
  #placeLabels(roots) {
    if (!this.labels.childElementCount) return;
    const canvas = this.viewer.renderer.domElement;
    let next = 0;
    roots.forEach((root, i) => {
      if (!this.labelled[i]) return;
      const caption = this.labels.children[next++];
      const p = new THREE.Vector3(root.x, this.middleY + this.height * 0.62, root.z).project(this.viewer.camera);
      caption.style.left = `${((p.x + 1) / 2) * canvas.clientWidth}px`;
      caption.style.top = `${((1 - p.y) / 2) * canvas.clientHeight}px`;
    });
  }
}
