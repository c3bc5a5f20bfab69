// Point-light stimulus data: per frame, the 3-D position of each chosen joint and its 2-D
// projection through the current camera (normalised device coordinates, x right, y up, -1..1,
// and pixels of the chosen image size).
import * as THREE from 'three';
import { defaultPointJoints } from '../viewer/point-lights.js';

// motion: other frames of the shown walker's skeleton to write instead of the ones it plays (the
// synthesised walk at the frame rate and cycle count asked for); by default the shown motion.
export function pointLightCsv(stage, { width, height, motion = null }) {
  const actor = stage.actors[0];
  if (!actor) throw new Error('nothing to export: load or synthesise a walk first');
  // The shown motion is in the stage's Y-up coordinates; another one is brought into them.
  const { positions, frameCount, frameTime } = motion ? actor.inWorld(motion) : actor.motion;
  const names = actor.skeleton.jointNames;
  const joints = actor.figure.selected ?? defaultPointJoints(actor.skeleton.parents, positions, frameCount);
  const camera = stage.viewer.camera;
  const rows = ['frame,time_s,joint,x,y,z,ndc_x,ndc_y,pixel_x,pixel_y'];
  const v = new THREE.Vector3();
  const shift = new THREE.Vector3();
  const jointCount = actor.skeleton.parents.length;
  // The horizontal root position at a frame, as Actor.rootAt, of these positions.
  const rootAt = (f) => {
    const o = (f * jointCount + actor.rootJoint) * 3;
    return new THREE.Vector3(positions[o], 0, positions[o + 2]);
  };
  for (let f = 0; f < frameCount; ++f) {
    shift.copy(rootAt(stage.inPlace ? f : 0)).sub(actor.slot);
    for (const j of joints) {
      v.fromArray(positions, (f * jointCount + j) * 3).sub(shift);
      const world = v.clone();
      v.project(camera);
      const px = ((v.x + 1) / 2) * width;
      const py = ((1 - v.y) / 2) * height;
      rows.push([f, (f * frameTime).toFixed(6), csvText(names[j]), world.x.toFixed(4), world.y.toFixed(4), world.z.toFixed(4),
        v.x.toFixed(5), v.y.toFixed(5), px.toFixed(2), py.toFixed(2)].join(','));
    }
  }
  return `${rows.join('\n')}\n`;
}

function csvText(text) {
  return /[",\n]/.test(text) ? `"${text.replace(/"/g, '""')}"` : text;
}
