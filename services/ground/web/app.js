// swap ground station page: a three.js view of the map, meshes, paths and robot, and panels with
// the mission state. Data from /api/state, /api/map, /api/meshes, refetched when /api/events
// (Server-Sent Events) says a part changed. What has been drawn is written to #status (data-*).
import * as THREE from 'three';
import { OrbitControls } from '/static/vendor/OrbitControls.js';

const $ = (id) => document.getElementById(id);
const status = $('status');
const mark = (key, value) => status.setAttribute('data-' + key, String(value));
const COLOUR_MAX_DISTANCE_M = 7.0;  // as swapctl export colours the PLY faces

// ---- 3D view ---------------------------------------------------------------------------------
let renderer = null, scene, camera, controls;
const layers = { voxels: null, meshes: new Map(), flown: null, planned: null, robot: null };
let framed = false;
try {
  renderer = new THREE.WebGLRenderer({ canvas: $('scene'), antialias: true, preserveDrawingBuffer: true });
  mark('webgl', 1);
} catch (e) {
  mark('webgl', 0);
  mark('error', 'WebGL: ' + e.message);
}
scene = new THREE.Scene();
scene.background = new THREE.Color(0x15181d);
camera = new THREE.PerspectiveCamera(55, 1, 0.1, 500);
camera.up.set(0, 0, 1);  // swap's world frame: z up
camera.position.set(-14, -14, 12);
scene.add(new THREE.AmbientLight(0xffffff, 1.2));
const sun = new THREE.DirectionalLight(0xffffff, 1.5);
sun.position.set(5, -8, 20);
scene.add(sun);
const grid = new THREE.GridHelper(40, 40, 0x444444, 0x2a2a2a);
grid.rotation.x = Math.PI / 2;
scene.add(grid);
if (renderer) {
  controls = new OrbitControls(camera, renderer.domElement);
  controls.addEventListener('change', render);
}

function resize() {
  const c = $('view');
  camera.aspect = c.clientWidth / Math.max(1, c.clientHeight);
  camera.updateProjectionMatrix();
  if (renderer) renderer.setSize(c.clientWidth, c.clientHeight, false);
  render();
}
// One draw per frame however many parts changed in it (software WebGL takes a second a draw).
let renderQueued = false;
function render() {
  if (!renderer || renderQueued) return;
  renderQueued = true;
  requestAnimationFrame(() => { renderQueued = false; renderer.render(scene, camera); });
}
window.addEventListener('resize', resize);

function frame(min, max) {
  if (framed) return;
  framed = true;
  const c = new THREE.Vector3().addVectors(min, max).multiplyScalar(0.5);
  const size = new THREE.Vector3().subVectors(max, min).length();
  camera.position.set(c.x - 0.55 * size, c.y - 0.75 * size, c.z + 0.6 * size);
  if (controls) { controls.target.copy(c); controls.update(); } else camera.lookAt(c);
}

function dispose(obj) {
  if (!obj) return;
  scene.remove(obj);
  obj.geometry?.dispose();
  obj.material?.dispose();
}

// Jet colour map, blue (near) to red (far); grey when never inspected (as ply_io.cpp).
function distanceColour(d) {
  if (d < 0) return [0.5, 0.5, 0.5];
  const t = Math.min(1, d / COLOUR_MAX_DISTANCE_M);
  const c = (x) => Math.max(0, Math.min(1, 1.5 - Math.abs(4 * t - x)));
  return [c(3), c(2), c(1)];
}

function drawMap(map) {
  dispose(layers.voxels);
  layers.voxels = null;
  const v = map.voxels_cm || [];
  const n = v.length / 3;
  if (n > 0) {
    const s = map.resolution * 0.95;
    const mesh = new THREE.InstancedMesh(new THREE.BoxGeometry(s, s, s),
      new THREE.MeshLambertMaterial({ color: 0x5a6a80, transparent: true, opacity: 0.16, depthWrite: false }), n);
    const m = new THREE.Matrix4();
    for (let i = 0; i < n; i++) mesh.setMatrixAt(i, m.makeTranslation(v[3 * i] / 100, v[3 * i + 1] / 100, v[3 * i + 2] / 100));
    mesh.instanceMatrix.needsUpdate = true;
    scene.add(mesh);
    layers.voxels = mesh;
  }
  if (map.bounds) frame(new THREE.Vector3(...map.bounds[0]), new THREE.Vector3(...map.bounds[1]));
  mark('voxels', map.count || 0);
  render();
}

function drawMeshes(doc) {
  for (const obj of layers.meshes.values()) dispose(obj);
  layers.meshes.clear();
  let faces = 0;
  for (const m of doc.meshes) {
    const nf = m.faces.length / 3;
    if (nf === 0) continue;
    // Unindexed: one colour per face.
    const pos = new Float32Array(nf * 9), col = new Float32Array(nf * 9);
    for (let f = 0; f < nf; f++) {
      const rgb = m.inspected[f] ? distanceColour(m.best_distance_cm[f] / 100) : [0.5, 0.5, 0.5];
      for (let k = 0; k < 3; k++) {
        const vi = m.faces[3 * f + k];
        for (let a = 0; a < 3; a++) {
          pos[9 * f + 3 * k + a] = m.vertices_mm[3 * vi + a] / 1000;
          col[9 * f + 3 * k + a] = rgb[a];
        }
      }
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(pos, 3));
    g.setAttribute('color', new THREE.BufferAttribute(col, 3));
    g.computeVertexNormals();
    const obj = new THREE.Mesh(g, new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide }));
    obj.renderOrder = 1;  // after the translucent voxels around it
    scene.add(obj);
    layers.meshes.set(m.id, obj);
    faces += nf;
  }
  mark('meshes-drawn', layers.meshes.size);
  mark('mesh-faces', faces);
  render();
}

function line(old, points, colour) {
  dispose(old);
  if (!points || points.length < 2) return null;
  const g = new THREE.BufferGeometry().setFromPoints(points.map((p) => new THREE.Vector3(p[0], p[1], p[2])));
  const l = new THREE.Line(g, new THREE.LineBasicMaterial({ color: colour }));
  scene.add(l);
  return l;
}

function drawRobot(robot) {
  if (!robot) return;
  if (!layers.robot) {
    // A 0.38 m body with an arrow for the heading.
    const body = new THREE.Group();
    body.add(new THREE.Mesh(new THREE.BoxGeometry(0.38, 0.38, 0.12), new THREE.MeshLambertMaterial({ color: 0xffa000 })));
    const nose = new THREE.Mesh(new THREE.ConeGeometry(0.1, 0.3, 12), new THREE.MeshLambertMaterial({ color: 0xff3000 }));
    nose.rotation.z = -Math.PI / 2;
    nose.position.x = 0.3;
    body.add(nose);
    scene.add(body);
    layers.robot = body;
  }
  const [w, x, y, z] = robot.orientation;
  layers.robot.position.set(...robot.position);
  layers.robot.quaternion.set(x, y, z, w);
  mark('robot-drawn', 1);
}

// ---- panels ----------------------------------------------------------------------------------
const pct = (v) => (100 * v).toFixed(1) + ' %';
const secs = (v) => v.toFixed(0) + ' s';
function row(cells, cls) {
  const tr = document.createElement('tr');
  for (const c of cells) { const td = document.createElement('td'); td.textContent = c; tr.appendChild(td); }
  if (cls) tr.className = cls;
  return tr;
}

const PLOT_COLOURS = ['#ffffff', '#4fa3ff', '#ffb347', '#7ddc7d', '#e377c2', '#bcbd22'];
function drawPlot(series, tmax) {
  const svg = $('plot'), W = 300, H = 130, L = 26, B = 16;
  const parts = [`<line x1="${L}" y1="${H - B}" x2="${W}" y2="${H - B}" stroke="#556"/>`,
                 `<line x1="${L}" y1="2" x2="${L}" y2="${H - B}" stroke="#556"/>`,
                 `<text x="2" y="10">100%</text><text x="8" y="${H - B}">0</text>`,
                 `<text x="${W - 40}" y="${H - 3}">${tmax.toFixed(0)} s</text>`];
  const legend = [];
  const ids = new Set([...Object.keys(series.truth || {}), ...Object.keys(series.mesh || {})]);
  [...ids].sort((a, b) => a - b).forEach((id, i) => {
    const colour = PLOT_COLOURS[i % PLOT_COLOURS.length];
    for (const [kind, dash] of [['truth', ''], ['mesh', '4 3']]) {
      const pts = (series[kind] || {})[id];
      if (!pts || pts.length === 0) continue;
      const p = pts.map(([t, v]) => `${(L + (W - L) * t / Math.max(1, tmax)).toFixed(1)},${(H - B - (H - B - 2) * v).toFixed(1)}`);
      parts.push(`<polyline fill="none" stroke="${colour}" stroke-width="1.5" stroke-dasharray="${dash}" points="${p.join(' ')}"/>`);
    }
    legend.push(`<span style="color:${colour}">&#9632; ${id === '0' ? 'all' : 'semantic ' + id}</span>`);
  });
  svg.innerHTML = parts.join('');
  $('plot-legend').innerHTML = legend.join(' ') + ' &mdash; solid: ground truth, dashed: mesh';
}

let sceneState = -1;  // the state version whose paths and robot are in the scene
function drawState(s) {
  mark('source', s.source);
  $('source').textContent = s.source === 'replay' ? 'replay: ' + s.source_detail : 'live';
  const m = s.mission;
  if (m) {
    $('mode').textContent = m.mode.replace('_', ' ');
    $('active').textContent = m.active_semantic ? String(m.active_semantic) : 'none';
    $('time').textContent = m.time_budget_s > 0 ? `${secs(m.mission_time_s)} / ${secs(m.time_budget_s)}` : secs(m.mission_time_s);
    $('behaviour-left').textContent = secs(m.behaviour_time_left_s);
    $('coverage').textContent = pct(m.semantic_coverage);
    $('explored').textContent = m.explored_volume_m3.toFixed(0) + ' m³';
    $('flown').textContent = m.distance_flown_m.toFixed(0) + ' m';
    $('budget-bar').style.width = Math.min(100, 100 * m.mission_time_s / Math.max(1, m.time_budget_s)) + '%';
    $('detail').textContent = m.end_reason ? 'ends: ' + m.end_reason : m.detail;
    mark('mode', m.mode);
    mark('coverage', m.semantic_coverage.toFixed(4));
    mark('active-semantic', m.active_semantic);
    const sem = $('semantics');
    sem.replaceChildren(row(['id', 'phase', 'mesh', 'truth', 'holes', 'sweeps', 'unreachable']));
    for (const x of m.semantics) {
      const t = s.truth && s.truth.semantics[x.id];
      sem.appendChild(row([x.id, x.phase.replace('_', ' '), pct(x.coverage),
        t && t.total_m2 > 0 ? pct(t.seen_m2 / t.total_m2) : '-', x.holes, x.sweeps, x.unreachable_faces ? x.unreachable_faces + ' faces' : '-']));
    }
    drawPlot(s.coverage_series, Math.max(1, ...allTimes(s.coverage_series), m.mission_time_s));
  }
  if (s.truth) $('truth').textContent = pct(s.truth.coverage);
  const svc = $('services');
  svc.replaceChildren();
  for (const x of s.services) {
    const lag = x.lag_samples > 0 ? `lag ${(1e3 * x.sensor_lag_mean_s).toFixed(0)} ms` : '';
    svc.appendChild(row([x.service, x.alive ? x.state : 'LOST', x.status.slice(0, 28), lag], x.alive ? 'alive' : 'lost'));
  }
  mark('services', s.services.filter((x) => x.alive).length);
  // The panels every time (a service ages into LOST with no new message); the scene only when
  // the state changed, since a polled state that did not change would draw the same picture.
  if (s.versions.state !== sceneState) {
    sceneState = s.versions.state;
    layers.flown = line(layers.flown, s.flown_path, 0xffffff);
    layers.planned = line(layers.planned, s.planned_path && s.planned_path.points, 0xff40ff);
    mark('flown-points', s.flown_path.length);
    mark('planned-points', s.planned_path ? s.planned_path.points.length : 0);
    drawRobot(s.robot);
    render();
  }
  mark('ready', 1);
}
function allTimes(series) {
  const out = [];
  for (const kind of Object.values(series)) for (const pts of Object.values(kind)) if (pts.length) out.push(pts[pts.length - 1][0]);
  return out;
}

// ---- data flow -------------------------------------------------------------------------------
const drawers = { state: drawState, map: drawMap, meshes: drawMeshes };
const drawn = { state: -1, map: -1, meshes: -1 };
const busy = {};
async function refresh(part, version) {
  if (busy[part]) { busy[part] = 'again'; return; }
  busy[part] = true;
  try {
    const r = await fetch('/api/' + part);
    if (!r.ok) throw new Error(`/api/${part}: HTTP ${r.status}`);
    drawers[part](await r.json());
    drawn[part] = version;
  } catch (e) {
    mark('error', e.message);
  } finally {
    const again = busy[part] === 'again';
    busy[part] = false;
    if (again) refresh(part, version);
  }
}
function onVersions(v) {
  for (const part of Object.keys(drawers)) if (v[part] !== drawn[part]) refresh(part, v[part]);
}
resize();
onVersions({ state: 0, map: 0, meshes: 0 });
// ?poll=MS polls /api/state every MS instead of holding the event stream open: for headless
// Chromium's --virtual-time-budget (an open stream stops virtual time) and proxies that buffer
// streams. The state carries the versions, so the other parts are still fetched only on change.
const pollMs = Number(new URLSearchParams(location.search).get('poll')) || 0;
function poll(ms) {
  setInterval(async () => {
    try { const r = await fetch('/api/state'); if (r.ok) { const s = await r.json(); drawState(s); drawn.state = s.versions.state; onVersions(s.versions); } } catch (e) { mark('error', e.message); }
  }, ms);
}
mark('updates', pollMs > 0 ? 'poll' : 'events');
if (pollMs > 0) {
  poll(pollMs);
} else {
  const events = new EventSource('/api/events');
  events.addEventListener('change', (e) => onVersions(JSON.parse(e.data)));
  let polling = false;
  events.onerror = () => { if (!polling) { polling = true; poll(3000); } };
}

// ---- commands --------------------------------------------------------------------------------
let pending = null;
for (const c of ['start', 'pause', 'resume', 'abort', 'home']) {
  const b = document.createElement('button');
  b.textContent = c;
  b.onclick = () => { pending = c; $('confirm-text').textContent = `Send "${c}" to the mission? `; $('confirm').hidden = false; };
  $('commands').appendChild(b);
}
$('confirm-no').onclick = () => { pending = null; $('confirm').hidden = true; };
$('confirm-yes').onclick = async () => {
  const c = pending;
  $('confirm').hidden = true;
  pending = null;
  if (!c) return;
  try {
    // The server's token for this page (a command without it is refused: another site's page cannot read it).
    const token = document.querySelector('meta[name="swap-csrf"]')?.content ?? '';
    const r = await fetch('/api/command', { method: 'POST', headers: { 'Content-Type': 'application/json', 'X-Swap-CSRF': token }, body: JSON.stringify({ command: c }) });
    const j = await r.json();
    $('command-result').textContent = !r.ok ? `${c}: not sent: ${j.error}` : j.accepted ? `${c}: accepted (as ${j.issuer})` : `${c}: rejected: ${j.reason} (as ${j.issuer})`;
  } catch (e) {
    $('command-result').textContent = `${c}: ${e.message}`;
  }
};
