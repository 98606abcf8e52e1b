// ?execution=ID: an execute job's robot trajectory played over its plan. The arm is drawn from
// the cell's OPW kinematics (arm.js) as cylinders between its joints; the bin's boxes appear as
// they are placed; the box being carried hangs under the tool. The slider is time.
import {
  BoxGeometry, CylinderGeometry, GridHelper, Matrix4, Mesh, MeshLambertMaterial, Quaternion, SphereGeometry, Vector3,
} from 'three';
import { armInWorld, buildTimeline, poseOf, sampleAt, timelineAt } from './arm.js';
import { orderedPlacements } from './plan.js';

const kMetresPerUnit = { mm: 0.001, cm: 0.01, m: 1, in: 0.0254 };

// The cell document an execution ran on: a stored cell's (GET /v1/cells/{id}) or a reference
// cell's (served beside the page). An inline cell is not kept where the page can read it.
async function cellOf(api, name) {
  if (/^(kr120r2500pro|kr150r3100-2)$/.test(name)) return api(`cell-${name}.json`);
  if (!name) throw new Error('the execution ran on an inline cell document, which the API does not show: no arm to draw');
  return (await api(`../v1/cells/${encodeURIComponent(name)}`)).cell;
}

// Reads the NDJSON stream to its end (the server ends it when the execution ends), calling
// onEvents with each batch of parsed lines.
async function readTrajectory(path, headers, onEvents) {
  const res = await fetch(path, { headers });
  if (!res.ok) throw new Error(`${res.status} ${res.statusText} (trajectory)`);
  const reader = res.body.getReader();
  const decoder = new TextDecoder();
  let buf = '';
  for (;;) {
    const { value, done } = await reader.read();
    if (value) buf += decoder.decode(value, { stream: true });
    const lines = buf.split('\n');
    buf = done ? '' : lines.pop();
    const events = lines.filter((l) => l.trim()).map((l) => JSON.parse(l));
    if (events.length) onEvents(events);
    if (done) return;
  }
}

function limb(material) {
  const m = new Mesh(new CylinderGeometry(1, 1, 1, 12), material);
  m.matrixAutoUpdate = false;
  return m;
}

// Puts a unit cylinder (y axis) between a and b, `radius` thick.
function stretch(mesh, a, b, radius) {
  const from = new Vector3(...a), to = new Vector3(...b);
  const dir = to.clone().sub(from);
  const length = dir.length();
  const q = new Quaternion().setFromUnitVectors(new Vector3(0, 1, 0), length > 0 ? dir.normalize() : new Vector3(0, 1, 0));
  mesh.matrix.compose(from.add(to).multiplyScalar(0.5), q, new Vector3(radius, Math.max(length, 1e-6), radius));
  mesh.visible = length > 1e-6;
}

export async function startExecution(view) {
  const { api, state } = view;
  state.mode = 'execution';
  state.loading = true;
  const exec = await api(`../v1/executions/${encodeURIComponent(view.executionId)}`);
  const cell = await cellOf(api, exec.cell);
  const result = await view.loadPlan(exec.plan_job);
  const scale = kMetresPerUnit[result.units] ?? 0.001;

  // The plan's bin frame in the world: the cell's bin pose, plan units to metres.
  const bin = poseOf(cell.bin);
  const R = bin.R;
  view.binGroup.matrixAutoUpdate = false;
  view.binGroup.matrix.set(
    R[0][0] * scale, R[0][1] * scale, R[0][2] * scale, bin.t[0],
    R[1][0] * scale, R[1][1] * scale, R[1][2] * scale, bin.t[1],
    R[2][0] * scale, R[2][1] * scale, R[2][2] * scale, bin.t[2],
    0, 0, 0, 1);
  view.binGroup.updateMatrixWorld(true);

  view.showPlan(exec.plan_job, result, { keepCamera: true });
  // Robot and bin in view; a 0.5 m floor grid under them.
  view.aim(new Vector3(bin.t[0] / 2, bin.t[1] / 2, 0.6), Math.max(1, 0.6 * Math.hypot(...bin.t) + 0.5));
  const grid = new GridHelper(8, 16, 0xb0b4ba, 0xd4d7dc);
  grid.rotation.x = Math.PI / 2;  // GridHelper lies in x-z; the cell's floor is x-y
  view.scene.add(grid);

  const armMaterial = new MeshLambertMaterial({ color: 0xf08c00 });
  const jointMaterial = new MeshLambertMaterial({ color: 0x444444 });
  const limbs = Array.from({ length: 6 }, () => limb(armMaterial));
  const joints = Array.from({ length: 7 }, () => {
    const m = new Mesh(new SphereGeometry(1, 12, 8), jointMaterial);
    m.scale.setScalar(0.06);
    return m;
  });
  const carried = new Mesh(new BoxGeometry(1, 1, 1), new MeshLambertMaterial({ color: 0x2a6fdb }));
  carried.matrixAutoUpdate = false;
  view.scene.add(...limbs, ...joints, carried);

  const events = [];
  let tl = buildTimeline(events);
  let time = 0;  // seconds

  function pose(t) {
    const q = sampleAt(tl.samples, t) || cell.home_deg;
    if (!q) return;
    const { points, tool } = armInWorld(cell, q);
    const radii = [0.12, 0.1, 0.08, 0.07, 0.05, 0.03];
    for (let i = 0; i < 6; i += 1) stretch(limbs[i], points[i], points[i + 1], radii[i]);
    points.forEach((p, i) => joints[i].position.set(...p));
    const at = timelineAt(tl, t);
    if (at.bin !== state.bin) view.showBin(at.bin, { keepCamera: true });
    view.setStep(at.placed);
    carried.visible = at.carrying !== null;
    if (carried.visible) {
      const box = orderedPlacements(result.bins[at.bin])[at.carrying];
      const [w, d, h] = box ? box.size.map((v) => v * scale) : [0.1, 0.1, 0.1];
      // The cup's z points down into the box: the box's centre is h/2 along it.
      const z = [tool.R[0][2], tool.R[1][2], tool.R[2][2]];
      const c = tool.t.map((v, i) => v + z[i] * (h / 2));
      const m = new Matrix4().set(
        tool.R[0][0], tool.R[0][1], tool.R[0][2], c[0],
        tool.R[1][0], tool.R[1][1], tool.R[1][2], c[1],
        tool.R[2][0], tool.R[2][1], tool.R[2][2], c[2],
        0, 0, 0, 1);
      carried.matrix.copy(m.multiply(new Matrix4().makeScale(w, d, h)));
    }
    state.time = t;
    state.q = q;
    state.tool = tool.t;
    state.carrying = at.carrying;
    view.requestRender();
  }

  const player = {
    max: () => Math.round(tl.duration * 1000),
    value: () => Math.round(time * 1000),
    seek(ms) {
      time = Math.max(0, Math.min(tl.duration, ms / 1000));
      pose(time);
      view.syncSlider();
    },
    nudge(dir) {  // to the next (previous) placement
      const times = tl.placed.map((p) => p.t);
      const next = dir > 0 ? times.find((t) => t > time + 1e-9) : times.filter((t) => t < time - 1e-9).pop();
      this.seek(1000 * (next ?? (dir > 0 ? tl.duration : 0)));
    },
    advance(ms) { this.seek(1000 * time + ms); },
    label: () => `${time.toFixed(2)} s / ${tl.duration.toFixed(2)} s`,
  };
  view.setPlayer(player);
  pose(0);

  const headers = { Accept: 'application/x-ndjson' };
  if (view.key) headers.Authorization = `Bearer ${view.key}`;
  let rebuilt = performance.now();
  view.message(`reading the trajectory of execution ${view.executionId}…`);
  await readTrajectory(`../v1/executions/${encodeURIComponent(view.executionId)}/trajectory?samples=true`, headers, (batch) => {
    events.push(...batch);
    // A live execution streams for minutes: show what has come, at most once a second.
    if (performance.now() - rebuilt > 1000) {
      rebuilt = performance.now();
      tl = buildTimeline(events);
      view.syncSlider();
    }
  });
  tl = buildTimeline(events);
  state.duration = tl.duration;
  state.placedTimes = tl.placed.map((p) => p.t);
  view.message(tl.done ? '' : 'the trajectory stream ended before the execution did');
  state.loading = false;
  player.seek(player.max());
}
