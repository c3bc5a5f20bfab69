// Point-light display: white dots at chosen joints on black, optionally joined by lines.
import * as THREE from 'three';
import { rigidBones, bodyHeight } from './body-shape.js';

/** The joints that carry a rigid bone (dummy roots and translation-only joints carry none). */
export function defaultPointJoints(parents, positions, frameCount) {
  const rigid = rigidBones(parents, positions, frameCount);
  const onBone = (j) => rigid[j].drawn || rigid.some((bone, child) => bone.drawn && parents[child] === j);
  return Array.from({ length: parents.length }, (_, j) => j).filter(onBone);
}

export class PointLights {
  constructor({ parents }, { positions, frameCount }, { joints = null, dotSize = 1, lines = false } = {}) {
    this.parents = parents;
    this.jointCount = parents.length;
    this.height = bodyHeight(positions, this.jointCount, frameCount);
    this.group = new THREE.Group();
    const rigid = rigidBones(parents, positions, frameCount);
    // Default dots: every joint that carries a rigid bone (dummy roots have none).
    this.selected = joints ?? defaultPointJoints(parents, positions, frameCount);
    this.dotGeometry = new THREE.SphereGeometry(1, 12, 8);
    this.dotMaterial = new THREE.MeshBasicMaterial({ color: 0xffffff });
    this.dots = new THREE.InstancedMesh(this.dotGeometry, this.dotMaterial, this.selected.length);
    this.group.add(this.dots);
    const bonePairs = [];
    rigid.forEach(({ drawn }, j) => { if (drawn) bonePairs.push([parents[j], j]); });
    this.bonePairs = bonePairs;
    this.lineGeometry = new THREE.BufferGeometry();
    this.lineGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(bonePairs.length * 6), 3));
    this.lineMaterial = new THREE.LineBasicMaterial({ color: 0x808080 });
    this.lines = new THREE.LineSegments(this.lineGeometry, this.lineMaterial);
    this.group.add(this.lines);
    this.setDotSize(dotSize);
    this.setLines(lines);
    this.matrix = new THREE.Matrix4();
    this.v = new THREE.Vector3();
  }

  /** Dot radius in percent of body height. */
  setDotSize(percent) {
    this.radius = (percent / 100) * this.height;
  }

  setLines(on) {
    this.lines.visible = on;
  }

  pose(positions, base, shift) {
    const r = this.radius;
    this.selected.forEach((j, i) => {
      this.v.fromArray(positions, base + j * 3).sub(shift);
      this.matrix.makeScale(r, r, r).setPosition(this.v);
      this.dots.setMatrixAt(i, this.matrix);
    });
    this.dots.instanceMatrix.needsUpdate = true;
    // three.js computes an instanced mesh's bounding sphere once; a travelling walker leaves it
    // and was culled (a black view) unless it is recomputed with the poses.
    this.dots.computeBoundingSphere();
    if (!this.lines.visible) return;
    const out = this.lineGeometry.attributes.position.array;
    let k = 0;
    for (const [p, c] of this.bonePairs) {
      for (const j of [p, c]) {
        out[k++] = positions[base + j * 3] - shift.x;
        out[k++] = positions[base + j * 3 + 1] - shift.y;
        out[k++] = positions[base + j * 3 + 2] - shift.z;
      }
    }
    this.lineGeometry.attributes.position.needsUpdate = true;
    this.lineGeometry.computeBoundingSphere();
  }

  dispose() {
    this.dotGeometry.dispose();
    this.dotMaterial.dispose();
    this.dots.dispose();
    this.lineGeometry.dispose();
    this.lineMaterial.dispose();
  }
}
