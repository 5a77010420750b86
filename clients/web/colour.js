// Colours for the viewer: one per particle kind, and a perceptually uniform map (viridis) for
// velocity magnitude and pressure.

// The codes of solver/include/mitralsph/particles/particle_kind.hpp (the HDF5 `kinds` attribute).
export const KINDS = [
  {code: 0, name: 'fluid', colour: '#3b82c4'},
  {code: 1, name: 'wall', colour: '#6b6b6b'},
  {code: 2, name: 'elastic', colour: '#e8762c'},
  {code: 3, name: 'inlet buffer', colour: '#43a047'},
  {code: 4, name: 'outlet buffer', colour: '#8e44ad'},
];
export const UNKNOWN_KIND_COLOUR = '#c0c0c0';

// Viridis at nine evenly spaced stops (matplotlib's table), interpolated linearly.
const VIRIDIS = [
  [68, 1, 84], [72, 40, 120], [62, 74, 137], [49, 104, 142], [38, 130, 142],
  [31, 158, 137], [53, 183, 121], [109, 205, 89], [180, 222, 44], [253, 231, 37],
];

export const LEVELS = 64;

// LEVELS css colours from the low to the high end of the map.
export const RAMP = Array.from({length: LEVELS}, (_, i) => {
  const s = (i / (LEVELS - 1)) * (VIRIDIS.length - 1);
  const k = Math.min(Math.floor(s), VIRIDIS.length - 2);
  const f = s - k;
  const c = VIRIDIS[k].map((a, j) => Math.round(a + f * (VIRIDIS[k + 1][j] - a)));
  return `rgb(${c[0]},${c[1]},${c[2]})`;
});

// The level of value v in [lo, hi]; a flat range maps to the middle.
export function level(v, lo, hi) {
  if (!(hi > lo)) return LEVELS >> 1;
  const t = (v - lo) / (hi - lo);
  return Math.max(0, Math.min(LEVELS - 1, Math.floor(t * LEVELS)));
}
