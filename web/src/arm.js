// The robot's pure part (no DOM, no three.js): OPW forward kinematics as executor/kinematics/
// opw.cpp's LinkFrames (Brandstötter et al. 2014; docs/executor.md "Conventions and frames"),
// cell poses, and an execution's timeline from its trajectory stream. Metres and radians;
// matrices are row-major 3x3 arrays, poses {R, t}.

const kDeg = Math.PI / 180;

export function rz(a) {
  const c = Math.cos(a), s = Math.sin(a);
  return [[c, -s, 0], [s, c, 0], [0, 0, 1]];
}
export function ry(a) {
  const c = Math.cos(a), s = Math.sin(a);
  return [[c, 0, s], [0, 1, 0], [-s, 0, c]];
}
export function rx(a) {
  const c = Math.cos(a), s = Math.sin(a);
  return [[1, 0, 0], [0, c, -s], [0, s, c]];
}
export function mul(a, b) {
  return a.map((row) => [0, 1, 2].map((j) => row[0] * b[0][j] + row[1] * b[1][j] + row[2] * b[2][j]));
}
export function apply(m, v) {
  return m.map((row) => row[0] * v[0] + row[1] * v[1] + row[2] * v[2]);
}
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];

// A cell document's pose {"position", "rpy_deg"} (R = Rz·Ry·Rx, README "Cell document").
export function poseOf(doc) {
  const [r, p, y] = (doc?.rpy_deg || [0, 0, 0]).map((v) => v * kDeg);
  return { R: mul(mul(rz(y), ry(p)), rx(r)), t: (doc?.position || [0, 0, 0]).slice() };
}
export function compose(a, b) {
  return { R: mul(a.R, b.R), t: add(a.t, apply(a.R, b.t)) };
}
export function transform(pose, v) {
  return add(pose.t, apply(pose.R, v));
}

// The paper's angles from controller angles q (degrees): theta_i = signs_i * q_i - offsets_i.
export function paperAngles(kin, qDeg) {
  const offsets = kin.offsets_deg || [0, 0, 0, 0, 0, 0];
  const signs = kin.signs || [1, 1, 1, 1, 1, 1];
  return qDeg.map((q, i) => (signs[i] * q - offsets[i]) * kDeg);
}

// The joint points of the arm in its base frame: base, shoulder, elbow, forearm start, wrist
// centre, flange; and the flange's frame.
export function linkPoints(kin, qDeg) {
  const t = paperAngles(kin, qDeg);
  const r1 = rz(t[0]);
  const phi = t[1] + t[2];
  const shoulder = apply(r1, [kin.a1, kin.b, kin.c1]);
  const elbow = apply(r1, [kin.a1 + kin.c2 * Math.sin(t[1]), kin.b, kin.c1 + kin.c2 * Math.cos(t[1])]);
  const forearm = add(elbow, apply(r1, [kin.a2 * Math.cos(phi), 0, -kin.a2 * Math.sin(phi)]));
  const wrist = add(forearm, apply(r1, [kin.c3 * Math.sin(phi), 0, kin.c3 * Math.cos(phi)]));
  const r0e = mul(mul(mul(mul(r1, ry(phi)), rz(t[3])), ry(t[4])), rz(t[5]));
  const z = [r0e[0][2], r0e[1][2], r0e[2][2]];
  const flange = add(wrist, z.map((v) => v * kin.c4));
  return { points: [[0, 0, 0], shoulder, elbow, forearm, wrist, flange], flange: { R: r0e, t: flange } };
}

// Everything of a cell document the picture needs, in world: the arm's joint points, the tool
// (suction cup face) frame.
export function armInWorld(cell, qDeg) {
  const base = poseOf(cell.base);
  const { points, flange } = linkPoints(cell.kinematics, qDeg);
  const tool = compose(compose(base, flange), poseOf(cell.tool));
  return { points: [...points.map((p) => transform(base, p)), tool.t], tool };
}

// Joint angles at time `t` from samples [{t, q_deg}] sorted by t: linear between samples (they
// come at the controller rate), the ends held.
export function sampleAt(samples, t) {
  if (samples.length === 0) return null;
  if (t <= samples[0].t) return samples[0].q_deg;
  const last = samples[samples.length - 1];
  if (t >= last.t) return last.q_deg;
  let lo = 0, hi = samples.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (samples[mid].t <= t) lo = mid; else hi = mid;
  }
  const a = samples[lo], b = samples[hi];
  const f = (t - a.t) / (b.t - a.t || 1);
  return a.q_deg.map((v, i) => v + f * (b.q_deg[i] - v));
}

// An execution's timeline from its trajectory events (GET /v1/executions/{id}/trajectory
// ?samples=true, in seq order): the arm's samples, each segment's span (stage, carried step),
// and when each (bin, step) was placed: at the end of the last motion before its `placed`
// event (a box placed by hand has no motion of its own). A `restart` event supersedes what came
// before it.
export function buildTimeline(events) {
  const tl = { samples: [], segments: [], placed: [], duration: 0, done: false };
  let bin = 0;
  for (const e of events) {
    if (e.type === 'restart') {
      tl.samples = []; tl.segments = []; tl.placed = []; tl.duration = 0; bin = 0;
    } else if (e.type === 'bin') {
      bin = e.bin;
    } else if (e.type === 'segment' && e.segment) {
      const s = e.segment;
      const end = s.start_time + s.duration;
      for (const sample of s.samples || []) tl.samples.push(sample);
      tl.segments.push({ bin: e.bin ?? bin, step: e.step, stage: s.stage, carrying: !!s.carrying, start: s.start_time, end });
      tl.duration = Math.max(tl.duration, end);
    } else if (e.type === 'placed') {
      tl.placed.push({ bin: e.bin ?? bin, step: e.step, t: tl.duration });
    } else if (e.type === 'done') {
      tl.done = true;
    }
  }
  return tl;
}

// At time t: the bin being packed, how many of its steps are placed, and the step carried.
export function timelineAt(tl, t) {
  let bin = tl.placed.length ? tl.placed[0].bin : 0;
  let placed = 0;
  for (const p of tl.placed) {
    if (p.t > t) break;
    if (p.bin !== bin) { bin = p.bin; placed = 0; }
    placed += 1;
  }
  const seg = tl.segments.find((s) => s.start <= t && t < s.end);
  if (seg && seg.bin !== bin && seg.step === 0) { bin = seg.bin; placed = 0; }
  return { bin, placed, carrying: seg && seg.carrying ? seg.step : null, stage: seg ? seg.stage : null };
}
