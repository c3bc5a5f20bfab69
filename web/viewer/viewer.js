// The three.js scene: renderer, camera with orbit controls, lights and a ground grid.
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

const studio = new THREE.Color(0x1c1f24);
const darkRoom = new THREE.Color(0x000000);

export class Viewer {
  constructor(canvas) {
    // preserveDrawingBuffer: screenshots, PNG export and video capture read the canvas.
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.scene = new THREE.Scene();
    this.scene.background = studio;
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 10000);
    this.camera.position.set(3, 1.8, 4);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.target.set(0, 1, 0);
    this.lights = new THREE.Group();
    this.lights.add(new THREE.HemisphereLight(0xffffff, 0x3a3a40, 2.0));
    const sun = new THREE.DirectionalLight(0xffffff, 1.8);
    sun.position.set(2, 5, 3);
    this.lights.add(sun);
    this.scene.add(this.lights);
    this.grid = null;
    this.setGround(1);
    this.onFrame = () => {};
    this.frames = 0;
    new ResizeObserver(() => this.#resize()).observe(canvas);
    this.#resize();
    this.renderer.setAnimationLoop((time) => {
      this.onFrame(time / 1000);
      this.controls.update();
      this.renderer.render(this.scene, this.camera);
      this.frames++;
    });
  }

  /** A ground grid sized for a body of `height` world units (cm or m alike). */
  setGround(height, y = 0) {
    if (this.grid) this.scene.remove(this.grid);
    const cell = height / 4;
    this.grid = new THREE.GridHelper(cell * 80, 80, 0x56606c, 0x30363e);
    this.grid.userData.cell = cell;
    this.grid.position.y = y;
    this.grid.visible = this.scene.background === studio;
    this.scene.add(this.grid);
    this.camera.near = height / 200;
    this.camera.far = height * 400;
    this.camera.updateProjectionMatrix();
  }

  /** Keeps the finite grid under a walker that travels on and on (snapped to whole cells). */
  centerGrid(center) {
    const cell = this.grid.userData.cell;
    this.grid.position.set(Math.round(center.x / cell) * cell, this.grid.position.y, Math.round(center.z / cell) * cell);
  }

  /** Point-light displays are white dots on black: no grid, no shading. */
  setDarkRoom(on) {
    this.scene.background = on ? darkRoom : studio;
    this.grid.visible = !on;
  }

  lookAt(target, direction, distance) {
    this.controls.target.copy(target);
    this.camera.position.copy(target).addScaledVector(direction, distance);
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  /** Moves camera and target together (following a travelling walker); the grid stays. */
  follow(delta) {
    this.controls.target.add(delta);
    this.camera.position.add(delta);
  }

  /** Renders at exactly width x height pixels (for video) until the returned function is called. */
  fixSize(width, height) {
    this.fixed = { width, height };
    const ratio = this.renderer.getPixelRatio();
    this.renderer.setPixelRatio(1);
    this.#resize();
    return () => {
      this.fixed = null;
      this.renderer.setPixelRatio(ratio);
      this.#resize();
    };
  }

  #resize() {
    if (this.fixed) {
      this.renderer.setSize(this.fixed.width, this.fixed.height, false);
      this.camera.aspect = this.fixed.width / this.fixed.height;
      this.camera.updateProjectionMatrix();
      return;
    }
    const canvas = this.renderer.domElement;
    const width = canvas.clientWidth || 1;
    const height = canvas.clientHeight || 1;
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
  }
}
