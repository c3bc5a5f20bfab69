// Hand-written types of the Embind module (Emscripten 3.1.6 has no --emit-tsd).
// tests/js/declarations.test.mjs checks that every function declared here exists in the
// built module and is called by a test.
//
// Ownership: a function returning a class instance (Motion) hands it to the caller, who
// must call .delete() on it. Everything else is a plain JS value or a typed-array copy.

export interface Diagnostic {
  severity: 'error' | 'warning';
  file: string;
  line: number;     // 1-based, 0 when the problem has no single place
  column: number;   // 1-based
  message: string;
  text: string;     // "file:line:column: error: message"
}

/** Row-major matrix copy. */
export interface Matrix {
  rows: number;
  cols: number;
  data: Float64Array;
}

export interface Motion {
  readonly frameCount: number;
  readonly frameTime: number;
  readonly channelCount: number;
  jointCount(): number;
  jointNames(): string[];
  jointParents(): Int32Array;
  /** joints x 3 */
  jointOffsets(): Float64Array;
  /** frames x channels */
  channelValues(): Float64Array;
  /** Global joint positions, frames x joints x 3. */
  jointPositions(): Float64Array;
  /** Parent joint of each End Site. */
  endSiteParents(): Int32Array;
  /** Global positions of the joints, then the end sites: frames x (joints + end sites) x 3. */
  jointAndEndSitePositions(): Float64Array;
  /** Global joint positions of one frame, joints x 3. Throws for a frame out of range. */
  framePositions(frame: number): Float64Array;
  toBvh(precision: number): string;
  delete(): void;
}

export interface PcaResult {
  vaf: number;
  singularValues: Float64Array;
  weights: Matrix;
  sources: Matrix;
}

export interface AnechoicModule {
  /** Never throws for bad input: errors and warnings are in diagnostics; motion is null on error. */
  parseBvh(text: string, fileName: string): { motion: Motion | null; diagnostics: Diagnostic[] };
  /** Throws an Error whose message is the first error diagnostic's text. */
  readBvh(text: string, fileName: string): Motion;
  /** x(t - delay) for a periodic signal, fractional delay in samples (KissFFT). */
  circularDelay(signal: Float64Array | number[], delaySamples: number): Float64Array;
  /** PCA of a rows x cols matrix given row-major (Eigen BDCSVD). */
  pca(data: Float64Array | number[], rows: number, cols: number, components: number): PcaResult;
}

export default function createAnechoicModule(options?: { wasmBinary?: ArrayBuffer | Uint8Array }): Promise<AnechoicModule>;
