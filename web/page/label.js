// The page of `foothold label` (docs/LABEL.md): draws one group of four candidate footholds in
// 3D as in Figs. 8-9 of the paper and sends the expert's order to the server.
//
// World frame W of the map: x, y horizontal, z up, metres. The scene is drawn in W shifted by
// the body centre (and the patch's lowest elevation), so that the numbers stay small.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const COLORS = { green: 0x2ca02c, red: 0xd62728, yellow: 0xe8b90c, purple: 0x8e44ad };
const STANCE_COLOR = 0x8a919c;
const VIEWS = ['leg', 'side', 'behind', 'top', 'overview'];

// Elevation colours, low to high: the upper three quarters of viridis (its darkest quarter
// would hide the shading of the floor). The page's elevation bar uses the same stops.
const PALETTE = [
  [0x3b, 0x52, 0x8b], [0x2c, 0x72, 0x8e], [0x21, 0x91, 0x8c], [0x28, 0xae, 0x80],
  [0x5e, 0xc9, 0x62], [0xad, 0xdc, 0x30], [0xfd, 0xe7, 0x25],
];

const state = {
  status: null,
  group: null,
  order: [],          // candidate indices picked so far, best first
  focus: null,        // candidate whose leg is drawn (last picked or hovered)
  view: 'leg',
  busy: false,
  origin: new THREE.Vector3(),
  renders: 0,
  legParts: 0,       // leg capsules drawn so far (the page test reads it)
};
// For the page test and the curious: read-only view of the page's state.
window.footholdLabel = state;

// ---------------------------------------------------------------------------------------------
// Scene.

const container = document.getElementById('view');
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  showMessage('WebGL is not available in this browser: ' + e.message, true);
  throw e;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(0xe9edf2);
container.appendChild(renderer.domElement);

const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(40, 1, 0.01, 50);
camera.up.set(0, 0, 1);  // z is up in the map frame (set before the controls read it)
const controls = new OrbitControls(camera, renderer.domElement);
controls.enableDamping = true;
controls.dampingFactor = 0.15;

scene.add(new THREE.HemisphereLight(0xffffff, 0x606870, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 2.2);
sun.position.set(-1.5, -2.0, 3.0);
scene.add(sun);

let groupObjects = new THREE.Group();
scene.add(groupObjects);
let legObjects = new THREE.Group();
scene.add(legObjects);
const pickables = [];  // invisible spheres around the candidates, for clicking

function resize() {
  const w = container.clientWidth, h = container.clientHeight;
  if (w === 0 || h === 0) return;
  renderer.setSize(w, h, false);
  renderer.domElement.style.width = w + 'px';
  renderer.domElement.style.height = h + 'px';
  camera.aspect = w / h;
  camera.updateProjectionMatrix();
}
new ResizeObserver(resize).observe(container);
resize();

function animate() {
  requestAnimationFrame(animate);
  controls.update();
  renderer.render(scene, camera);
  state.renders++;
}
animate();

// ---------------------------------------------------------------------------------------------
// Geometry helpers (world -> scene).

function local(x, y, z) {
  return new THREE.Vector3(x - state.origin.x, y - state.origin.y, z - state.origin.z);
}
function localPoint(p) {
  return local(p[0], p[1], p[2]);
}

function disposeGroup(g) {
  g.traverse((o) => {
    if (o.geometry) o.geometry.dispose();
    if (o.material) {
      for (const m of [].concat(o.material)) {
        if (m.map) m.map.dispose();
        m.dispose();
      }
    }
  });
}

function paletteColor(t, out) {
  const s = Math.min(Math.max(t, 0), 1) * (PALETTE.length - 1);
  const i = Math.min(Math.floor(s), PALETTE.length - 2);
  const f = s - i;
  const a = PALETTE[i], b = PALETTE[i + 1];
  out.setRGB((a[0] + f * (b[0] - a[0])) / 255, (a[1] + f * (b[1] - a[1])) / 255,
             (a[2] + f * (b[2] - a[2])) / 255, THREE.SRGBColorSpace);
  return out;
}

// The elevation patch as a lit mesh: one vertex per sample (cell centre), two triangles per
// square of four mapped samples; unmapped cells leave holes.
function terrainMesh(patch) {
  const { cols, rows, heights } = patch;
  const spacing = patch.spacing_m;
  const zMin = patch.z_min ?? 0, zMax = patch.z_max ?? 1;
  const span = Math.max(zMax - zMin, 1e-6);
  const positions = new Float32Array(cols * rows * 3);
  const colors = new Float32Array(cols * rows * 3);
  const c = new THREE.Color();
  for (let r = 0; r < rows; r++) {
    for (let q = 0; q < cols; q++) {
      const k = r * cols + q;
      const z = heights[k];
      const p = local(patch.origin[0] + q * spacing, patch.origin[1] + r * spacing, z ?? zMin);
      positions.set([p.x, p.y, p.z], 3 * k);
      paletteColor(z === null ? 0 : (z - zMin) / span, c);
      colors.set([c.r, c.g, c.b], 3 * k);
    }
  }
  const index = [];
  const ok = (k) => heights[k] !== null;
  for (let r = 0; r + 1 < rows; r++) {
    for (let q = 0; q + 1 < cols; q++) {
      const a = r * cols + q, b = a + 1, d = a + cols, e = d + 1;
      if (ok(a) && ok(b) && ok(d) && ok(e)) index.push(a, b, e, a, e, d);
    }
  }
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  geometry.setIndex(index);
  geometry.computeVertexNormals();
  const material = new THREE.MeshLambertMaterial({ vertexColors: true, side: THREE.DoubleSide });
  return new THREE.Mesh(geometry, material);
}

function sphere(radius, color, position, opacity = 1) {
  const m = new THREE.Mesh(
    new THREE.SphereGeometry(radius, 24, 16),
    new THREE.MeshLambertMaterial({ color, transparent: opacity < 1, opacity }));
  m.position.copy(position);
  return m;
}

function rod(a, b, radius, color, opacity = 1) {
  const dir = new THREE.Vector3().subVectors(b, a);
  const length = dir.length();
  const m = new THREE.Mesh(
    new THREE.CylinderGeometry(radius, radius, length, 12),
    new THREE.MeshLambertMaterial({ color, transparent: opacity < 1, opacity }));
  m.position.copy(a).addScaledVector(dir, 0.5);
  m.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), dir.normalize());
  return m;
}

function star(radius, color) {
  const shape = new THREE.Shape();
  for (let k = 0; k < 10; k++) {
    const r = k % 2 === 0 ? radius : radius * 0.42;
    const a = Math.PI / 2 + (k * Math.PI) / 5;
    if (k === 0) shape.moveTo(r * Math.cos(a), r * Math.sin(a));
    else shape.lineTo(r * Math.cos(a), r * Math.sin(a));
  }
  shape.closePath();
  return new THREE.Mesh(new THREE.ShapeGeometry(shape),
                        new THREE.MeshBasicMaterial({ color, side: THREE.DoubleSide }));
}

function textSprite(text, color) {
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = 64;
  const ctx = canvas.getContext('2d');
  ctx.fillStyle = '#' + color.toString(16).padStart(6, '0');
  ctx.beginPath();
  ctx.arc(32, 32, 28, 0, 2 * Math.PI);
  ctx.fill();
  ctx.lineWidth = 4;
  ctx.strokeStyle = 'white';
  ctx.stroke();
  ctx.fillStyle = color === COLORS.yellow ? '#3a2e00' : 'white';
  ctx.font = 'bold 36px sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillText(text, 32, 34);
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: texture, depthTest: false }));
  sprite.scale.set(0.05, 0.05, 1);
  sprite.renderOrder = 10;
  return sprite;
}

// One leg: the leg model's capsules at their true radii (docs/ROBOT.md, "The leg model") and the
// foot sphere, with the joints as small dark spheres; the joint points alone when the server
// sends no capsules. `leg` is a candidate or stance object of the group.
function legMesh(leg, color, opacity = 1) {
  const g = new THREE.Group();
  const s = leg.segments;
  if (leg.capsules && leg.capsules.length > 0) {
    for (const c of leg.capsules) {
      const a = localPoint(c.a), b = localPoint(c.b);
      if (a.distanceTo(b) > 1e-9) g.add(rod(a, b, c.radius, color, opacity));
      for (const p of [a, b]) g.add(sphere(c.radius, color, p, opacity));
      state.legParts++;
    }
    if (leg.foot_sphere) {
      g.add(sphere(leg.foot_sphere.radius, 0x30343b, localPoint(leg.foot_sphere.center), opacity));
    }
  } else {
    const hip = localPoint(s.hip), rodEnd = localPoint(s.rod_end);
    const knee = localPoint(s.knee), foot = localPoint(s.foot);
    g.add(rod(hip, rodEnd, 0.014, color, opacity));
    g.add(rod(rodEnd, knee, 0.012, color, opacity));
    g.add(rod(knee, foot, 0.009, color, opacity));
    state.legParts += 3;
  }
  for (const p of [s.hip, s.rod_end, s.knee]) g.add(sphere(0.012, 0x30343b, localPoint(p), opacity));
  return g;
}

// ---------------------------------------------------------------------------------------------
// One group.

function drawGroup(g) {
  scene.remove(groupObjects);
  disposeGroup(groupObjects);
  groupObjects = new THREE.Group();
  scene.add(groupObjects);
  pickables.length = 0;

  const patch = g.patch;
  state.origin.set(g.center[0], g.center[1], patch.z_min ?? 0);
  groupObjects.add(terrainMesh(patch));

  const heading = (g.heading_deg * Math.PI) / 180;
  const D = new THREE.Vector3(Math.cos(heading), Math.sin(heading), 0);
  const L = new THREE.Vector3(-Math.sin(heading), Math.cos(heading), 0);
  const body = local(g.center[0], g.center[1], g.body_z);

  // Trunk (2a x 2b) as an outline box at body height, the body centre as a blue star, the
  // walking direction as a black arrow.
  const a = g.trunk.half_length_m, b = g.trunk.half_width_m;
  const box = new THREE.LineSegments(
    new THREE.EdgesGeometry(new THREE.BoxGeometry(2 * a, 2 * b, 0.08)),
    new THREE.LineBasicMaterial({ color: 0x59606b }));
  box.position.copy(body);
  box.rotation.z = heading;
  groupObjects.add(box);
  const bodyStar = star(0.07, 0x1f4fe0);
  bodyStar.position.copy(body).add(new THREE.Vector3(0, 0, 0.045));
  bodyStar.rotation.z = heading - Math.PI / 2;
  groupObjects.add(bodyStar);
  groupObjects.add(new THREE.ArrowHelper(D, body.clone().add(new THREE.Vector3(0, 0, 0.05)),
                                         0.45, 0x111111, 0.09, 0.05));

  // The default foothold (black sphere) and its candidate region (dashed rectangle).
  const defaultZ = g.default_z ?? (g.body_z - 0.62);
  const pDefault = local(g.default[0], g.default[1], defaultZ);
  groupObjects.add(sphere(0.016, 0x111111, pDefault.clone().setZ(pDefault.z + 0.016)));
  const corners = g.rectangle.map((c) => local(c[0], c[1], defaultZ + 0.003));
  const outline = new THREE.LineLoop(new THREE.BufferGeometry().setFromPoints(corners),
                                     new THREE.LineDashedMaterial({ color: 0x333333, dashSize: 0.015, gapSize: 0.01 }));
  outline.computeLineDistances();
  groupObjects.add(outline);
  // A short black line through the default foothold along D, as the paper's figures show.
  groupObjects.add(new THREE.ArrowHelper(D, pDefault.clone().addScaledVector(D, -0.08).add(new THREE.Vector3(0, 0, 0.004)),
                                         0.3, 0x111111, 0.04, 0.02));

  // Stance legs at their default footholds.
  for (const s of g.stance) {
    if (s.segments) groupObjects.add(legMesh(s, STANCE_COLOR, 0.9));
    if (s.default_z !== null) groupObjects.add(sphere(0.012, 0x111111, local(s.default[0], s.default[1], s.default_z)));
  }

  // Candidates.
  for (const c of g.candidates) {
    // The sphere rests on the cell (its lowest point is the candidate), as the foot would.
    const p = localPoint(c.position).add(new THREE.Vector3(0, 0, 0.016));
    const color = COLORS[c.color];
    const m = sphere(0.016, color, p);
    groupObjects.add(m);
    const pick = new THREE.Mesh(new THREE.SphereGeometry(0.035, 12, 8),
                                new THREE.MeshBasicMaterial({ visible: false }));
    pick.position.copy(p);
    pick.userData.index = c.index;
    groupObjects.add(pick);
    pickables.push(pick);
  }
  state.frames = { D, L, body, pDefault };
  updateRankSprites();
  drawLegs();
}

let rankSprites = new THREE.Group();
function updateRankSprites() {
  groupObjects.remove(rankSprites);
  disposeGroup(rankSprites);
  rankSprites = new THREE.Group();
  const g = state.group;
  if (!g) return;
  state.order.forEach((index, rank) => {
    const c = g.candidates[index];
    const s = textSprite(String(rank + 1), COLORS[c.color]);
    s.position.copy(localPoint(c.position)).add(new THREE.Vector3(0, 0, 0.075));
    rankSprites.add(s);
  });
  groupObjects.add(rankSprites);
}

function drawLegs() {
  scene.remove(legObjects);
  disposeGroup(legObjects);
  legObjects = new THREE.Group();
  scene.add(legObjects);
  const g = state.group;
  if (!g) return;
  // The focused candidate's leg; all four (faint but the focused one) when asked or when no
  // candidate is focused yet.
  const all = document.getElementById('all-legs').checked || state.focus === null;
  for (const c of g.candidates) {
    const shown = all || c.index === state.focus;
    if (!shown || !c.segments) continue;
    legObjects.add(legMesh(c, COLORS[c.color], c.index === state.focus ? 1 : 0.45));
  }
}

// Camera presets around the swing leg's default foothold (Figs. 8-9: views that show front/back
// and left/right of the default foothold).
function setView(name) {
  const g = state.group;
  if (!g || !state.frames) return;
  state.view = name;
  const { D, L, body, pDefault } = state.frames;
  const outward = g.leg.startsWith('L') ? L.clone() : L.clone().negate();
  const up = new THREE.Vector3(0, 0, 1);
  let target = pDefault.clone(), eye;
  if (name === 'side') {
    target.addScaledVector(up, 0.15);
    eye = target.clone().addScaledVector(outward, 1.4).addScaledVector(up, 0.3);
  } else if (name === 'behind') {
    target.addScaledVector(up, 0.15);
    eye = target.clone().addScaledVector(D, -1.4).addScaledVector(up, 0.4);
  } else if (name === 'top') {
    eye = target.clone().addScaledVector(up, 1.2).addScaledVector(D, -0.001);
  } else if (name === 'overview') {
    target = body.clone().setZ(pDefault.z);
    eye = target.clone().addScaledVector(D, -1.5).addScaledVector(outward, 1.3).addScaledVector(up, 1.5);
  } else {
    // Three-quarter view from behind and outside the leg, high enough to see the hip.
    target.addScaledVector(up, 0.2);
    eye = target.clone().addScaledVector(D, -1.1).addScaledVector(outward, 1.25).addScaledVector(up, 0.85);
  }
  camera.position.copy(eye);
  controls.target.copy(target);
  controls.update();
  for (const b of document.querySelectorAll('.view-toolbar [data-view]')) {
    b.classList.toggle('active', b.dataset.view === name);
  }
}

// ---------------------------------------------------------------------------------------------
// Panel.

function fmt(v, scale = 100, digits = 1) {
  return v === null || v === undefined ? '--' : (v * scale).toFixed(digits);
}

function renderPanel() {
  const g = state.group, s = state.status;
  const target = s && s.target !== null ? ` / ${s.target}` : '';
  document.getElementById('counter').textContent = s ? `saved ${s.saved}${target}` : 'saved 0';
  if (s) {
    document.getElementById('session-info').innerHTML =
      `map ${escapeHtml(s.map)}<br>labels ${escapeHtml(s.labels)} (${s.existing} there before, ` +
      `${s.saved} added)<br>source ${escapeHtml(s.source)} &middot; seed ${s.seed} &middot; ` +
      `legs ${s.leg} &middot; pool ${s.pool} &middot; skipped ${s.skipped}<br>` +
      `candidate cells with an invalid feature, never offered: ${s.cells_invalid_skipped}`;
  }
  if (!g) return;
  document.getElementById('group-leg').textContent = g.leg;
  document.getElementById('group-id').textContent = `group ${g.group_id}`;
  document.getElementById('group-pose').textContent =
    `centre (${g.center[0].toFixed(3)}, ${g.center[1].toFixed(3)}) m, heading ${g.heading_deg.toFixed(1)}°`;

  const slots = document.querySelectorAll('#ranking .slot');
  slots.forEach((slot, rank) => {
    const index = state.order[rank];
    slot.className = 'slot';
    const chip = slot.querySelector('.chip');
    if (index === undefined) {
      chip.textContent = rank === 0 ? 'best' : rank === 3 ? 'worst' : '';
    } else {
      const color = g.candidates[index].color;
      slot.classList.add('filled', color);
      chip.textContent = color;
    }
  });
  for (const c of g.candidates) {
    const button = document.getElementById(`cand-${c.index}`);
    const rank = state.order.indexOf(c.index);
    button.disabled = rank >= 0 || state.busy;
    button.classList.toggle('focus', state.focus === c.index);
    let badge = button.querySelector('.badge');
    if (!badge) {
      badge = document.createElement('span');
      badge.className = 'badge';
      button.appendChild(badge);
    }
    badge.textContent = rank >= 0 ? `#${rank + 1}` : (c.reachable ? '' : 'unreachable');
  }
  document.getElementById('undo').disabled = state.order.length === 0 || state.busy;
  document.getElementById('skip').disabled = state.busy;
  document.getElementById('submit').disabled = state.order.length !== 4 || state.busy;
  document.getElementById('finish').disabled = state.busy;
  document.getElementById('train').disabled = state.busy;
  document.getElementById('train-row').hidden = !(state.status && state.status.weights_out);

  const body = document.querySelector('#candidate-table tbody');
  body.innerHTML = '';
  for (const c of g.candidates) {
    const tr = document.createElement('tr');
    tr.classList.toggle('focus', state.focus === c.index);
    tr.innerHTML =
      `<td><span class="dot ${c.color}"></span> ${c.index + 1}</td>` +
      `<td>${fmt(c.forward_m)}</td><td>${fmt(c.lateral_m)}</td><td>${fmt(c.rise_m)}</td>` +
      `<td>${c.features[5].toFixed(1)}</td>` +
      `<td class="${c.leg_features.stance_clearance < 0 ? 'bad' : ''}">${fmt(c.leg_features.stance_clearance)}</td>` +
      `<td class="${c.reachable ? '' : 'bad'}" title="${escapeHtml(c.ik)}">${c.reachable ? 'yes' : 'no'}</td>`;
    tr.addEventListener('mouseenter', () => setFocus(c.index));
    body.appendChild(tr);
  }

  const patch = g.patch;
  document.getElementById('z-min').textContent = patch.z_min === null ? '--' : patch.z_min.toFixed(3);
  document.getElementById('z-max').textContent = patch.z_max === null ? '--' : patch.z_max.toFixed(3);
}

function escapeHtml(text) {
  return String(text).replace(/[&<>"']/g, (ch) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[ch]));
}

let messageTimer = null;
function showMessage(text, isError = false, sticky = false) {
  const el = document.getElementById('message');
  el.textContent = text;
  el.classList.toggle('error', isError);
  el.classList.remove('hidden');
  clearTimeout(messageTimer);
  if (!sticky) messageTimer = setTimeout(() => el.classList.add('hidden'), isError ? 6000 : 2000);
}

function setFocus(index) {
  if (state.focus === index) return;
  state.focus = index;
  drawLegs();
  renderPanel();
}

// ---------------------------------------------------------------------------------------------
// Actions.

function pick(index) {
  const g = state.group;
  if (!g || state.busy || state.order.includes(index) || state.order.length >= 4) return;
  state.order.push(index);
  state.focus = index;
  updateRankSprites();
  drawLegs();
  renderPanel();
}

function undo() {
  if (state.busy || state.order.length === 0) return;
  state.order.pop();
  updateRankSprites();
  renderPanel();
}

// The session's token, which `foothold label` writes into index.html; the server refuses API
// requests without it (docs/LABEL.md, "Security").
const token = document.querySelector('meta[name="foothold-token"]')?.content ?? '';

async function post(path, body) {
  const res = await fetch(path, {
    method: 'POST',
    headers: { 'Content-Type': 'application/json', 'X-Foothold-Token': token },
    body: JSON.stringify(body),
  });
  let json = null;
  try {
    json = await res.json();
  } catch (e) {
    throw new Error(`the server answered ${res.status} without JSON`);
  }
  if (!res.ok) throw new Error(json && json.error ? json.error : `the server answered ${res.status}`);
  return json;
}

async function act(path, body, doneText) {
  if (state.busy) return;
  state.busy = true;
  renderPanel();
  try {
    const json = await post(path, body);
    applyState(json);
    const text = typeof doneText === 'function' ? doneText(json) : doneText;
    if (text && !json.status.done) showMessage(text, false, typeof doneText === 'function');
  } catch (e) {
    showMessage(e.message, true);
  } finally {
    state.busy = false;
    renderPanel();
  }
}

function submit() {
  const g = state.group;
  if (!g || state.order.length !== 4) return;
  act('/api/order', { group_id: g.group_id, order: state.order.slice() }, `Saved group ${g.group_id}.`);
}

function skip() {
  const g = state.group;
  if (!g) return;
  act('/api/skip', { group_id: g.group_id }, `Skipped group ${g.group_id}.`);
}

function finish() {
  act('/api/finish', {}, null);
}

// Learns the chosen model from the label file; the server writes it to --weights-out.
function train() {
  const model = document.getElementById('train-model').value;
  act('/api/train', { model }, (json) => {
    const t = json.trained;
    const cv = Object.entries(t.legs)
      .map(([leg, l]) => `${leg} ${(100 * l.cv_accuracy).toFixed(1)} %`).join(', ');
    return `Trained the ${t.model} cost on ${t.groups} groups and wrote ${t.weights}; ` +
           `cross-validated accuracy ${cv}.`;
  });
}

function applyState(json) {
  state.status = json.status;
  const previous = state.group;
  state.group = json.group;
  if (json.status.done || !json.group) {
    const s = json.status;
    document.getElementById('done-text').textContent =
      `${s.saved} new group${s.saved === 1 ? '' : 's'} saved to ${s.labels} ` +
      `(${s.existing + s.saved} in the file), ${s.skipped} skipped; ended by ${s.stop_reason}.`;
    document.getElementById('done-overlay').classList.remove('hidden');
    renderPanel();
    return;
  }
  if (!previous || previous.group_id !== json.group.group_id) {
    state.order = [];
    state.focus = null;
    drawGroup(json.group);
    setView(previous ? state.view : 'leg');
  }
  renderPanel();
}

async function load() {
  try {
    const res = await fetch('/api/group', { cache: 'no-store', headers: { 'X-Foothold-Token': token } });
    if (!res.ok) {
      const json = await res.json().catch(() => null);
      throw new Error(`GET /api/group answered ${res.status}` + (json && json.error ? `: ${json.error}` : ''));
    }
    applyState(await res.json());
    state.ready = true;
  } catch (e) {
    showMessage('Cannot reach the foothold label server: ' + e.message, true, true);
  }
}

// ---------------------------------------------------------------------------------------------
// Input.

for (const button of document.querySelectorAll('.cand')) {
  button.addEventListener('click', () => pick(Number(button.dataset.index)));
  button.addEventListener('mouseenter', () => setFocus(Number(button.dataset.index)));
}
document.getElementById('undo').addEventListener('click', undo);
document.getElementById('skip').addEventListener('click', skip);
document.getElementById('submit').addEventListener('click', submit);
document.getElementById('finish').addEventListener('click', finish);
document.getElementById('train').addEventListener('click', train);
document.getElementById('all-legs').addEventListener('change', drawLegs);
for (const b of document.querySelectorAll('.view-toolbar [data-view]')) {
  b.addEventListener('click', () => setView(b.dataset.view));
}

window.addEventListener('keydown', (e) => {
  if (e.target instanceof HTMLInputElement && e.target.type !== 'checkbox') return;
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  if (e.key >= '1' && e.key <= '4') {
    pick(Number(e.key) - 1);
  } else if (e.key === 'Backspace') {
    e.preventDefault();
    undo();
  } else if (e.key === 'Enter') {
    e.preventDefault();
    submit();
  } else if (e.key === 's' || e.key === 'S') {
    skip();
  } else if (e.key === 'v' || e.key === 'V') {
    setView(VIEWS[(VIEWS.indexOf(state.view) + 1) % VIEWS.length]);
  } else if (e.key === 'a' || e.key === 'A') {
    const box = document.getElementById('all-legs');
    box.checked = !box.checked;
    drawLegs();
  }
});

// A click (not a drag) on a candidate sphere picks it; hovering one shows its leg.
const raycaster = new THREE.Raycaster();
const pointer = new THREE.Vector2();
let downAt = null;
function hit(event) {
  const rect = renderer.domElement.getBoundingClientRect();
  pointer.set(((event.clientX - rect.left) / rect.width) * 2 - 1,
              -((event.clientY - rect.top) / rect.height) * 2 + 1);
  raycaster.setFromCamera(pointer, camera);
  const hits = raycaster.intersectObjects(pickables, false);
  return hits.length ? hits[0].object.userData.index : null;
}
renderer.domElement.addEventListener('pointerdown', (e) => { downAt = [e.clientX, e.clientY]; });
renderer.domElement.addEventListener('pointerup', (e) => {
  if (!downAt) return;
  const moved = Math.hypot(e.clientX - downAt[0], e.clientY - downAt[1]);
  downAt = null;
  if (moved > 5) return;
  const index = hit(e);
  if (index !== null) pick(index);
});
renderer.domElement.addEventListener('pointermove', (e) => {
  if (e.buttons) return;
  const index = hit(e);
  renderer.domElement.style.cursor = index === null ? '' : 'pointer';
  if (index !== null) setFocus(index);
});

load();
