// web/src/arm.js: OPW forward kinematics, cell poses, the trajectory timeline (node --test).
import test from 'node:test';
import assert from 'node:assert/strict';
import {
  armInWorld, buildTimeline, linkPoints, poseOf, sampleAt, timelineAt, transform,
} from '../../web/src/arm.js';

// executor/cell/reference_cells.cpp's KUKA KR 120 R2500 pro.
const kr120 = { a1: 0.35, a2: 0.041, b: 0, c1: 0.675, c2: 1.15, c3: 1.0, c4: 0.215,
                offsets_deg: [0, -90, 0, 0, 0, 0], signs: [-1, 1, 1, -1, 1, -1] };
const near = (a, b, tol = 1e-9) => a.forEach((v, i) => assert.ok(Math.abs(v - b[i]) <= tol, `${a} vs ${b}`));

test('home (A1 45, A2 -90, A3 90, A5 90): upper arm up, forearm level, flange down', () => {
  // docs/executor.md: A2 = 0 is the upper arm horizontal; A1 turns about -z.
  const { points, flange } = linkPoints(kr120, [45, -90, 90, 0, 90, 0]);
  const s = Math.SQRT1_2;
  near(points[1], [0.35 * s, -0.35 * s, 0.675]);                   // shoulder
  near(points[2], [0.35 * s, -0.35 * s, 0.675 + 1.15]);            // elbow: upper arm vertical
  near(points[3], [0.35 * s, -0.35 * s, 1.825 - 0.041]);           // a2 below the forearm
  near(points[4], [1.35 * s, -1.35 * s, 1.784]);                   // wrist centre, c3 out
  near(points[5], [1.35 * s, -1.35 * s, 1.784 - 0.215]);           // flange, c4 below
  near([flange.R[0][2], flange.R[1][2], flange.R[2][2]], [0, 0, -1]);
});

test('A2 = 0 is the upper arm horizontal, forward', () => {
  const { points } = linkPoints(kr120, [0, 0, 0, 0, 0, 0]);
  near(points[2], [0.35 + 1.15, 0, 0.675]);
});

test('link lengths do not depend on the angles', () => {
  const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  for (const q of [[10, -40, 60, 30, -50, 80], [-120, -100, 20, -200, 100, 10]]) {
    const { points } = linkPoints(kr120, q);
    assert.ok(Math.abs(dist(points[1], points[2]) - 1.15) < 1e-12);
    assert.ok(Math.abs(dist(points[3], points[4]) - 1.0) < 1e-12);
    assert.ok(Math.abs(dist(points[4], points[5]) - 0.215) < 1e-12);
  }
});

test('cell poses: R = Rz(yaw) Ry(pitch) Rx(roll), then the translation', () => {
  const p = poseOf({ position: [1, 2, 3], rpy_deg: [0, 0, 90] });
  near(transform(p, [1, 0, 0]), [1, 3, 3]);
  const q = poseOf({ position: [0, 0, 0], rpy_deg: [90, 0, 90] });
  near(transform(q, [0, 1, 0]), [0, 0, 1]);  // Rx first: y -> z; Rz keeps z
  const world = armInWorld({ kinematics: kr120, base: { position: [0, 0, 1] }, tool: { position: [0, 0, 0.25] } },
                           [45, -90, 90, 0, 90, 0]);
  near(world.tool.t, [1.35 * Math.SQRT1_2, -1.35 * Math.SQRT1_2, 1 + 1.784 - 0.215 - 0.25]);
});

test('joint angles between samples are interpolated, the ends held', () => {
  const samples = [{ t: 0, q_deg: [0, 0, 0, 0, 0, 0] }, { t: 1, q_deg: [10, 20, 0, 0, 0, -10] },
                   { t: 2, q_deg: [10, 20, 0, 0, 0, -10] }];
  near(sampleAt(samples, 0.5), [5, 10, 0, 0, 0, -5]);
  near(sampleAt(samples, -1), [0, 0, 0, 0, 0, 0]);
  near(sampleAt(samples, 9), [10, 20, 0, 0, 0, -10]);
  assert.equal(sampleAt([], 0), null);
});

test('the timeline: placements at the end of their motion, by hand at the last one, restarts', () => {
  const seg = (step, stage, start, duration, carrying) => ({
    type: 'segment', bin: 0, step, segment: { stage, start_time: start, duration, carrying,
      samples: [{ t: start, q_deg: [0, 0, 0, 0, 0, 0] }, { t: start + duration, q_deg: [1, 1, 1, 1, 1, 1] }] } });
  const events = [
    { type: 'bin', bin: 0 },
    seg(0, 'pick', 0, 1, false), seg(0, 'transfer', 1, 2, true), seg(0, 'release', 3, 1, false),
    { type: 'placed', bin: 0, step: 0 },
    { type: 'manual_intervention', bin: 0, step: 1 }, { type: 'placed', bin: 0, step: 1 },
    seg(2, 'transfer', 4, 2, true), { type: 'placed', bin: 0, step: 2 },
    { type: 'done' },
  ];
  const tl = buildTimeline(events);
  assert.equal(tl.duration, 6);
  assert.deepEqual(tl.placed.map((p) => p.t), [4, 4, 6]);
  assert.ok(tl.done);
  assert.deepEqual(timelineAt(tl, 2), { bin: 0, placed: 0, carrying: 0, stage: 'transfer' });
  assert.equal(timelineAt(tl, 4).placed, 2);
  assert.equal(timelineAt(tl, 5).carrying, 2);
  assert.equal(timelineAt(tl, 6).placed, 3);
  const restarted = buildTimeline([...events.slice(0, 3), { type: 'restart' }, seg(0, 'pick', 0, 0.5, false)]);
  assert.equal(restarted.duration, 0.5);
  assert.equal(restarted.segments.length, 1);
});
