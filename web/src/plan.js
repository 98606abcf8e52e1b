// The viewer's pure part: what a plan's JSON means for the picture (no DOM, no three.js), so
// that node can test it (tests/web/plan_test.mjs).

// FNV-1a over the SKU's UTF-8 bytes: a colour that depends on the SKU alone, the same in every
// plan, bin and browser.
export function skuHash(sku) {
  let h = 0x811c9dc5;
  for (const byte of new TextEncoder().encode(String(sku))) {
    h ^= byte;
    h = Math.imul(h, 0x01000193) >>> 0;
  }
  return h;
}

// [r, g, b] in 0..1 from HSL (h in degrees, s and l in 0..1).
export function hsl(h, s, l) {
  const k = (n) => (n + h / 30) % 12;
  const a = s * Math.min(l, 1 - l);
  const f = (n) => l - a * Math.max(-1, Math.min(k(n) - 3, Math.min(9 - k(n), 1)));
  return [f(0), f(8), f(4)];
}

// 24 well-separated colours (hue steps of 30 degrees, two lightnesses).
export const kPalette = Array.from({ length: 24 }, (_, i) =>
  hsl((i % 12) * 30 + (i >= 12 ? 15 : 0), 0.65, i >= 12 ? 0.42 : 0.6));

// Each SKU's colour: its hash's palette slot, or, when an earlier SKU (in sorted order) holds it,
// the next free one. A SKU keeps its colour across bins, steps and browsers, and across plans
// unless two of a plan's SKUs want one slot; up to 24 SKUs all differ.
export function skuColours(skus) {
  const taken = new Set();
  const out = new Map();
  for (const sku of [...new Set(skus)].sort()) {
    let slot = skuHash(sku) % kPalette.length;
    if (taken.size < kPalette.length) {
      while (taken.has(slot)) slot = (slot + 1) % kPalette.length;
      taken.add(slot);
    }
    out.set(sku, kPalette[slot]);
  }
  return out;
}

// Red (bad) to green (good) through yellow, t in 0..1.
export function rampColour(t) {
  const c = Math.max(0, Math.min(1, Number.isFinite(t) ? t : 0));
  return hsl(120 * c, 0.75, 0.5);
}

// The CoM margin (mm) shown fully green: a centre of mass this far inside its support polygon.
export const kGoodComMarginMm = 50;

export const kColourModes = ['sku', 'support', 'com_margin'];

// `colours`: skuColours of the plan's SKUs.
export function placementColour(p, mode, colours) {
  if (mode === 'support') return rampColour(p.support);
  if (mode === 'com_margin') return rampColour((p.com_margin ?? 0) / kGoodComMarginMm);
  return colours.get(p.sku) ?? kPalette[skuHash(p.sku) % kPalette.length];
}

// A bin's placements in the plan's `sequence` order (the order a robot places them): the first
// `step` of them are what the picture shows at that step.
export function orderedPlacements(bin) {
  const list = Array.isArray(bin?.placements) ? bin.placements.slice() : [];
  return list.sort((a, b) => a.sequence - b.sequence);
}

function fmt(v, digits = 3) {
  if (v === null || v === undefined) return 'n/a';
  return typeof v === 'number' ? String(Number(v.toFixed(digits))) : String(v);
}

// The hover label; weight only where the plan states it per placement.
export function placementLabel(p, units) {
  const size = Array.isArray(p.size) ? p.size.map((v) => fmt(v, 2)).join(' × ') : 'n/a';
  return [
    `sku        ${p.sku}`,
    `unit       ${p.unit}`,
    `sequence   ${p.sequence}`,
    `size       ${size} ${units}`,
    `weight     ${p.weight === undefined ? 'n/a' : fmt(p.weight) + ' kg'}`,
    `support    ${fmt(p.support)}`,
    `com_margin ${fmt(p.com_margin, 2)} mm`,
    `load       ${fmt(p.load)} kg`,
  ].join('\n');
}

// What the page was asked for: ?job=ID (a pack job) or ?execution=ID (an execute job), and the
// API key from the fragment (#key=...; never sent to the server in the URL).
export function parseLocation(search, hash) {
  const q = new URLSearchParams(search);
  const h = new URLSearchParams(String(hash || '').replace(/^#/, ''));
  return { job: q.get('job') || '', execution: q.get('execution') || '', key: h.get('key') || '' };
}

// Playback speed: about 10 s for a whole bin whatever its size, one step a frame at least.
export function stepsPerTick(total, ticksPerSecond = 30, seconds = 10) {
  return Math.max(1, Math.ceil(total / (ticksPerSecond * seconds)));
}
