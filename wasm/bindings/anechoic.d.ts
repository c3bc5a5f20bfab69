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

export interface FastIcaResult {
  /** 1 - ||X - X^||^2 / ||X - row means||^2: equals PCA's with the same n (least-squares weights). */
  vaf: number;
  /** n x N, zero mean, unit variance. */
  sources: Matrix;
  /** M x n, least squares on the sources. */
  weights: Matrix;
  unmixing: Matrix;
  rowMeans: Float64Array;
  iterations: number;
  converged: boolean;
}

// ---- emotion model (wasm/core/emotion/emotion_model.hpp; docs/emotion-model.md) ----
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
  /** Every cross-validation fold computed apart (emotionCvFolds with the same trials and options), each once: joined, to the same model bit for bit. */
  cvFolds?: EmotionCvFolds[];
}

/** Cross-validation folds first..first + count - 1 of the emotion model: squaredError is gammas x trials (0 for the other folds' trials). */
export interface EmotionCvFolds {
  first: number;
  count: number;
  squaredError: Matrix;
  unconvergedSolves: number;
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

export interface EmotionPath {
  gammaMax: number;
  /** Descending, log-spaced from gammaMax (C = 0). */
  gammas: Float64Array;
  /** C at each gamma. */
  styleEffects: Matrix[];
  /** a_0 at each gamma (features). */
  neutralWeights: Float64Array[];
  nonZeroCounts: Int32Array;
  /** Empty when gamma was given. */
  cvError: Float64Array;
  cvStandardError: Float64Array;
  minimumIndex: number;
  oneStandardErrorIndex: number;
  selectedIndex: number;
  cvUnconvergedSolves: number;
}

export interface EmotionFit {
  model: EmotionModel;
  path: EmotionPath;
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
  /** The same change measured on the rows of X (analyse only; NaN from emotionFeatures). */
  measuredChangePercent: number;
  sign: -1 | 0 | 1;
  /** Every C entry of this DoF for this style is exactly 0. */
  zero: boolean;
  sourceEffects: Float64Array;
  sourceChangePercent: Float64Array;
  sourceZero: boolean[];
}

export interface EmotionFeatures {
  /** warnings: filled by analyse (one file, or one actor), empty from emotionFeatures. */
  styles: { style: string; dofs: EmotionDofEffect[]; warnings: string[] }[];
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

/** Options of the synthetic demo corpus; every field is optional (defaults 2007, 13, 3, 60). */
export interface DemoCorpusOptions {
  seed?: number;    // whole number 0..2^53-1
  actors?: number;  // 1..99
  takes?: number;   // 1..9
  fps?: number;     // 60 or 120
}

export interface DemoTrial {
  name: string;     // "a01_angry_2.bvh"
  actor: number;    // 1-based
  style: 'neutral' | 'happy' | 'angry' | 'sad' | 'fearful';
  take: number;     // 1-based
}

/** Role name (pelvis, spine, neck, head, clavicle_l, shoulder_l, elbow_l, wrist_l, hip_l, knee_l, ankle_l, toe_l, ... _r) -> joint name. */
export type RoleEdits = Record<string, string | null>;

export interface GaitOptions {
  roles?: RoleEdits;
  /** Metres per file unit; inferred from body size when absent. */
  unitScale?: number;
  /** Accept a clip that is one looping cycle. */
  useLoopingClips?: boolean;
  maxDurationDeviation?: number;
  positionChannels?: 'auto' | 'add' | 'replace';
}

export interface TrialLabel {
  actor: string;
  style: string;
  take: string;
}

/** One file's label, or why it has none (parseLabels, labelsFromFile). */
export type LabelOrError = TrialLabel | { error: string };

export interface DatasetOptions extends Omit<GaitOptions, 'roles'> {
  dofs?: string;  // "paper" | "all flexion" | "all angles" | "hip_l.flexion, knee_r.abduction, ..."
  samples?: number;
  selection?: 'middle' | 'mean' | 'every' | 'whole clip';
  labelPattern?: string;  // e.g. "{actor}-{style}-{take}", "*" matches anything
  neutralStyle?: string;
  roles?: (RoleEdits | null)[];
  labels?: (TrialLabel | null)[];
}

/** The data matrix X: one row per (sample, DoF), DoF fastest; angles in degrees, means not removed. */
export interface Dataset {
  X: Matrix;
  rowMeans: Float64Array;
  rows: { sample: Int32Array; trial: Int32Array; cycle: Int32Array; dof: Int32Array };
  dofs: string[];
  trials: {
    name: string; label: TrialLabel; usable: boolean; reason: string; notes: string[];
    firstSample: number; sampleCount: number; gait: Record<string, unknown>; roles: Record<string, unknown>;
  }[];
  neutralStyle: string;
}

export interface SeparationOptions {
  sources?: number; positive?: boolean; bandLimit?: number; maxDelay?: number; restarts?: number; seed?: number;
  tolerance?: number; maxIterations?: number; periodic?: boolean; nmfIterations?: number; delayCandidates?: number; searchInterval?: number;
}

export interface FitProgress { restart: number; iteration: number; cost: number; vaf: number }

/** One restart of separate() (separateRestart), in the fit's own scaling; analyse's restartFits joins them to the bit. */
export interface RestartFit {
  restart: number; period: number;
  /** sources x band-limited bins 1..bandLimit, real and imaginary parts row-major */
  spectra: { rows: number; cols: number; re: Float64Array; im: Float64Array };
  weights: Matrix; delays: Matrix; rowCost: Float64Array;
  history: { iteration: number; cost: number; vaf: number; maxDelayChange: number; replacedSource: number }[];
  stop: 'converged' | 'iteration limit' | 'exact fit' | 'cancelled'; plateau: boolean; budget: number;
}

/** The anechoic model: x_i(t) = mean_i + sum_j a_ij s_j(t - tau_ij); delays in samples. */
export interface SeparationResult {
  /** coefficients: S_j(k) per source j as re, im pairs for k = 0..bandLimit (as in the model file); samples: count x period, unit RMS. */
  sources: { period: number; bandLimit: number; coefficients: number[][]; samples: Matrix };
  weights: Matrix; delays: Matrix; rowMeans: Float64Array; reconstruction: Matrix;
  vaf: number; vafPerRow: Float64Array; cost: number;
  /** replacedSource >= 0: not an iteration but that source regrown from the others' residual and the fit rerun (kept: it ended lower). */
  history: { iteration: number; cost: number; vaf: number; maxDelayChange: number; replacedSource: number }[];
  stopReason: string; restartUsed: number; restartCosts: Float64Array;
  /** "1 - ||X - X^||^2 / ||X - row means||^2" */
  vafDefinition: string;
}

/** The paper's Fig. 1: VAF per method (rows of vaf, in the order of methods) and n. NaN = not run (cancelled). */
export type BaselineMethodName = 'pca' | 'fastica' | 'anechoic' | 'anechoic-positive';
export interface SweepOptions extends SeparationOptions {
  minSources?: number; maxSources?: number; methods?: BaselineMethodName[]; fastIcaSeed?: number;
}
export interface SweepProgress { method: BaselineMethodName; sources: number; cell: number; cells: number; iteration: number; vaf: number }
export interface SweepResult { sources: Int32Array; methods: BaselineMethodName[]; vaf: Float64Array[]; cancelled: boolean }
/** Held-out VAF across trials: sources learned on the other folds' trials, weights and delays fitted on the held-out ones. */
export interface CrossValidationOptions extends SeparationOptions { folds?: number; minSources?: number; maxSources?: number; foldSeed?: number }
export interface CrossValidationProgress { sources: number; fold: number; step: number; steps: number }
export interface CrossValidationResult {
  sources: Int32Array; trainingVaf: Float64Array; heldOutVaf: Float64Array; foldOfTrial: Int32Array; cancelled: boolean;
}

// ---- the whole analysis (wasm/core/pipeline/analysis.hpp) ----
export interface AnalysisOptions extends Omit<DatasetOptions, 'roles'>, SeparationOptions {
  gamma?: number;
  gammaSelection?: 'minimum' | 'oneStandardError';
  actorOffsets?: boolean;
  fitEmotions?: boolean;  // true
  /** Also build the synthesis model (anechoic-lab-model JSON) in the result. */
  synthesis?: boolean;
  /** rows x samples of X; refused (Error stating the limit) before the fit. Default browserMatrixValueLimit; 0 = none. */
  maxMatrixValues?: number;
  /** The fit's restarts computed elsewhere (separateRestart 0..restarts-1 on this X with these options): joined, not refitted. */
  restartFits?: RestartFit[];
  /** The dataset keepDataset built of these motions, names and options: used, not built again. */
  keptDataset?: KeptDataset;
  /** The emotion model's cross-validation folds computed apart (emotionCvFolds on kept.emotionTrials(options)): joined, not computed. */
  emotionCvFolds?: EmotionCvFolds[];
}

/** analyse's dataset kept in the wasm heap (keepDataset). Caller deletes. */
export interface KeptDataset {
  /** As analyse's result.dataset. */
  dataset(): AnalysisResult['dataset'];
  /** The emotion model's input of analyse's fit of it with these options (restartFits), as emotionCvFolds takes it, and why the model cannot be fitted ('' when it can). */
  emotionTrials(options: AnalysisOptions): { trials: EmotionFitOptions; reason: string };
  delete(): void;
}

export type AnalysisProgress =
  | { stage: 'dataset' | 'separation' | 'comparison' | 'emotion model' | 'synthesis model' }
  | { stage: 'separation'; restart: number; iteration: number; cost: number; vaf: number };

export interface AnalysisResult {
  dataset: Omit<Dataset, 'trials'> & { sampleTrial: Int32Array; samples: number; selection: string;
    trials: { name: string; label: TrialLabel; usable: boolean; reason: string; notes: string[]; firstSample: number; sampleCount: number;
      gait: { method: string; cycles: { startFrame: number; endFrame: number; duration: number; kept: boolean }[];
        keptCycles: number; cycleDuration: number; cadence: number; speed: number } }[] };
  separation: SeparationResult;
  /** True when progress returned false: separation holds the best model so far, nothing below is present. */
  cancelled: boolean;
  vafDefinition: string;
  pca?: { vaf: number; components: number; singularValues: Float64Array; vafPerDof: Float64Array; vafPerTrial: Float64Array };
  /** Pooled VAF per DoF and per trial (NaN for an unusable trial). */
  vafPerDof?: Float64Array;
  vafPerTrial?: Float64Array;
  /** One row per sample: weights and delays, features p = dof * sources + source. */
  emotionTrials?: { weights: Matrix; delays: Matrix; styles: string[]; folds: string[]; neutral: string };
  emotionFitted?: boolean;
  emotionReason?: string;
  /** With options.synthesis: the model for synthesizerFromJson, or the reason there is none. */
  synthesisModel?: string;
  synthesisReason?: string;
  emotion?: {
    model: EmotionModel;
    path: EmotionPath;
    crossValidated: boolean;
    features: EmotionFeatures['styles'];
    description: string[];
    /** Where the data cannot answer: a style (neutral included) with one file, or all its files from one actor. */
    warnings: string[];
    delays: { styles: { style: string; trials: number; mean: Float64Array; spread: Float64Array }[]; medianRatio: number; styleIndependent: boolean; summary: string };
    /** (styles + 1) x dofs x (sources + 1) x (sources + 1), neutral first: each style's augmented Gram matrices of the delayed sources at its own samples' delays (docs/emotion-model.md); pass as emotionFeatures' gram. */
    gram: Float64Array;
  };
}

/** A synthesis model (wasm/core/synthesis/synthesis.hpp). Style values: one number per styles() entry, any real (blends, exaggerations). Caller deletes. */
export interface Synthesizer {
  styles(): string[];
  neutral(): string;
  /** Joints, then end sites: the points of pointPositions. */
  pointCount(): number;
  pointNames(): string[];
  /** Parent point per point, -1 for the root. */
  pointParents(): Int32Array;
  /** One cycle: framesPerCycle x pointCount x 3, the root travelling one stride. Fast: for every slider move. */
  pointPositions(styleValues: ArrayLike<number>, framesPerCycle: number): Float64Array;
  cycleSeconds(styleValues: ArrayLike<number>): number;
  /** Root displacement per cycle (x, y, z in file units). */
  stride(styleValues: ArrayLike<number>): Float64Array;
  toBvh(styleValues: ArrayLike<number>, cycles: number, fps: number): string;
  /** `cycles` cycles at `fps` (frames cover [0, cycles x duration]) as a Motion; caller deletes it. */
  motion(styleValues: ArrayLike<number>, cycles: number, fps: number): Motion;
  /** Header frame,time,<point>_x,_y,_z...; one row per frame. */
  pointsCsv(styleValues: ArrayLike<number>, cycles: number, fps: number): string;
  /** pointPositions' cycle and its plausibility report from the same poses (report: JSON text, docs/cli.md anechoic-synth's plausibility). */
  reportedCycle(styleValues: ArrayLike<number>, framesPerCycle: number): { positions: Float64Array; report: string };
  /** The plausibility report (JSON text) of the walk toBvh(styleValues, cycles, fps) writes. */
  report(styleValues: ArrayLike<number>, cycles: number, fps: number): string;
  /** What the foot lock changes in the walk of these values: samples (rows) x the legs' hip, knee and ankle rotation channels (cols), degrees, row-major; 0 rows with free feet. For share links. */
  lockEffect(styleValues: ArrayLike<number>): { rows: number; cols: number; data: Float64Array };
  /** From now on the walk of exactly these values uses `effect` (the sender's lockEffect) in place of this model's own lock. */
  shareLock(styleValues: ArrayLike<number>, effect: { rows: number; cols: number; data: ArrayLike<number> }): void;
  /** The model as an anechoic-lab-model version 1 JSON document. */
  toJson(): string;
  notes(): string[];
  delete(): void;
}

export interface CycleReconstruction {
  /** Viewer positions of the trial's selected cycle: frameCount x (joints + end sites) x 3. */
  original: Float64Array;
  /** The same cycle with its modelled flexions set to measured + (X^ - X), one per X^ given. */
  reconstructions: Float64Array[];
  frameCount: number;
  frameTime: number;
  cycle: number;
  startFrame: number;
  endFrame: number;
  /** DoFs x samples: the trial's rows of X for this sample. */
  measured: Matrix;
  /** Per DoF: 1 when the walk sets it. */
  applied: Int32Array;
  notes: string[];
}

/** One made stimulus (wasm/core/stimuli/stimulus_set.hpp): its CSV and BVH text, their SHA-256, timing, and the screen coordinates (px, frames x dots x 2) to draw. */
export interface MadeStimulus {
  id: string; csv: string; bvh: string; csvSha256: string; bvhSha256: string;
  frames: number; fps: number; durationSeconds: number; cycleSeconds: number;
  walkerHeightPx: number; dotSizePx: number; dots: number;
  /** Per dot: 0 walker, 1 lifetime, 2 noise. */
  kinds: Int32Array;
  screen: Float64Array;
  /** The camera of `screen` (column-major 4x4, on positions in file units): clip = projection * view * (x, y, z, 1). */
  view: Float64Array; projection: Float64Array; near: number; far: number;
  /** Display mannequin only: every joint below the carrier in the dots' frame (file units, frames x joints x 3), and each walker dot's joint. */
  body?: { jointNames: string[]; parents: Int32Array; positions: Float64Array; dotJoint: Int32Array };
}

/** The stimulus studio on one model (docs/stimuli.md); the same sets as `anechoic stimuli`. Caller deletes. */
export interface StimulusStudio {
  designCount(designJson: string): number;
  expand(designJson: string): { id: string; parameters: string }[];
  make(designJson: string, index: number, bvh: boolean): MadeStimulus;
  /** manifest.json and manifest.csv of the stimuli made so far (by index). */
  manifest(designJson: string, modelFile: string, modelSha256: string): { json: string; csv: string };
  /** Throws for a malformed, oversized, newer or tampered manifest. */
  manifestPromise(manifestJson: string): { appVersion: string; modelSha256: string; ids: string[]; csvSha256: string[] };
  reset(): void;
  delete(): void;
}

/** Options of validateAcrossActors; the fit options as for separate(). */
export interface ValidationOptions extends SeparationOptions {
  /** The word for a group in messages: 'actor' (default), 'take' or 'file' (the groups themselves are the argument). */
  groupBy?: 'actor' | 'take' | 'file';
  minSources?: number;
  maxSources?: number;
  /** n of the style classification (the analysis's n). */
  classifySources?: number;
  positive?: boolean;
  /** The chosen n is the smallest within this of the best held-out VAF (0.005 = half a percentage point). */
  tolerance?: number;
  fastIcaSeed?: number;
  /** Every cell computed apart (validationCell with the same arguments, in any order): joined instead of computed, to the same result bit for bit. */
  cells?: ValidationCell[];
}

/** One (method, n, fold) cell of the validation: PCA's values are one per n (one SVD), the others' one; an anechoic fold at classifySources keeps its weights. */
export interface ValidationCell {
  index: number;
  values: Float64Array;
  trainWeights: Matrix | null;
  testWeights: Matrix | null;
}

/** Leave-one-group-out validation: per method, VAF per n in-sample (fit on all rows) and held out (sources learned without the group, only its weights and delays fitted). */
export interface ValidationResult {
  by: string;
  done: boolean;
  /** Why not done (fewer than 2 groups, a sample without a group, too few rows for maxSources). */
  reason: string;
  cancelled: boolean;
  groups: string[];
  curves?: { method: 'pca' | 'fastica' | 'anechoic' | 'anechoic-positive'; n: Int32Array; inSampleVaf: Float64Array; heldOutVaf: Float64Array }[];
  /** The smallest n whose anechoic held-out VAF is within `tolerance` of the best, and the rule in words. */
  chosen?: { method: string; n: number; rule: string };
  /** Each held-out sample's style from its held-out anechoic weights (nearest style mean, diagonal LDA); confusion[true][predicted] in `styles` order (neutral first); chance = the largest style's share. */
  classification?: { sources: number; classifier: string; styles: string[]; confusion: number[][]; samples: number; accuracy: number; chance: number };
}

export interface AnechoicModule {
  /** A stimulus studio from an anechoic-lab-model JSON text; throws naming model.json for a bad model. */
  stimulusStudioFromJson(modelJson: string): StimulusStudio;
  /** SHA-256 of the text's UTF-8 bytes, lower-case hex. */
  sha256Hex(text: string): string;
  /** The app version stimulus manifests record (package.json's at build time). */
  stimulusAppVersion(): string;
  /** Never throws for bad input: errors and warnings are in diagnostics; motion is null on error. */
  parseBvh(text: string, fileName: string): { motion: Motion | null; diagnostics: Diagnostic[] };
  /** parseBvh on raw bytes (a Uint8Array of the file): one copy instead of a string conversion. */
  parseBvhBytes(bytes: Uint8Array, fileName: string): { motion: Motion | null; diagnostics: Diagnostic[] };
  /** Throws an Error whose message is the first error diagnostic's text. */
  readBvh(text: string, fileName: string): Motion;
  /** x(t - delay) for a periodic signal, fractional delay in samples (KissFFT). */
  circularDelay(signal: Float64Array | number[], delaySamples: number): Float64Array;
  /** PCA of a rows x cols matrix given row-major (Eigen BDCSVD). */
  pca(data: Float64Array | number[], rows: number, cols: number, components: number): PcaResult;
  /** PCA of X with each source scaled to unit RMS and its weights the other way (X^ and vaf as pca's). */
  pcaUnitRms(X: Matrix, components: number): { vaf: number; weights: Matrix; sources: Matrix };
  /** 1 - ||X - X^||^2 / ||X - row means of X||^2; throws an Error when the shapes differ. */
  varianceAccountedFor(X: Matrix, Xhat: Matrix): number;
  /** FastICA (log-cosh, symmetric) on the rows of X; throws an Error naming a bad component count or rank. */
  fastIca(X: Matrix, options: { components?: number; seed?: number; maxIterations?: number; tolerance?: number }): FastIcaResult;
  /** Sparse emotion model (Eq. 8-9) with the whole gamma path; throws an Error naming bad input. */
  fitEmotionModel(options: EmotionFitOptions): EmotionFit;
  /** The number of cross-validation folds of fitEmotionModel(options). */
  emotionCvFoldCount(options: EmotionFitOptions): number;
  /** Folds first..first + count - 1 of fitEmotionModel(options)'s cross-validation alone (a worker pool); cvFolds joins them. */
  emotionCvFolds(options: EmotionFitOptions, first: number, count: number): EmotionCvFolds;
  /** Amplitude changes per style and DoF, and their description in words. gram: dofs x sources x sources (all styles), that per style (neutral first), or per style with (sources + 1) square blocks (analyse's emotion.gram). */
  emotionFeatures(model: EmotionModel, options: { dofNames: string[]; gram?: Float64Array | number[] }): EmotionFeatures;
  /** Circular delay statistics per style and whether delays are style-independent. */
  emotionDelayStatistics(options: {
    delays: Float64Array | number[]; trials: number; features: number; period: number;
    styles: string[]; neutral: string; sources: number; weights?: Float64Array | number[]; weightFraction?: number;
  }): EmotionDelayStatistics;
  /** The demo corpus's trials in order (actor, style, take); cheap, generates nothing. */
  demoCorpusLayout(options: DemoCorpusOptions): DemoTrial[];
  /** BVH text of the index-th trial of the layout; equals that file of the whole corpus. */
  generateDemoFile(options: DemoCorpusOptions, index: number): { name: string; text: string };
  /** The anechoic fit. progress (or null) is called every iteration; returning false cancels (best so far is returned). */
  separate(X: Matrix, options: SeparationOptions, progress: ((p: FitProgress) => boolean | void) | null): SeparationResult;
  /** Restart `restart` (0..options.restarts-1) of separate() alone, for a worker pool; analyse's restartFits joins them. */
  separateRestart(X: Matrix, options: SeparationOptions, restart: number, progress: ((p: FitProgress) => boolean | void) | null): RestartFit;
  baselineSweep(X: Matrix, options: SweepOptions, progress: ((p: SweepProgress) => boolean | void) | null): SweepResult;
  /** Leave-one-actor-out validation (docs/emotion-model.md): X's rows sample-major (dataset.X of analyse or buildDataset), one group (actor) and style per sample. The same numbers as `anechoic analyze --validate`. progress({cell, cells}); false cancels. */
  validateAcrossActors(X: Matrix, dofs: number, groups: string[], styles: string[], neutralStyle: string, options: ValidationOptions, progress: ((p: { cell: number; cells: number }) => boolean | void) | null): ValidationResult;
  /** The validation's cells, to compute apart (a worker pool): how many, or 0 and the reason validateAcrossActors would give. */
  validationCells(X: Matrix, dofs: number, groups: string[], styles: string[], options: ValidationOptions): { count: number; reason: string };
  /** Cell `index` (0..count-1) of the validation alone; validateAcrossActors's options.cells joins them. */
  validationCell(X: Matrix, dofs: number, groups: string[], styles: string[], options: ValidationOptions, index: number): ValidationCell;
  crossValidateSources(X: Matrix, trialOfRow: ArrayLike<number>, options: CrossValidationOptions, progress: ((p: CrossValidationProgress) => boolean | void) | null): CrossValidationResult;
  /** VAF of each group of rows (labels[i] = group of row i). */
  vafByLabel(X: Matrix, Xhat: Matrix, labels: Int32Array | number[]): Float64Array;
  /** Data made exactly from the anechoic model, for tests and demos. */
  syntheticMixture(options: { rows?: number; samples?: number; sources?: number; harmonics?: number; positive?: boolean;
    maxDelay?: number; noise?: number; seed?: number }): { X: Matrix; clean: Matrix; weights: Matrix; delays: Matrix };
  /** Joint-role mapping by names and topology; `missing` lists roles not found, `message` says so in words. */
  jointRoles(motion: Motion): { roles: Record<string, { joint: string; index: number; source: string }>; missing: string[]; message: string };
  /** Flexion, abduction and rotation per joint and frame, in degrees, in the body frame found from the motion. */
  jointAngles(motion: Motion, options: GaitOptions): { columns: string[]; degrees: Matrix; [key: string]: unknown };
  /** Foot contacts, cycles, cadence, speed; usable or the reason not. Throws when roles are missing. */
  analyseGait(motion: Motion, options: GaitOptions): Record<string, unknown> & { usable: boolean; reason: string };
  /** X of every usable trial; unusable ones are listed with their reason and give no rows. */
  buildDataset(motions: Motion[], names: string[], options: DatasetOptions): Dataset;
  /** Joints then end sites, frames x (joints + end sites) x 3, with the position-channel convention of the angles. */
  viewerPositions(motion: Motion, options: Pick<GaitOptions, 'positionChannels'>): { positions: Float64Array; positionsReplaceOffsets: boolean };
  /** The default file-name rule, or `pattern` when given and matching. */
  labelFromFileName(fileName: string, pattern: string): TrialLabel & { matched: boolean };
  /** Labels by a rule the user chooses (the CLI's --labels RULE, docs/cli.md): '' (the default guess), 'style_actor_take', 'actor_style_take', 'folder' (the style is the file's folder; names may be paths with '/'), a template '{actor}-{style}-T{take}', or a regular expression with (?<style>), (?<actor>), (?<take>) groups. A file the rule does not match gets `error` naming it; a bad rule throws. */
  parseLabels(names: string[], rule: string): LabelOrError[];
  /** Labels from a label file's text (CSV with a header naming file and style, optionally actor and take; or JSON); a row's file names a path or a file name. Throws naming the file and line for a bad file or a row that names none of `names`; a name no row names gets `error`. */
  labelsFromFile(names: string[], text: string, fileName: string): LabelOrError[];
  /** The index-th trial as a Motion handle (caller deletes it), no text: the fast path. */
  generateDemoMotion(options: DemoCorpusOptions, index: number): Motion;
  /** BVH texts of every trial (195 by default, about 37 MB of text). */
  generateDemoCorpus(options: DemoCorpusOptions): { name: string; text: string }[];
  /** The whole pipeline (dataset, fit, PCA, emotion model). progress: stage starts, then every iteration; false cancels. */
  analyse(motions: Motion[], names: string[], options: AnalysisOptions, progress: ((p: AnalysisProgress) => boolean | void) | null): AnalysisResult;
  /** The dataset analyse would build (same motions, names and options), kept for analyse's keptDataset. */
  keepDataset(motions: Motion[], names: string[], options: AnalysisOptions): KeptDataset;
  /** The largest X (rows x samples values) analyse accepts by default: 20,000 rows of 100 samples. */
  readonly browserMatrixValueLimit: number;
  /**
   * The option ranges the core accepts (the CLI and the page use the same): sources per fit, the VAF
   * table's 1..sweepSources, samples per cycle, a saved synthesised walk's cycles and fps, the demo
   * corpus's options; and the demo corpus's default options.
   */
  limits(): {
    sources: { min: number; max: number };
    sweepSources: number;
    samples: { min: number; max: number };
    synthesis: { cycles: { min: number; max: number; default: number }; fps: { min: number; max: number; default: number } };
    demo: { defaults: { seed: number; actors: number; takes: number; fps: number }; actors: { min: number; max: number }; takes: { min: number; max: number }; fps: number[] };
  };
  /** X^ of PCA with `components` components (row means added back). */
  pcaReconstruction(X: Matrix, components: number): Matrix;
  /** Sample `sampleOfTrial` of one trial, cut with the analysis' dataset settings, as walks: original and one per X^ (DoFs x samples). */
  reconstructCycle(motion: Motion, name: string, options: Partial<Pick<DatasetOptions, 'dofs' | 'samples' | 'selection'>> & { unitScale?: number; useLoopingClips?: boolean; roles?: Record<string, string | null> | null }, sampleOfTrial: number, reconstructions: Matrix[]): CycleReconstruction;
  /** A saved model; refuses other formats and newer versions. Caller deletes the result. */
  synthesizerFromJson(text: string): Synthesizer;
  /** Runs the analysis (dofs, samples, labelPattern, neutralStyle, sources, positive, restarts, maxIterations, seed, gamma) and builds the model (referenceTrial, harmonics; meanSkeleton: bone offsets averaged over the trials; keepDataStride: a cycle travels the data's stride instead of the legs' own; freeFeet: no foot lock, which is on by default). Caller deletes. */
  buildSynthesizer(motions: Motion[], names: string[], options: Partial<AnalysisOptions> & { referenceTrial?: number; harmonics?: number; meanSkeleton?: boolean; keepDataStride?: boolean; freeFeet?: boolean }): Synthesizer;
}

export default function createAnechoicModule(options?: { wasmBinary?: ArrayBuffer | Uint8Array }): Promise<AnechoicModule>;
