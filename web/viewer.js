// The three.js scene: renderer, camera with orbit controls, lights and a ground grid.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export class Viewer {
  constructor(canvas) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color(0x14161a);
    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 10000);
    this.camera.position.set(3, 1.8, 4);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(0, 1, 0);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x404040, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.5);
    sun.position.set(3, 5, 2);
    this.scene.add(sun);
    this.grid = null;
    this.setGroundSize(10, 1);
    this.onFrame = () => {};
    new ResizeObserver(() => this.#resize()).observe(canvas);
    this.#resize();
    this.renderer.setAnimationLoop((time) => {
      this.onFrame(time / 1000);
      this.controls.update();
      this.renderer.render(this.scene, this.camera);
    });
  }

  setGroundSize(size, divisionsPerUnit) {
    if (this.grid) this.scene.remove(this.grid);
    this.grid = new THREE.GridHelper(size, Math.max(10, Math.round(size * divisionsPerUnit)), 0x56606c, 0x2c323a);
    this.scene.add(this.grid);
  }

  /** Points the camera at a box (min/max corners, world units) from the side and a little above. */
  frame(min, max) {
    const center = new THREE.Vector3().addVectors(min, max).multiplyScalar(0.5);
    const size = new THREE.Vector3().subVectors(max, min);
    const height = Math.max(size.y, 1e-6);
    const distance = Math.max(height * 2.6, Math.max(size.x, size.z) * 1.1);
    this.controls.target.copy(center);
    this.camera.position.set(center.x + distance * 0.8, center.y + height * 0.3, center.z + distance * 0.6);
    this.camera.near = distance / 1000;
    this.camera.far = distance * 100;
    this.camera.updateProjectionMatrix();
    this.setGroundSize(Math.max(size.x, size.z, height) * 3, 1 / Math.max(height / 4, 1e-6));
    this.grid.position.y = min.y;
  }

  #resize() {
    const canvas = this.renderer.domElement;
    const width = canvas.clientWidth || 1;
    const height = canvas.clientHeight || 1;
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
  }
}
