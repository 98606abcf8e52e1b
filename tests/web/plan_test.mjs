// web/src/plan.js: colours, order, labels, the page's URL (node --test).
import test from 'node:test';
import assert from 'node:assert/strict';
import {
  kPalette, orderedPlacements, parseLocation, placementColour, placementLabel, rampColour,
  skuColours, skuHash, stepsPerTick,
} from '../../web/src/plan.js';

test('a SKU keeps its colour whatever else the plan holds', () => {
  const alone = skuColours(['BOOK-HC']).get('BOOK-HC');
  assert.deepEqual(alone, kPalette[skuHash('BOOK-HC') % kPalette.length]);
  // With SKUs whose slots differ from its own, it keeps it.
  const others = ['A', 'B', 'C'].filter((s) => skuHash(s) % 24 !== skuHash('BOOK-HC') % 24);
  assert.deepEqual(skuColours(['BOOK-HC', ...others]).get('BOOK-HC'), alone);
});

test('up to 24 SKUs all get different colours; more reuse the palette', () => {
  const skus = Array.from({ length: 24 }, (_, i) => `SKU-${i}`);
  const colours = skuColours(skus);
  assert.equal(new Set([...colours.values()].map(String)).size, 24);
  const many = skuColours(Array.from({ length: 40 }, (_, i) => `SKU-${i}`));
  assert.equal(many.size, 40);
  for (const c of many.values()) assert.ok(kPalette.includes(c));
});

test('the palette is 24 distinct colours in 0..1', () => {
  assert.equal(kPalette.length, 24);
  assert.equal(new Set(kPalette.map(String)).size, 24);
  for (const c of kPalette) for (const v of c) assert.ok(v >= 0 && v <= 1);
});

test('support and CoM margin colour from red to green', () => {
  assert.deepEqual(placementColour({ support: 0 }, 'support'), rampColour(0));
  const [r0, g0] = rampColour(0);
  const [r1, g1] = rampColour(1);
  assert.ok(r0 > g0 && g1 > r1);
  assert.deepEqual(placementColour({ com_margin: 100 }, 'com_margin'), rampColour(1));  // clamped
  assert.deepEqual(placementColour({ com_margin: -3 }, 'com_margin'), rampColour(0));
  assert.deepEqual(rampColour(NaN), rampColour(0));
});

test('placements in sequence order, the plan left as it was', () => {
  const bin = { placements: [{ sequence: 2 }, { sequence: 0 }, { sequence: 1 }] };
  assert.deepEqual(orderedPlacements(bin).map((p) => p.sequence), [0, 1, 2]);
  assert.deepEqual(bin.placements.map((p) => p.sequence), [2, 0, 1]);
  assert.deepEqual(orderedPlacements({}), []);
});

test('the label names every figure; weight only when the plan has it', () => {
  const p = { sku: 'MUG', unit: 3, sequence: 7, size: [120, 120, 110], support: 0.789, com_margin: 40, load: 0.2 };
  const text = placementLabel(p, 'mm');
  for (const want of [/sku +MUG/, /unit +3/, /sequence +7/, /size +120 × 120 × 110 mm/, /weight +n\/a/,
                      /support +0\.789/, /com_margin +40 mm/, /load +0\.2 kg/]) {
    assert.match(text, want);
  }
  assert.match(placementLabel({ ...p, weight: 0.4 }, 'mm'), /weight +0\.4 kg/);
});

test('the page reads the job or execution from the query, the key from the fragment', () => {
  assert.deepEqual(parseLocation('?job=j1', ''), { job: 'j1', execution: '', key: '' });
  assert.deepEqual(parseLocation('?execution=e2', '#key=jpk_abc'), { job: '', execution: 'e2', key: 'jpk_abc' });
  assert.deepEqual(parseLocation('', ''), { job: '', execution: '', key: '' });
});

test('playback covers a bin in about 10 s, one step a frame at least', () => {
  assert.equal(stepsPerTick(17), 1);
  assert.equal(stepsPerTick(10000), 34);
  assert.ok(stepsPerTick(10000) * 30 * 10 >= 10000);
});
