// The mannequin with its animation as glTF (binary GLB) for Unity- or Blender-based experiments:
// the core's BVH of the stimulus (the synthesised walk on the model's skeleton, frame k at k / fps)
// read by three.js's BVHLoader into bones and a keyframe clip, a capsule-like cylinder on every
// bone segment (the viewer's radii, body-shape.js), written by three.js's GLTFExporter. Units are
// the BVH's (the model's file units). Loaded on first use.
import { Group, Mesh, MeshStandardMaterial, CylinderGeometry, SphereGeometry, Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import { boneRadius } from '../viewer/body-shape.js';

/** BVH text -> GLB bytes: one node per bone, a mesh per segment, one animation named `name`. */
export async function mannequinGlb(bvhText, name) {
  const { skeleton, clip } = new BVHLoader().parse(bvhText);
  const root = skeleton.bones[0];
  root.updateMatrixWorld(true);
  // The figure's size from its rest pose, along whichever axis it is longest (rest poses need not stand).
  const points = skeleton.bones.map((b) => b.getWorldPosition(new Vector3()));
  const extent = ['x', 'y', 'z'].map((a) => Math.max(...points.map((p) => p[a])) - Math.min(...points.map((p) => p[a])));
  const size = Math.max(...extent, 1e-6);
  const material = new MeshStandardMaterial({ color: 0xd8c3a5, roughness: 0.7 });
  const up = new Vector3(0, 1, 0);
  for (const bone of skeleton.bones) {
    let jointRadius = 0;
    for (const child of bone.children.filter((c) => c.isBone)) {
      const length = child.position.length();
      if (length < 1e-6 * size) continue;
      const radius = boneRadius(bone.name, child.name) * size;
      const segment = new Mesh(new CylinderGeometry(radius, radius, length, 12), material);
      segment.name = `${bone.name}-${child.name}`;
      segment.position.copy(child.position).multiplyScalar(0.5);
      segment.quaternion.setFromUnitVectors(up, child.position.clone().normalize());
      bone.add(segment);
      jointRadius = Math.max(jointRadius, radius);
    }
    if (jointRadius > 0) {
      const joint = new Mesh(new SphereGeometry(jointRadius, 12, 8), material);
      joint.name = `${bone.name}-joint`;
      bone.add(joint);
    }
  }
  const figure = new Group();
  figure.name = name;
  figure.add(root);
  clip.name = name;
  const glb = await new GLTFExporter().parseAsync(figure, { binary: true, animations: [clip] });
  return new Uint8Array(glb);
}
