// The built-in demo corpus's generator options: the page generates it with these, and the build
// analyses the same corpus for the page (scripts/demo-analysis.mjs).
export const demoOptions = Object.freeze({ seed: 2007, actors: 13, takes: 3, fps: 60 });
