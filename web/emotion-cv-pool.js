// The emotion model's cross-validation (leave one trial out along the γ path, the analysis's costliest
// part after the fit) on a pool of workers: the folds in contiguous pieces (emotionCvFolds), each in
// whichever worker is free, joined by the session worker's analyse (emotionCvFolds). Each fold is
// computed alone by the same core function on the same trials, and each trial's errors come from its
// one fold, so the model does not depend on the pool size or on the pieces (tested: 1, 2 and 3
// workers against analyse alone, under Node with the real wasm).
import { runOnLanes } from './worker-pool.js';

/**
 * The pieces of `folds` folds for `size` workers: two per worker (so that a worker that finishes
 * early takes another), contiguous, at least one fold each: [{first, count}].
 */
export function cvPieces(folds, size) {
  const pieces = Math.max(1, Math.min(folds, 2 * size));
  return Array.from({ length: pieces }, (_, p) => {
    const first = Math.floor((folds * p) / pieces);
    return { first, count: Math.floor((folds * (p + 1)) / pieces) - first };
  });
}

/**
 * Runs folds 0..folds-1 of `trials` (the session worker's emotionTrials) on up to `size` workers
 * from spawn() (sweep-worker.js clients). onPieces({done, total, folds}) after every piece. Resolves
 * the pieces (emotionCvFolds answers), for analyse's emotionCvFolds.
 */
export async function runEmotionCvPool({ trials, folds, size, spawn, workers = [], onPieces = () => {} }) {
  const pieces = cvPieces(folds, size);
  const answers = new Array(pieces.length);
  let done = 0;
  let foldsDone = 0;
  await runOnLanes({
    count: pieces.length, size, spawn, workers,
    run: async (worker, index) => {
      const { folds: answer } = await worker.call('emotionCvFolds', { trials, ...pieces[index] });
      answers[index] = answer;
      foldsDone += pieces[index].count;
      onPieces({ done: ++done, total: pieces.length, folds: foldsDone });
    },
  });
  return answers;
}
