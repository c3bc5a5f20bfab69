// The three.js scene: renderer, camera with orbit controls, lights and a ground grid. The
// resolution adapts to the machine: fewer pixels when frames miss 1/60 s (shown in a corner).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { RenderScale } from './render-scale.js';

const studio = new THREE.Color(0x1c1f24);
const darkRoom = new THREE.Color(0x000000);

/** True for a rasteriser that runs on the CPU (SwiftShader, llvmpipe, Microsoft's basic renderer). */
function softwareRasteriser() {
  const gl = document.createElement('canvas').getContext('webgl2');
  if (!gl) return false;
  const debug = gl.getExtension('WEBGL_debug_renderer_info');
  const name = `${gl.getParameter(gl.RENDERER)} ${debug ? gl.getParameter(debug.UNMASKED_RENDERER_WEBGL) : ''}`;
  gl.getExtension('WEBGL_lose_context')?.loseContext();
  return /swiftshader|llvmpipe|softpipe|software|basic render/i.test(name);
}

export class Viewer {
  constructor(canvas) {
    // preserveDrawingBuffer: screenshots, PNG export and video capture read the canvas.
    // A software rasteriser pays for multisampling on every triangle: it tripled the cost of a
    // mannequin frame in headless Chromium, so there it is off. The point-light display (the dots
    // are the stimulus) is then drawn at twice the pixel ratio instead: the page shows it scaled
    // down, four samples per pixel averaged as multisampling does.
    this.software = softwareRasteriser();
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: !this.software, preserveDrawingBuffer: true });
    this.basePixelRatio = Math.min(window.devicePixelRatio, 2);
    this.renderScale = new RenderScale();
    this.renderer.setPixelRatio(this.basePixelRatio);
    this.scaleBadge = document.createElement('div');
    this.scaleBadge.className = 'render-scale';
    this.scaleBadge.title = 'Resolution of the 3-D view: it is lowered automatically while frames take longer than 1/60 s.';
    Object.assign(this.scaleBadge.style, { position: 'absolute', right: '0.6rem', top: '0.5rem', fontSize: 'var(--small)',
      color: 'var(--muted)', pointerEvents: 'none' });
    canvas.after(this.scaleBadge);
    this.#showScale();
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
    // onFrame(seconds): advances what is shown; true when something moved (a frame must be drawn).
    this.onFrame = () => false;
    // A frame is drawn when something moved, the camera changed or invalidate() was called, not on every
    // animation frame: a paused or empty view costs next to nothing. Measured in headless Chromium
    // (SwiftShader, 2 cores): an empty view drawn on every frame took 0.7 of a core, 0.09 now. A video
    // export draws every frame.
    this.dirty = true;
    this.controls.addEventListener('change', () => this.invalidate());
    new ResizeObserver(() => this.#resize()).observe(canvas);
    this.#resize();
    let last = null;
    this.renderer.setAnimationLoop((time) => {
      // The interval between animation frames is the frame time (a video export renders at a fixed size).
      if (last !== null && !this.fixed && this.renderScale.sample(time - last)) this.#applyScale();
      last = time;
      const moved = this.onFrame(time / 1000);
      this.controls.update();
      if (!moved && !this.dirty && !this.fixed) return;
      this.dirty = false;
      this.renderer.render(this.scene, this.camera);
    });
  }

  /** The scene, camera or canvas changed: draw at the next animation frame. */
  invalidate() {
    this.dirty = true;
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
    this.invalidate();
  }

  /** Keeps the finite grid under a walker that travels on and on (snapped to whole cells). */
  centerGrid(center) {
    const cell = this.grid.userData.cell;
    this.grid.position.set(Math.round(center.x / cell) * cell, this.grid.position.y, Math.round(center.z / cell) * cell);
    this.invalidate();
  }

  /** Point-light displays are white dots on black: no grid, no shading. */
  setDarkRoom(on) {
    this.darkRoom = on;
    this.scene.background = on ? darkRoom : studio;
    this.grid.visible = !on;
    // The stimulus is drawn at full resolution, as it always was.
    this.renderScale.holdFull(on);
    this.#applyScale();
    this.invalidate();
  }

  lookAt(target, direction, distance) {
    this.controls.target.copy(target);
    this.camera.position.copy(target).addScaledVector(direction, distance);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.invalidate();
  }

  /** Where the camera is and what it looks at: {position: [x, y, z], target: [x, y, z]}. */
  cameraState() {
    return { position: this.camera.position.toArray(), target: this.controls.target.toArray() };
  }

  /** Puts the camera back where cameraState() was taken. */
  applyCameraState({ position, target }) {
    this.controls.target.fromArray(target);
    this.camera.position.fromArray(position);
    this.camera.updateProjectionMatrix();
    this.controls.update();
    this.invalidate();
  }

  /** Moves camera and target together (following a travelling walker); the grid stays. */
  follow(delta) {
    this.controls.target.add(delta);
    this.camera.position.add(delta);
    this.invalidate();
  }

  /** Renders at exactly width x height pixels (for video) until the returned function is called. */
  fixSize(width, height) {
    this.fixed = { width, height };
    this.renderer.setPixelRatio(1);
    this.#resize();
    return () => {
      this.fixed = null;
      this.renderScale.reset();
      this.#applyScale();
    };
  }

  #applyScale() {
    // A video export renders at its own size (pixel ratio 1) until it ends.
    if (!this.fixed) {
      const supersampling = this.software && this.darkRoom ? 2 : 1;
      this.renderer.setPixelRatio(this.basePixelRatio * this.renderScale.scale * supersampling);
      this.#resize();
    }
    this.#showScale();
  }

  #showScale() {
    const percent = Math.round(this.renderScale.scale * 100);
    this.scaleBadge.dataset.scale = String(this.renderScale.scale);
    this.scaleBadge.dataset.antialias = !this.software ? 'msaa' : this.darkRoom ? 'supersampled' : 'off';
    this.scaleBadge.textContent = `Render scale ${percent}%`;
  }

  #resize() {
    this.invalidate();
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
