// Point-light stimulus data: per frame, the 3-D position of each chosen joint and its 2-D
// projection through the current camera (normalised device coordinates, x right, y up, -1..1,
// and pixels of the chosen image size).
import * as THREE from 'three';
import { defaultPointJoints } from '../viewer/point-lights.js';

export function pointLightCsv(stage, { width, height }) {
  const actor = stage.actors[0];
  if (!actor) throw new Error('nothing to export: load or synthesise a walk first');
  const { positions, frameCount, frameTime } = actor.motion;
  const names = actor.skeleton.jointNames;
  const joints = actor.figure.selected ?? defaultPointJoints(actor.skeleton.parents, positions, frameCount);
  const camera = stage.viewer.camera;
  const rows = ['frame,time_s,joint,x,y,z,ndc_x,ndc_y,pixel_x,pixel_y'];
  const v = new THREE.Vector3();
  const shift = new THREE.Vector3();
  const jointCount = actor.skeleton.parents.length;
  for (let f = 0; f < frameCount; ++f) {
    if (stage.inPlace) shift.copy(actor.rootAt(f)).sub(actor.slot);
    else shift.copy(actor.rootAt(0)).sub(actor.slot);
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
