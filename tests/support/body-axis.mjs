// Which way a walk's body points, by three.js BVHLoader forward kinematics (none of the project's
// C++): the mean over frames of the unit vector from the hips joint to the head joint. Bones
// doubled by the stock loader on files whose position channels repeat their OFFSETs (Bandai)
// keep their directions, so the axis is the same either way.
import { Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';

/** { up: [x, y, z] unit mean hips -> head direction, degreesFromY: its angle to +Y }. */
export function bodyAxis(text) {
  const { skeleton, clip } = new BVHLoader().parse(text);
  const bones = skeleton.bones.filter((b) => b.name !== 'ENDSITE');
  const hips = bones.find((b) => /hips|pelvis/i.test(b.name));
  const head = bones.find((b) => /head/i.test(b.name));
  if (!hips || !head) throw new Error('no hips and head joints found');
  const byName = new Map(bones.map((b) => [b.name, b]));
  const tracks = clip.tracks.map((t) => {
    const [name, property] = t.name.split('.');
    return { bone: byName.get(name), property, values: t.values };
  });
  const frames = clip.tracks[0].times.length;
  const sum = new Vector3();
  const a = new Vector3();
  const b = new Vector3();
  for (let f = 0; f < frames; ++f) {
    for (const { bone, property, values } of tracks) {
      if (property === 'position') bone.position.fromArray(values, f * 3);
      else bone.quaternion.fromArray(values, f * 4);
    }
    bones[0].updateMatrixWorld(true);
    sum.add(head.getWorldPosition(a).sub(hips.getWorldPosition(b)).normalize());
  }
  const up = sum.normalize();
  return { up: up.toArray(), degreesFromY: (Math.acos(Math.min(1, up.y)) * 180) / Math.PI };
}
