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

// ---- emotion model (wasm/core/emotion_model.hpp; docs/emotion-model.md) ----
// Feature p = dof * sources + source (row-major flattening of a trial's DoFs x sources weights).

export interface EmotionFitOptions {
  /** trials x (dofs * sources), row-major: row r = a_r. */
  weights: Float64Array | number[];
  trials: number;
  dofs: number;
  sources: number;
  /** One label per trial. */
  styles: string[];
  neutral: string;
  /** One label per trial; required when actorOffsets is true. */
  actors?: string[];
  /** One label per trial: trials sharing a label (e.g. cycles of one clip) are left out together. */
  folds?: string[];
  actorOffsets?: boolean;
  /** >= 0: use it; absent or < 0: leave-one-trial-out cross-validation. */
  gamma?: number;
  selection?: 'minimum' | 'oneStandardError';
  pathLength?: number;   // 40
  pathMinRatio?: number; // 1e-3
  tolerance?: number;
  maxSweeps?: number;
}

export interface EmotionModel {
  neutral: string;
  /** Non-neutral styles: the columns of styleEffects. */
  styles: string[];
  actors: string[];
  /** Neutral first, then as styles. */
  trialsPerStyle: Int32Array;
  dofs: number;
  sources: number;
  gamma: number;
  /** a_0, features. */
  neutralWeights: Float64Array;
  /** C, features x styles. */
  styleEffects: Matrix;
  /** b, features x actors (0 columns without actor offsets). */
  actorOffsets: Matrix;
  nonZeroCount: number;
}

export interface EmotionFit {
  model: EmotionModel;
  path: {
    gammaMax: number;
    /** Descending, log-spaced from gammaMax (C = 0). */
    gammas: Float64Array;
    /** C at each gamma. */
    styleEffects: Matrix[];
    /** gammas x features. */
    neutralWeights: Matrix;
    nonZeroCounts: Int32Array;
    /** Empty when gamma was given. */
    cvError: Float64Array;
    cvStandardError: Float64Array;
    minimumIndex: number;
    oneStandardErrorIndex: number;
    selectedIndex: number;
    cvUnconvergedSolves: number;
  };
  crossValidated: boolean;
  solver: { solver: 'closed form' | 'coordinate descent'; converged: boolean; maxSweeps: number; maxKktViolation: number; stopReason: string };
}

export interface EmotionDofEffect {
  dof: number;
  name: string;
  /** RMS of the modelled mean-removed trajectory, in the trajectories' unit (degrees). */
  neutralAmplitude: number;
  styleAmplitude: number;
  changeDegrees: number;
  /** NaN when the neutral amplitude is 0. */
  changePercent: number;
  sign: -1 | 0 | 1;
  /** Every C entry of this DoF for this style is exactly 0. */
  zero: boolean;
  sourceEffects: Float64Array;
  sourceChangePercent: Float64Array;
  sourceZero: boolean[];
}

export interface EmotionFeatures {
  styles: { style: string; dofs: EmotionDofEffect[] }[];
  /** One line per style, e.g. "angry: elbow_l amplitude +35% (+4.2°)". */
  description: string[];
}

export interface EmotionDelayStatistics {
  period: number;
  /** Neutral first. Circular mean in (-period/2, period/2] and circular SD, samples, per feature. */
  styles: { style: string; trials: number; mean: Float64Array; spread: Float64Array }[];
  betweenStyleSpread: Float64Array;
  withinStyleSpread: Float64Array;
  ratio: Float64Array;
  summarised: boolean[];
  medianRatio: number;
  fractionAtMostOne: number;
  largestBetweenSpread: number;
  styleIndependent: boolean;
  summary: string;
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
  /** Sparse emotion model (Eq. 8-9) with the whole gamma path; throws an Error naming bad input. */
  fitEmotionModel(options: EmotionFitOptions): EmotionFit;
  /** Amplitude changes per style and DoF, and their description in words. gram: dofs x sources x sources. */
  emotionFeatures(model: EmotionModel, options: { dofNames: string[]; gram?: Float64Array | number[] }): EmotionFeatures;
  /** Circular delay statistics per style and whether delays are style-independent. */
  emotionDelayStatistics(options: {
    delays: Float64Array | number[]; trials: number; features: number; period: number;
    styles: string[]; neutral: string; sources: number; weights?: Float64Array | number[]; weightFraction?: number;
  }): EmotionDelayStatistics;
}

export default function createAnechoicModule(options?: { wasmBinary?: ArrayBuffer | Uint8Array }): Promise<AnechoicModule>;
