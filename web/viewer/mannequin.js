// A shaded mannequin: one capsule per rigid bone, a sphere per joint and for the head.
import * as THREE from 'three';
import { rigidBones, boneRadius, bodyHeight } from './body-shape.js';

const up = new THREE.Vector3(0, 1, 0);
// Tessellation: a software rasteriser pays per triangle. These counts halve the triangles of the
// first mannequin (15.6 k to 7.8 k) with silhouettes that still look round at full-view size.
const capsuleCapSegments = 4;
const capsuleRadialSegments = 10;

export class Mannequin {
  /**
   * skeleton: {jointNames, parents}; motion: {positions: frames x joints x 3, frameCount}.
   * headUp: -1 puts the head sphere below its joint (an inverted figure).
   */
  constructor({ jointNames, parents }, { positions, frameCount }, { color = 0xd9c9b6, jointColor = 0x8f7f70, headUp = 1 } = {}) {
    this.parents = parents;
    this.jointCount = parents.length;
    this.group = new THREE.Group();
    this.material = new THREE.MeshStandardMaterial({ color, roughness: 0.65, metalness: 0.05 });
    this.jointMaterial = new THREE.MeshStandardMaterial({ color: jointColor, roughness: 0.7 });
    const height = bodyHeight(positions, this.jointCount, frameCount);
    this.bones = [];
    this.geometries = [];
    const bones = rigidBones(parents, positions, frameCount);
    const jointRadius = new Float64Array(this.jointCount);
    const headBones = new Set();
    bones.forEach(({ drawn, length }, j) => {
      if (!drawn) return;
      const parent = parents[j];
      let geometry;
      if (/head/i.test(jointNames[parent])) {
        // The bone above the head joint is the head itself: a sphere around its middle.
        geometry = new THREE.SphereGeometry(Math.max(0.06 * height, 0.55 * length), 20, 14);
        headBones.add(parent);
      } else {
        const radius = Math.min(boneRadius(jointNames[parent], jointNames[j]) * height, length * 0.45);
        geometry = new THREE.CapsuleGeometry(radius, Math.max(length - 2 * radius, 1e-6), capsuleCapSegments, capsuleRadialSegments);
        jointRadius[parent] = Math.max(jointRadius[parent], radius);
        jointRadius[j] = Math.max(jointRadius[j], radius * 0.9);
      }
      this.geometries.push(geometry);
      const mesh = new THREE.Mesh(geometry, this.material);
      this.group.add(mesh);
      this.bones.push({ mesh, parent, child: j });
    });
    // Joints: spheres. A head joint without a bone above it gets the head sphere itself.
    const jointGeometry = new THREE.SphereGeometry(1, 10, 7);
    this.geometries.push(jointGeometry);
    this.joints = [];
    for (let j = 0; j < this.jointCount; ++j) {
      const isHead = /head/i.test(jointNames[j]) && !headBones.has(j) && !/end$/i.test(jointNames[j]);
      const radius = isHead ? 0.065 * height : jointRadius[j];
      if (radius <= 0) continue;
      const mesh = new THREE.Mesh(jointGeometry, isHead ? this.material : this.jointMaterial);
      mesh.scale.setScalar(isHead ? radius : radius * 1.05);
      if (isHead) mesh.position.set(0, 0.04 * height * headUp, 0);
      const holder = new THREE.Group();
      holder.add(mesh);
      this.group.add(holder);
      this.joints.push({ holder, joint: j });
    }
    this.a = new THREE.Vector3();
    this.b = new THREE.Vector3();
  }

  /** Poses the figure from positions[base ...] (joints x 3), shifted by `shift` (a Vector3). */
  pose(positions, base, shift) {
    for (const { mesh, parent, child } of this.bones) {
      this.a.fromArray(positions, base + parent * 3).sub(shift);
      this.b.fromArray(positions, base + child * 3).sub(shift);
      mesh.position.addVectors(this.a, this.b).multiplyScalar(0.5);
      mesh.quaternion.setFromUnitVectors(up, this.b.sub(this.a).normalize());
    }
    for (const { holder, joint } of this.joints) holder.position.fromArray(positions, base + joint * 3).sub(shift);
  }

  dispose() {
    for (const geometry of this.geometries) geometry.dispose();
    this.material.dispose();
    this.jointMaterial.dispose();
  }
}
