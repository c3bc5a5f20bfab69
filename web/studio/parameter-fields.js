// The stimulus parameters the studio's form shows, with their units, in the core's JSON names
// (docs/stimuli.md). Values and defaults are the core's: the form is filled from the core's own
// expansion of an empty design, and every value is checked by the core, never here.

const choice = (...values) => values.map((v) => [v, v]);

/** [group legend, [field]]; field: {name, label, unit, kind: number|choice|flag|colour|list|triple, options, step, withUnit}. */
export const parameterGroups = [
  ['View', [
    { name: 'display', label: 'Show as', kind: 'choice', options: [['dots', 'dots'], ['mannequin', 'mannequin']],
      help: 'the same stimulus as dots or as a body: the same camera, frame times, inversion, mirroring, facing and travel' },
    { name: 'azimuthDeg', label: 'Azimuth', unit: '°', kind: 'number', step: 1, help: '0 = in front, 90 = the walker\'s left side, any value' },
    { name: 'elevationDeg', label: 'Elevation', unit: '°', kind: 'number', step: 1, help: '−90..90, above (> 0) or below' },
    { name: 'facingDeg', label: 'Facing', unit: '°', kind: 'number', step: 1, help: 'the walker turned about the vertical' },
    { name: 'projection', label: 'Projection', kind: 'choice', options: choice('orthographic', 'perspective') },
    { name: 'fieldOfViewDeg', label: 'Field of view', unit: '°', kind: 'number', step: 1, help: 'vertical, perspective only' },
  ]],
  ['Image and sizes', [
    { name: 'width', label: 'Width', unit: 'px', kind: 'number', step: 1 },
    { name: 'height', label: 'Height', unit: 'px', kind: 'number', step: 1 },
    { name: 'walkerHeight', label: 'Walker height', kind: 'number', step: 'any', withUnit: 'walkerHeightUnit', units: choice('px', 'deg') },
    { name: 'dotSize', label: 'Dot size', kind: 'number', step: 'any', withUnit: 'dotSizeUnit', units: choice('px', 'deg') },
    { name: 'viewingDistanceCm', label: 'Viewing distance', unit: 'cm', kind: 'number', step: 'any', help: 'for sizes in degrees of visual angle' },
    { name: 'pixelsPerCm', label: 'Screen', unit: 'px/cm', kind: 'number', step: 'any', help: 'for sizes in degrees of visual angle' },
    { name: 'dotColour', label: 'Dot colour', kind: 'colour' },
    { name: 'backgroundColour', label: 'Background', kind: 'colour' },
  ]],
  ['Timing', [
    { name: 'duration', label: 'Duration', kind: 'number', step: 'any', withUnit: 'durationUnit', units: choice('cycles', 's') },
    { name: 'speed', label: 'Speed', unit: '×', kind: 'number', step: 'any', help: '2 = each cycle in half its modelled time' },
    { name: 'fps', label: 'Frame rate', unit: 'fps', kind: 'number', step: 'any', help: 'frame k is at exactly k / fps s' },
    { name: 'startPhase', label: 'Start phase', unit: 'cycles', kind: 'number', step: 0.05, help: '[0, 1), 0 = right-foot contact' },
    { name: 'translating', label: 'Travelling (off: in place, treadmill)', kind: 'flag' },
  ]],
  ['Dots and manipulations', [
    { name: 'dotSet', label: 'Dot set', kind: 'choice', options: [['johansson13', 'Johansson 13'], ['troje15', 'Troje 15'], ['all', 'all joints'], ['custom', 'custom']] },
    { name: 'customDots', label: 'Custom dots', kind: 'list', help: 'roles, comma-separated (head, wrist_l, ankle_r, …), with the custom set' },
    { name: 'inverted', label: 'Inverted (upside down)', kind: 'flag' },
    { name: 'mirrored', label: 'Mirrored (left–right)', kind: 'flag' },
    { name: 'spatialScramble', label: 'Spatially scrambled', kind: 'flag' },
    { name: 'phaseScramble', label: 'Phase scrambled', kind: 'flag' },
    { name: 'lifetimeDots', label: 'Limited-lifetime dots', unit: 'dots', kind: 'number', step: 1, help: '0 = off; they replace the joint dots' },
    { name: 'lifetimeFrames', label: 'Lifetime', unit: 'frames', kind: 'number', step: 1 },
    { name: 'noiseDots', label: 'Noise dots', unit: 'dots', kind: 'number', step: 1 },
    { name: 'noiseRegion', label: 'Noise region', unit: '× box', kind: 'triple', help: 'lateral, vertical, depth half-extents as multiples of the walker\'s' },
    { name: 'noisePhase', label: 'Noise dots at random phases', kind: 'flag' },
    { name: 'seed', label: 'Seed', kind: 'number', step: 1, help: 'one seed for every random choice of the stimulus' },
  ]],
];

/** Manipulations of the dots alone: off and disabled while the stimulus is shown as a mannequin (the core refuses them with it). */
export const dotOnlyFields = ['spatialScramble', 'phaseScramble', 'lifetimeDots', 'lifetimeFrames', 'noiseDots', 'noiseRegion', 'noisePhase'];
