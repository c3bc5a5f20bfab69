// Draws a stimulus shown as a mannequin: the viewer's shaded body (viewer/mannequin.js) posed at
// frame k from the core's body positions (the dots' frame, the same travel, mirroring and
// inversion, frame k at k / fps), seen by a three.js camera made from the core's own view and
// projection matrices (wasm/core/stimuli stimulusView): no camera maths here. Rendered by WebGL on
// an offscreen canvas and copied onto the 2-D context the video encoder or the preview draws on.
import { Camera, Color, DirectionalLight, HemisphereLight, Scene, Vector2, Vector3, WebGLRenderer } from 'three';
import { Mannequin } from '../viewer/mannequin.js';

export class MannequinPainter {
  #renderer;
  #scene = new Scene();
  #camera = new Camera();
  #figure;
  #stimulus;
  #zero = new Vector3();

  /** stimulus: one made by the core with display 'mannequin' ({body, view, projection, frames, parameters}). */
  constructor(stimulus) {
    const { body, view, projection, frames, parameters: p } = stimulus;
    if (!body) throw new Error('this stimulus has no body: it is shown as dots');
    this.#stimulus = stimulus;
    this.#renderer = new WebGLRenderer({ canvas: new OffscreenCanvas(p.width, p.height), antialias: true, preserveDrawingBuffer: true });
    this.#renderer.setPixelRatio(1);
    this.#renderer.setClearColor(new Color(p.backgroundColour), 1);
    // The core's camera: matrixWorldInverse is its view matrix, projectionMatrix its projection.
    this.#camera.matrixAutoUpdate = false;
    this.#camera.matrix.fromArray(view).invert();
    this.#camera.matrixWorld.copy(this.#camera.matrix);
    this.#camera.matrixWorldInverse.fromArray(view);
    this.#camera.projectionMatrix.fromArray(projection);
    this.#camera.projectionMatrixInverse.copy(this.#camera.projectionMatrix).invert();
    const colour = new Color(p.dotColour);
    this.#figure = new Mannequin(body, { positions: body.positions, frameCount: frames }, {
      color: colour, jointColor: colour.clone().multiplyScalar(0.8), headUp: p.inverted ? -1 : 1,
    });
    this.#scene.add(this.#figure.group);
    // Light from the camera's side and above the walker (its up, whichever way the figure is turned).
    const eye = new Vector3().setFromMatrixPosition(this.#camera.matrixWorld);
    const key = new DirectionalLight(0xffffff, 2.2);
    key.position.copy(eye).add(new Vector3(0, eye.length() * 0.6 + 1, 0));
    this.#scene.add(key, key.target, new HemisphereLight(0xffffff, 0x404040, 1.1));
  }

  /** Poses the body at frame k. */
  #pose(k) {
    const joints = this.#stimulus.body.jointNames.length;
    this.#figure.pose(this.#stimulus.body.positions, k * joints * 3, this.#zero);
    this.#scene.updateMatrixWorld(true);
  }

  /** Frame k onto ctx (its canvas's size: the stimulus's own, or the preview's smaller one of the same aspect). */
  paint(ctx, k) {
    const { width, height } = ctx.canvas;
    const size = this.#renderer.getSize(new Vector2());
    if (size.x !== width || size.y !== height) this.#renderer.setSize(width, height, false);
    this.#pose(k);
    this.#renderer.render(this.#scene, this.#camera);
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.drawImage(this.#renderer.domElement, 0, 0, width, height);
  }

  /**
   * How far (px) the mannequin's joints, projected by its three.js camera, land from the core's dots
   * in frame k: the largest distance over the walker dots (the same camera means about 1e-4 px).
   */
  registrationPx(k) {
    const { body, screen, dots, parameters: p } = this.#stimulus;
    this.#pose(k);
    const holders = new Map(this.#figure.joints.map(({ holder, joint }) => [joint, holder]));
    const point = new Vector3();
    let worst = 0;
    for (let d = 0; d < dots; d++) {
      const joint = body.dotJoint[d];
      const holder = holders.get(joint);
      if (holder) holder.getWorldPosition(point);
      else point.fromArray(body.positions, (k * body.jointNames.length + joint) * 3);
      point.project(this.#camera);
      const x = ((point.x + 1) / 2) * p.width;
      const y = ((1 - point.y) / 2) * p.height;
      const at = (k * dots + d) * 2;
      worst = Math.max(worst, Math.hypot(x - screen[at], y - screen[at + 1]));
    }
    return worst;
  }

  dispose() {
    this.#figure.dispose();
    this.#renderer.dispose();
    this.#renderer.forceContextLoss();
  }
}
