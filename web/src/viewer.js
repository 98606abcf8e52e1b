// The viewer page (index.html): a plan's bins in 3D, one tab each, played back in `sequence`
// order. One InstancedMesh for the boxes and one LineSegments for their outlines per bin, so a
// 10^4-box bin is two draw calls; the picture is drawn on demand (no render loop while idle).
// ?execution=ID plays an execute job's robot trajectory over its plan (execution.js).
// window.viewerState mirrors what is drawn, for tests/web/viewer_test.mjs.
import {
  AmbientLight, BoxGeometry, BufferGeometry, Color, DirectionalLight, Float32BufferAttribute, Group,
  InstancedMesh, LineBasicMaterial, LineSegments, Matrix4, MeshLambertMaterial, PerspectiveCamera,
  Quaternion, Raycaster, Scene, SRGBColorSpace, Vector2, Vector3, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { startExecution } from './execution.js';
import {
  kGoodComMarginMm, orderedPlacements, parseLocation, placementColour, placementLabel,
  skuColours, stepsPerTick,
} from './plan.js';

const $ = (id) => document.getElementById(id);
const state = {
  ready: false,     // the first bin is drawn (an execution: with its whole trajectory)
  loading: false,   // an execution's trajectory is still being read
  mode: 'plan',     // or 'execution'
  error: null,      // what went wrong, as shown on the page
  job: '',
  bins: 0,
  bin: 0,           // the tab shown
  total: 0,         // placements in that bin
  step: 0,          // placements shown (the first `step` in sequence order)
  drawn: 0,         // instances in the last frame drawn
  colour: 'sku',
  playing: false,
  frames: 0,        // frames drawn so far
  pending: false,   // a frame is requested and not drawn yet
  hovered: null,    // index (sequence order) of the box under the pointer, or null
  // Mean ms between n frames each drawn anew, turning the view (the browser's frame rate caps it).
  measureFrames: (n) => new Promise((resolve) => {
    const from = camera.position.clone();
    let first = null;
    let k = 0;
    const frame = (t) => {
      if (first === null) first = t;
      camera.position.sub(controls.target).applyAxisAngle(camera.up, 0.01).add(controls.target);
      camera.lookAt(controls.target);
      renderer.render(scene, camera);
      if (++k < n) return requestAnimationFrame(frame);
      camera.position.copy(from);
      camera.lookAt(controls.target);
      requestRender();
      resolve((t - first) / (n - 1));
    };
    requestAnimationFrame(frame);
  }),
  // Page coordinates of box i's centre in the current view (for tests to hover a box).
  screenOf: (i) => {
    const p = shown.placements[i];
    const v = new Vector3(p.position[0] + p.size[0] / 2, p.position[1] + p.size[1] / 2,
                          p.position[2] + p.size[2] / 2).applyMatrix4(binGroup.matrixWorld).project(camera);
    const r = renderer.domElement.getBoundingClientRect();
    return { x: r.left + ((v.x + 1) / 2) * r.width, y: r.top + ((1 - v.y) / 2) * r.height };
  },
};
window.viewerState = state;

const where = parseLocation(location.search, location.hash);

async function api(path) {
  const headers = { Accept: 'application/json' };
  if (where.key) headers.Authorization = `Bearer ${where.key}`;
  const res = await fetch(path, { headers });
  if (!res.ok) {
    let detail = res.statusText;
    try { detail = (await res.json()).detail || detail; } catch { /* not problem+json */ }
    throw new Error(`${res.status} ${detail}`);
  }
  return res.json();
}

function fail(message) {
  state.error = String(message);
  const m = $('message');
  m.textContent = state.error;
  m.className = 'error';
}

// --- the scene -----------------------------------------------------------------------------

const stage = $('stage');
const renderer = new WebGLRenderer({ antialias: true });
renderer.setPixelRatio(1);  // the same pixels on every screen: the test compares screenshots
renderer.setClearColor(0xf4f5f7);
stage.prepend(renderer.domElement);
const scene = new Scene();
const camera = new PerspectiveCamera(40, 1, 1, 1e7);
camera.up.set(0, 0, 1);  // plans are z-up
const controls = new OrbitControls(camera, renderer.domElement);
scene.add(new AmbientLight(0xffffff, 1.1));
const sun = new DirectionalLight(0xffffff, 1.8);
sun.position.set(0.4, -0.7, 1);
scene.add(sun);

const unitBox = new BoxGeometry(1, 1, 1);
const boxMaterial = new MeshLambertMaterial({ color: 0xffffff });
const edgeMaterial = new LineBasicMaterial({ color: 0x333333, transparent: true, opacity: 0.55 });
const binMaterial = new LineBasicMaterial({ color: 0x1a1a1a });
// A cube's 12 edges as 24 corner indices (corner bit 0: x, 1: y, 2: z).
const kEdges = [0, 1, 2, 3, 4, 5, 6, 7, 0, 2, 1, 3, 4, 6, 5, 7, 0, 4, 1, 5, 2, 6, 3, 7];

// The plan's boxes, in plan units; an execution places this group in the cell's world (metres).
const binGroup = new Group();
scene.add(binGroup);

let plan = null;
let colours = new Map();  // sku -> [r, g, b], for the whole plan
let shown = null;  // {placements, mesh, edges, frame}

function edgesOf(boxes) {
  const pos = new Float32Array(boxes.length * kEdges.length * 3);
  let o = 0;
  for (const { position: p, size: s } of boxes) {
    for (const c of kEdges) {
      pos[o++] = p[0] + (c & 1 ? s[0] : 0);
      pos[o++] = p[1] + (c & 2 ? s[1] : 0);
      pos[o++] = p[2] + (c & 4 ? s[2] : 0);
    }
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new Float32BufferAttribute(pos, 3));
  return g;
}

// Puts the camera at `centre` (Vector3) seen from in front, to the left and above, a sphere of
// `radius` in view.
function aim(centre, radius) {
  camera.position.copy(centre).add(new Vector3(-0.55, -1.0, 0.75).normalize().multiplyScalar(radius * 3.1));
  camera.near = radius / 100;
  camera.far = radius * 20;
  camera.updateProjectionMatrix();
  controls.target.copy(centre);
  controls.update();
}

function showBin(k, { keepCamera = false } = {}) {
  if (shown) {
    for (const o of [shown.mesh, shown.edges, shown.frame]) {
      binGroup.remove(o);
      if (o.geometry !== unitBox) o.geometry.dispose();
      if (o.dispose) o.dispose();
    }
  }
  const bin = plan.bins[k];
  const placements = orderedPlacements(bin);
  const mesh = new InstancedMesh(unitBox, boxMaterial, Math.max(1, placements.length));
  const m = new Matrix4();
  const q = new Quaternion();
  placements.forEach((p, i) => {
    const [x, y, z] = p.position;
    const [w, d, h] = p.size;
    m.compose(new Vector3(x + w / 2, y + d / 2, z + h / 2), q, new Vector3(w, d, h));
    mesh.setMatrixAt(i, m);
  });
  mesh.computeBoundingBox();
  mesh.computeBoundingSphere();
  const edges = new LineSegments(edgesOf(placements), edgeMaterial);
  const frame = new LineSegments(edgesOf([{ position: [0, 0, 0], size: bin.size }]), binMaterial);
  binGroup.add(mesh, edges, frame);
  shown = { placements, mesh, edges, frame };
  // A fixed camera per bin, the whole bin in view.
  const [W, D, H] = bin.size;
  if (!keepCamera) aim(new Vector3(W / 2, D / 2, H / 2), Math.hypot(W, D, H) / 2);

  state.bin = k;
  state.total = placements.length;
  for (const b of $('tabs').children) b.setAttribute('aria-selected', String(Number(b.dataset.bin) === k));
  paint();
  setStep(placements.length);
}

function paint() {
  const c = new Color();
  shown.placements.forEach((p, i) => {
    const [r, g, b] = placementColour(p, state.colour, colours);
    shown.mesh.setColorAt(i, c.setRGB(r, g, b, SRGBColorSpace));
  });
  if (shown.mesh.instanceColor) shown.mesh.instanceColor.needsUpdate = true;
  legend();
  requestRender();
}

function legend() {
  const el = $('legend');
  el.replaceChildren();
  const row = (rgb, text) => {
    const div = document.createElement('div');
    const sw = document.createElement('span');
    sw.style.cssText = 'display:inline-block;width:10px;height:10px;margin-right:6px;border:1px solid #666';
    sw.style.background = `rgb(${rgb.map((v) => Math.round(v * 255)).join(',')})`;
    div.append(sw, text);
    el.append(div);
  };
  if (state.colour === 'sku') {
    const skus = [...new Set(shown.placements.map((p) => p.sku))].sort();
    skus.slice(0, 12).forEach((s) => row(colours.get(s), s));
    if (skus.length > 12) el.append(`… ${skus.length - 12} more SKUs`);
  } else {
    const [lo, hi] = state.colour === 'support' ? ['0', '1'] : ['0 mm', `≥ ${kGoodComMarginMm} mm`];
    row(placementColour({ support: 0, com_margin: 0 }, state.colour, colours), `${state.colour} ${lo}`);
    row(placementColour({ support: 1, com_margin: kGoodComMarginMm }, state.colour, colours), `${state.colour} ${hi}`);
  }
}

// Shows the first n boxes of the bin shown.
function setStep(n) {
  if (!shown) return;
  state.step = Math.max(0, Math.min(state.total, Math.round(n)));
  shown.mesh.count = state.step;
  shown.edges.geometry.setDrawRange(0, state.step * kEdges.length);
  syncSlider();
  requestRender();
}

// What the slider, the play button and the keys move: a plan's steps, or (execution.js) an
// execution's time. {max(), value(), seek(v), nudge(+1 | -1), advance(ms), label()}
const planPlayer = {
  acc: 0,
  max: () => state.total,
  value: () => state.step,
  seek: (v) => setStep(v),
  nudge: (dir) => setStep(state.step + dir),
  advance(ms) {
    this.acc += ms;
    if (this.acc < 1000 / 30) return;
    this.acc = 0;
    setStep(state.step + stepsPerTick(state.total));
  },
  label: () => `${state.step} / ${state.total}`,
};
let player = planPlayer;

function syncSlider() {
  const slider = $('step');
  slider.max = String(player.max());
  slider.value = String(player.value());
  $('stepLabel').textContent = player.label();
}

let renderPending = false;
function requestRender() {
  if (renderPending) return;
  renderPending = true;
  state.pending = true;
  requestAnimationFrame(() => {
    renderPending = false;
    state.pending = false;
    const w = stage.clientWidth;
    const h = stage.clientHeight;
    if (renderer.domElement.width !== w || renderer.domElement.height !== h) {
      renderer.setSize(w, h);
      camera.aspect = w / Math.max(1, h);
      camera.updateProjectionMatrix();
    }
    renderer.render(scene, camera);
    state.drawn = shown ? shown.mesh.count : 0;
    state.frames += 1;
    if (shown && !state.error && !state.loading) state.ready = true;
  });
}
controls.addEventListener('change', requestRender);
new ResizeObserver(requestRender).observe(stage);

// --- hover label ---------------------------------------------------------------------------

const raycaster = new Raycaster();
const pointer = new Vector2();
let pick = null;
renderer.domElement.addEventListener('pointermove', (e) => {
  pick = { x: e.offsetX, y: e.offsetY };
  requestAnimationFrame(hover);
});
renderer.domElement.addEventListener('pointerleave', () => {
  pick = null;
  state.hovered = null;
  $('tip').style.display = 'none';
});

function hover() {
  const tip = $('tip');
  if (!pick || !shown) return;
  pointer.set((pick.x / stage.clientWidth) * 2 - 1, -(pick.y / stage.clientHeight) * 2 + 1);
  raycaster.setFromCamera(pointer, camera);
  const hit = raycaster.intersectObject(shown.mesh, false).find((h) => h.instanceId < state.step);
  state.hovered = hit ? hit.instanceId : null;
  if (!hit) { tip.style.display = 'none'; return; }
  tip.textContent = placementLabel(shown.placements[hit.instanceId], plan.units || '');
  tip.style.left = `${pick.x + 14}px`;
  tip.style.top = `${pick.y + 14}px`;
  tip.style.display = 'block';
}

// --- playback ------------------------------------------------------------------------------

let lastFrame = null;
function setPlaying(on) {
  state.playing = on;
  $('play').innerHTML = on ? '&#10074;&#10074;' : '&#9654;';
  if (on) {
    if (player.value() >= player.max()) player.seek(0);
    lastFrame = null;
    requestAnimationFrame(tick);
  }
}
function tick(t) {
  if (!state.playing) return;
  if (lastFrame !== null) player.advance(t - lastFrame);
  lastFrame = t;
  if (player.value() >= player.max()) return setPlaying(false);
  requestAnimationFrame(tick);
}

$('play').addEventListener('click', () => setPlaying(!state.playing));
$('step').addEventListener('input', (e) => { setPlaying(false); player.seek(Number(e.target.value)); });
$('colour').addEventListener('change', (e) => { state.colour = e.target.value; paint(); });
document.addEventListener('keydown', (e) => {
  const onSlider = e.target === $('step');
  if (e.key === ' ' && !(e.target instanceof HTMLButtonElement) && !(e.target instanceof HTMLSelectElement)) {
    e.preventDefault();
    setPlaying(!state.playing);
  } else if ((e.key === 'ArrowLeft' || e.key === 'ArrowRight') && !onSlider) {
    e.preventDefault();
    setPlaying(false);
    player.nudge(e.key === 'ArrowRight' ? 1 : -1);
  }
});

// --- loading -------------------------------------------------------------------------------

function showPlan(id, result, { keepCamera = false } = {}) {
  plan = result;
  colours = skuColours(plan.bins.flatMap((b) => (b.placements || []).map((p) => p.sku)));
  state.job = id;
  state.bins = plan.bins.length;
  const unpacked = Array.isArray(plan.unpacked) ? plan.unpacked.length : 0;
  $('title').textContent = `Job ${id}: ${plan.planner || ''}, ${plan.bins.length} bin(s)` +
    (unpacked ? `, ${unpacked} unpacked` : '');
  const tabs = $('tabs');
  tabs.replaceChildren();
  plan.bins.forEach((bin, k) => {
    const b = document.createElement('button');
    b.type = 'button';
    b.role = 'tab';
    b.dataset.bin = String(k);
    b.textContent = `Bin ${k} (${(bin.placements || []).length})`;
    b.addEventListener('click', () => { setPlaying(false); showBin(k, { keepCamera: state.mode === 'execution' }); });
    tabs.append(b);
  });
  if (plan.bins.length === 0) return fail('the plan has no bins');
  showBin(0, { keepCamera });
}

// A pack job's plan, once it is finished (a queued or running job is asked again each second).
async function loadPlan(id) {
  for (;;) {
    const doc = await api(`../v1/jobs/${encodeURIComponent(id)}`);
    if (doc.kind === 'execute') throw new Error(`${id} is an execution: open /viewer/?execution=${id}`);
    if (doc.status === 'succeeded') {
      if (!Array.isArray(doc.result?.bins)) throw new Error(`job ${id} has no plan with bins`);
      return doc.result;
    }
    if (doc.status === 'failed' || doc.status === 'canceled') {
      throw new Error(`job ${id} ${doc.status}${doc.error ? ': ' + doc.error : ''}`);
    }
    $('message').textContent = `job ${id} is ${doc.status} (${doc.progress?.placed ?? 0} / ${doc.progress?.total ?? '?'} placed)…`;
    await new Promise((r) => setTimeout(r, 1000));
  }
}

async function main() {
  if (where.execution) {
    await startExecution({
      api, executionId: where.execution, key: where.key, loadPlan, showPlan, showBin, setStep, aim, syncSlider,
      requestRender, scene, binGroup, state, fail, message: (text) => { $('message').textContent = text; },
      setPlayer: (p) => { player = p; syncSlider(); },
    });
    return;
  }
  if (!where.job) return fail('no job: open /viewer/?job=ID (add #key=API_KEY when the server needs keys)');
  const result = await loadPlan(where.job);
  $('message').textContent = '';
  showPlan(where.job, result);
}

main().catch((e) => fail(e.message || e));
