// A skeleton drawn as bones (lines from parent to child) and joints (spheres), posed from
// global joint positions: frames x joints x 3 in a Float64Array.
import * as THREE from 'three';

export class SkeletonFigure {
  constructor({ parents, positions, frameCount }) {
    this.parents = parents;
    this.positions = positions;
    this.jointCount = parents.length;
    this.frameCount = frameCount;
    this.group = new THREE.Group();

    const boneCount = Array.from(parents).filter((p) => p >= 0).length;
    this.boneGeometry = new THREE.BufferGeometry();
    this.boneGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(boneCount * 6), 3));
    this.group.add(new THREE.LineSegments(this.boneGeometry, new THREE.LineBasicMaterial({ color: 0xe8e8e8 })));

    const { min, max } = this.bounds();
    const radius = Math.max(max.y - min.y, 1e-6) * 0.012;
    this.joints = new THREE.InstancedMesh(
      new THREE.SphereGeometry(radius, 12, 8),
      new THREE.MeshStandardMaterial({ color: 0x56b4e9, roughness: 0.5 }),
      this.jointCount,
    );
    this.group.add(this.joints);
    this.matrix = new THREE.Matrix4();
    this.showFrame(0);
  }

  /** Bounding box of every joint over all frames. */
  bounds() {
    const min = new THREE.Vector3(Infinity, Infinity, Infinity);
    const max = new THREE.Vector3(-Infinity, -Infinity, -Infinity);
    const p = this.positions;
    for (let i = 0; i < p.length; i += 3) {
      min.set(Math.min(min.x, p[i]), Math.min(min.y, p[i + 1]), Math.min(min.z, p[i + 2]));
      max.set(Math.max(max.x, p[i]), Math.max(max.y, p[i + 1]), Math.max(max.z, p[i + 2]));
    }
    return { min, max };
  }

  showFrame(frame) {
    const base = frame * this.jointCount * 3;
    const p = this.positions;
    const bones = this.boneGeometry.attributes.position.array;
    let b = 0;
    for (let j = 0; j < this.jointCount; ++j) {
      const o = base + j * 3;
      this.matrix.makeTranslation(p[o], p[o + 1], p[o + 2]);
      this.joints.setMatrixAt(j, this.matrix);
      const parent = this.parents[j];
      if (parent < 0) continue;
      const q = base + parent * 3;
      bones[b++] = p[q]; bones[b++] = p[q + 1]; bones[b++] = p[q + 2];
      bones[b++] = p[o]; bones[b++] = p[o + 1]; bones[b++] = p[o + 2];
    }
    this.boneGeometry.attributes.position.needsUpdate = true;
    this.boneGeometry.computeBoundingSphere();
    this.joints.instanceMatrix.needsUpdate = true;
  }

  dispose() {
    this.boneGeometry.dispose();
    this.joints.geometry.dispose();
    this.joints.material.dispose();
    this.joints.dispose();
  }
}
