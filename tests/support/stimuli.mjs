// The 12-stimulus design of the reproducibility tests (3 anger levels x 2 views x 2 manipulation
// sets: inversion with noise dots; spatial + phase scrambling with limited-lifetime dots).
export const twelveStimuliDesign = {
  format: 'anechoic-lab-stimulus-design',
  version: 1,
  base: { dotSet: 'troje15', duration: 1, durationUnit: 's', fps: 30, seed: 11, walkerHeight: 300 },
  factors: [
    { name: 'angry', parameter: 'style.angry', levels: [0, 0.5, 1] },
    { name: 'view', parameter: 'azimuthDeg', levels: [0, 90] },
    {
      name: 'manipulation',
      levels: [
        { inverted: true, noiseDots: 10 },
        { spatialScramble: true, phaseScramble: true, lifetimeDots: 6, lifetimeFrames: 4 },
      ],
    },
  ],
};
