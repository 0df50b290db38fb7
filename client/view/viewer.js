// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// headeye view's page: fetches a script's frames from the tool that serves
// it (POST /api/script, the column-major float64 format of view_command.h)
// and plays them on a three.js head with two eyes, irises and upper lids,
// with the curves beside it. The rig is headeye's export rig
// (docs/export.md): the head pivots at the neck, Y up, facing +Z, + yaw
// about +Y to the character's left; each rotation is D(yaw, pitch) =
// R_Y(yaw) R_X(-pitch); the eyes sit at (+-0.032, 0.075, 0.085) m and turn
// relative to the head; the upper lids pivot at the eye centres, turning
// down about +X by eyelid_closure x 60 deg (and up by upper_lid_deg).
//
// window.headeye is the page's test surface: load(scriptJson), frames,
// seek(t), pose([t]).

import * as THREE from './three.module.js';

const DEG = Math.PI / 180;
const LID_CLOSED_DEG = 60;
const EYE_X = 0.032, EYE_Y = 0.075, EYE_Z = 0.085;
const EYE_RADIUS = 0.0125;

const $ = (id) => document.getElementById(id);

// ---- The frames' wire format --------------------------------------------

function decodeFrames(buffer) {
  const bytes = new Uint8Array(buffer);
  const magic = String.fromCharCode(...bytes.subarray(0, 4));
  if (magic !== 'HEF1') throw new Error('the tool sent frames in an unknown format');
  const view = new DataView(buffer);
  const headerLength = view.getUint32(4, true);
  const header = JSON.parse(new TextDecoder().decode(bytes.subarray(8, 8 + headerLength)));
  const columns = {};
  let offset = 8 + headerLength;
  for (const name of header.fields) {
    columns[name] = new Float64Array(buffer, offset, header.count);
    offset += 8 * header.count;
  }
  return { ...header, columns };
}

// The frames as objects keyed by HeadEyeFrame's field names (the phases by
// name, as the jsonl format writes them); built on first use.
function frameObjects(clip) {
  if (clip.objects) return clip.objects;
  const out = new Array(clip.count);
  for (let i = 0; i < clip.count; ++i) {
    const f = {};
    for (const name of clip.fields) f[name] = clip.columns[name][i];
    f.eye_phase = clip.eye_phases[f.eye_phase];
    f.head_phase = clip.head_phases[f.head_phase];
    out[i] = f;
  }
  clip.objects = out;
  return out;
}

// ---- The 3-D head ----------------------------------------------------------

const canvas = $('stage');
const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(canvas.width, canvas.height, false);
const scene = new THREE.Scene();
scene.background = new THREE.Color(0xdfe3e8);
const camera = new THREE.PerspectiveCamera(36, canvas.width / canvas.height, 0.01, 10);
// Where the camera stands: a three-quarter view from the character's left,
// the face, or from above (targets in front and converging eyes).
const cameras = {
  'three-quarter': [[0.22, 0.18, 0.78], [0, 0.05, 0.1]],
  front: [[0, 0.09, 0.95], [0, 0.06, 0]],
  above: [[0.0, 1.0, -0.05], [0, 0.05, 0.25]],
};
function placeCamera(name) {
  const [position, target] = cameras[name] || cameras['three-quarter'];
  camera.position.set(...position);
  camera.lookAt(...target);
}
placeCamera('three-quarter');
scene.add(new THREE.HemisphereLight(0xffffff, 0x667080, 1.6));
const sun = new THREE.DirectionalLight(0xffffff, 1.8);
sun.position.set(0.5, 1, 1.2);
scene.add(sun);

const skin = new THREE.MeshLambertMaterial({ color: 0xd9a98a });
const lidSkin = new THREE.MeshLambertMaterial({ color: 0xc98f72, side: THREE.DoubleSide });

// The body does not turn: shoulders and neck base show the body frame.
const shoulders = new THREE.Mesh(new THREE.BoxGeometry(0.34, 0.08, 0.16), new THREE.MeshLambertMaterial({ color: 0x4a5a70 }));
shoulders.position.set(0, -0.13, -0.01);
scene.add(shoulders);
const neck = new THREE.Mesh(new THREE.CylinderGeometry(0.04, 0.045, 0.1, 24), skin);
neck.position.set(0, -0.06, -0.01);
scene.add(neck);

const head = new THREE.Group();
head.rotation.order = 'YXZ';
scene.add(head);
const skull = new THREE.Mesh(new THREE.SphereGeometry(1, 48, 32), skin);
skull.scale.set(0.085, 0.11, 0.09);
skull.position.set(0, 0.07, -0.005);
head.add(skull);
const nose = new THREE.Mesh(new THREE.ConeGeometry(0.011, 0.03, 16), skin);
nose.rotation.x = Math.PI / 2;
nose.position.set(0, 0.045, 0.092);
head.add(nose);
const mouth = new THREE.Mesh(new THREE.BoxGeometry(0.03, 0.004, 0.004), new THREE.MeshLambertMaterial({ color: 0x8a4a45 }));
mouth.position.set(0, 0.012, 0.081);
head.add(mouth);

for (const side of [1, -1]) {
  const ear = new THREE.Mesh(new THREE.SphereGeometry(1, 24, 16), skin);
  ear.scale.set(0.012, 0.028, 0.018);
  ear.position.set(side * 0.084, 0.06, -0.01);
  head.add(ear);
}

function makeEye(x, irisColor) {
  const eye = new THREE.Group();
  eye.rotation.order = 'YXZ';
  eye.position.set(x, EYE_Y, EYE_Z);
  eye.add(new THREE.Mesh(new THREE.SphereGeometry(EYE_RADIUS, 32, 24),
    new THREE.MeshLambertMaterial({ color: 0xf7f7f2 })));
  // Iris and pupil: caps of slightly larger spheres around +Z.
  const cap = (radius, angle, color) => {
    const m = new THREE.Mesh(new THREE.SphereGeometry(radius, 32, 8, 0, 2 * Math.PI, 0, angle),
      new THREE.MeshLambertMaterial({ color }));
    m.rotation.x = Math.PI / 2;
    return m;
  };
  eye.add(cap(EYE_RADIUS * 1.01, 0.5, irisColor));
  eye.add(cap(EYE_RADIUS * 1.02, 0.2, 0x111111));
  // The gaze ray, to see where each eye points (and the eyes converge).
  const ray = new THREE.Line(
    new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(0, 0, EYE_RADIUS), new THREE.Vector3(0, 0, 0.3)]),
    new THREE.LineBasicMaterial({ color: irisColor, transparent: true, opacity: 0.6 }));
  eye.add(ray);
  head.add(eye);
  // The upper lid: a shell over the eyeball's top, on two joints so the
  // blink and the gaze-following rotation read back separately.
  const follow = new THREE.Group();
  follow.position.copy(eye.position);
  const blink = new THREE.Group();
  follow.add(blink);
  const shell = new THREE.Mesh(new THREE.SphereGeometry(EYE_RADIUS * 1.08, 32, 12, 0, 2 * Math.PI, 0, 60 * DEG), lidSkin);
  blink.add(shell);
  head.add(follow);
  return { eye, follow, blink, ray };
}
// The character's left eye is on +X.
const leftEye = makeEye(EYE_X, 0x3b6ea8);
const rightEye = makeEye(-EYE_X, 0x3b8a58);

// The current target: a marker in the body frame seen from the eye
// midpoint (where the head has carried it), at its distance (or on a 0.2 m
// sphere for one at infinity, to stay in view).
const marker = new THREE.Mesh(new THREE.SphereGeometry(0.008, 16, 12), new THREE.MeshLambertMaterial({ color: 0xd03030 }));
scene.add(marker);
const eyeMid = new THREE.Vector3(0, EYE_Y, EYE_Z);

function direction(yawDeg, pitchDeg) {
  const y = yawDeg * DEG, p = pitchDeg * DEG;
  return new THREE.Vector3(Math.sin(y) * Math.cos(p), Math.sin(p), Math.cos(y) * Math.cos(p));
}

// ---- The curves --------------------------------------------------------------

const curves = $('curves');
const panels = [
  { title: 'yaw (deg, + left)', series: [['head_yaw_deg', '#2a62c9'], ['eye_yaw_deg', '#d0711c'], ['gaze_yaw_deg', '#222'], ['target_yaw_deg', '#d03030', [4, 3]]] },
  { title: 'pitch (deg, + up)', series: [['head_pitch_deg', '#2a62c9'], ['eye_pitch_deg', '#d0711c'], ['gaze_pitch_deg', '#222'], ['target_pitch_deg', '#d03030', [4, 3]]] },
  { title: 'lids (closure 0-1, upper lid deg / 60)', series: [['eyelid_closure', '#7a3fa0'], ['upper_lid_deg', '#2a9d8f', null, 1 / LID_CLOSED_DEG]], range: [-0.5, 1.05] },
];
let curveBackground = null;
const PLOT_LEFT = 44, PLOT_RIGHT = 10;

function plotX(t, width) {
  const t0 = clip.columns.time_s[0], t1 = clip.columns.time_s[clip.count - 1];
  return PLOT_LEFT + (width - PLOT_LEFT - PLOT_RIGHT) * (t1 > t0 ? (t - t0) / (t1 - t0) : 0);
}

function drawCurves() {
  const width = curves.clientWidth || 600, height = curves.clientHeight || 420;
  curves.width = width;
  curves.height = height;
  // Drawn once a clip into an offscreen canvas; each shown frame copies it
  // and adds the time mark (a copy, not a pixel readback).
  const background = document.createElement('canvas');
  background.width = width;
  background.height = height;
  const g = background.getContext('2d');
  g.fillStyle = '#fff';
  g.fillRect(0, 0, width, height);
  const plotWidth = width - PLOT_LEFT - PLOT_RIGHT;
  const panelHeight = height / panels.length;
  const n = clip.count;
  for (let p = 0; p < panels.length; ++p) {
    const panel = panels[p];
    const top = p * panelHeight + 16, bottom = (p + 1) * panelHeight - 14;
    let [lo, hi] = panel.range || [Infinity, -Infinity];
    if (!panel.range) {
      for (const [name] of panel.series) {
        const c = clip.columns[name];
        for (let i = 0; i < n; ++i) { if (c[i] < lo) lo = c[i]; if (c[i] > hi) hi = c[i]; }
      }
      if (hi - lo < 2) { const m = (hi + lo) / 2; lo = m - 1; hi = m + 1; }
      const pad = (hi - lo) * 0.08; lo -= pad; hi += pad;
    }
    const y = (v) => bottom - (bottom - top) * (v - lo) / (hi - lo);
    g.strokeStyle = '#ddd';
    g.strokeRect(PLOT_LEFT, top, plotWidth, bottom - top);
    g.fillStyle = '#444';
    g.font = '11px system-ui, sans-serif';
    g.fillText(panel.title, PLOT_LEFT + 4, top - 4);
    g.fillText(hi.toFixed(1), 2, top + 9);
    g.fillText(lo.toFixed(1), 2, bottom);
    if (lo < 0 && hi > 0) { g.strokeStyle = '#eee'; g.beginPath(); g.moveTo(PLOT_LEFT, y(0)); g.lineTo(PLOT_LEFT + plotWidth, y(0)); g.stroke(); }
    for (const [name, color, dash, scale = 1] of panel.series) {
      const c = clip.columns[name];
      g.strokeStyle = color;
      g.setLineDash(dash || []);
      g.lineWidth = 1.3;
      g.beginPath();
      // Long clips: each pixel column draws the min and max of its frames.
      const perPixel = n / plotWidth;
      if (perPixel <= 2) {
        for (let i = 0; i < n; ++i) {
          const px = PLOT_LEFT + (n > 1 ? plotWidth * i / (n - 1) : 0);
          if (i === 0) g.moveTo(px, y(c[i] * scale)); else g.lineTo(px, y(c[i] * scale));
        }
      } else {
        for (let x = 0; x < plotWidth; ++x) {
          const a = Math.floor(x * perPixel), b = Math.min(n, Math.floor((x + 1) * perPixel) + 1);
          let mn = Infinity, mx = -Infinity;
          for (let i = a; i < b; ++i) { const v = c[i] * scale; if (v < mn) mn = v; if (v > mx) mx = v; }
          if (x === 0) g.moveTo(PLOT_LEFT + x, y(mn)); else g.lineTo(PLOT_LEFT + x, y(mn));
          g.lineTo(PLOT_LEFT + x, y(mx));
        }
      }
      g.stroke();
    }
    g.setLineDash([]);
    let lx = PLOT_LEFT + plotWidth - 4;
    for (const [name, color] of [...panel.series].reverse()) {
      const label = name.replace(/_deg$/, '');
      lx -= g.measureText(label).width + 12;
      g.fillStyle = color;
      g.fillText(label, lx, top - 4);
    }
  }
  g.fillStyle = '#444';
  const t0 = clip.columns.time_s[0], t1 = clip.columns.time_s[n - 1];
  g.fillText(`${t0.toFixed(2)} s`, PLOT_LEFT, height - 2);
  g.fillText(`${t1.toFixed(2)} s`, PLOT_LEFT + plotWidth - 40, height - 2);
  curveBackground = background;
}

function drawTimeMark(t) {
  if (!curveBackground) return;
  const g = curves.getContext('2d');
  g.drawImage(curveBackground, 0, 0);
  const x = plotX(t, curves.width);
  g.strokeStyle = '#d03030';
  g.lineWidth = 1;
  g.beginPath();
  g.moveTo(x + 0.5, 0);
  g.lineTo(x + 0.5, curves.height);
  g.stroke();
}

// ---- Playback -----------------------------------------------------------------

let clip = null;
let time = 0;
let playing = false;
let lastTick = 0;

function frameIndexAt(t) {
  const t0 = clip.columns.time_s[0];
  const i = Math.round((t - t0) * clip.fps);
  return Math.min(clip.count - 1, Math.max(0, i));
}

// Shows the frame nearest to t (frames are steps: no interpolation, so the
// pose shown is exactly a frame's).
function show(t) {
  if (!clip) return;
  const t0 = clip.columns.time_s[0], t1 = clip.columns.time_s[clip.count - 1];
  time = Math.min(t1, Math.max(t0, t));
  const i = frameIndexAt(time);
  const c = clip.columns;
  head.rotation.set(-c.head_pitch_deg[i] * DEG, c.head_yaw_deg[i] * DEG, 0);
  leftEye.eye.rotation.set(-c.left_eye_pitch_deg[i] * DEG, c.left_eye_yaw_deg[i] * DEG, 0);
  rightEye.eye.rotation.set(-c.right_eye_pitch_deg[i] * DEG, c.right_eye_yaw_deg[i] * DEG, 0);
  for (const e of [leftEye, rightEye]) {
    e.follow.rotation.x = -c.upper_lid_deg[i] * DEG;
    e.blink.rotation.x = c.eyelid_closure[i] * LID_CLOSED_DEG * DEG;
    e.ray.visible = $('rays').checked;
  }
  const hasTarget = c.target_yaw_deg[i] !== 0 || c.target_pitch_deg[i] !== 0 || c.fixation_distance_m[i] > 0;
  marker.visible = hasTarget;
  const distance = c.fixation_distance_m[i] > 0 ? c.fixation_distance_m[i] : 0.2;
  // From where the eye midpoint is now: the head has turned it.
  head.updateMatrixWorld();
  marker.position.copy(head.localToWorld(eyeMid.clone()))
    .addScaledVector(direction(c.target_yaw_deg[i], c.target_pitch_deg[i]), distance);
  renderer.render(scene, camera);
  $('time').textContent = `${time.toFixed(3)} s  frame ${c.index[i]}`;
  $('scrub').value = String(i);
  drawTimeMark(time);
}

function tick(now) {
  if (!playing) return;
  const dt = (now - lastTick) / 1000;
  lastTick = now;
  const t0 = clip.columns.time_s[0], t1 = clip.columns.time_s[clip.count - 1];
  let t = time + dt * Number($('speed').value);
  if (t > t1) {
    if ($('loop').checked && t1 > t0) {
      t = t0 + ((t - t0) % (t1 - t0));
    } else {
      t = t1;
      setPlaying(false);
    }
  }
  show(t);
  if (playing) requestAnimationFrame(tick);
}

function setPlaying(on) {
  playing = on && clip !== null;
  $('play').textContent = playing ? 'pause' : 'play';
  if (playing) {
    lastTick = performance.now();
    requestAnimationFrame(tick);
  }
}

$('play').addEventListener('click', () => {
  if (!playing && clip && time >= clip.columns.time_s[clip.count - 1]) time = clip.columns.time_s[0];
  setPlaying(!playing);
});
$('scrub').addEventListener('input', () => {
  if (!clip) return;
  setPlaying(false);
  show(clip.columns.time_s[Number($('scrub').value)]);
});
$('rays').addEventListener('change', () => show(time));
$('camera').addEventListener('change', () => {
  placeCamera($('camera').value);
  show(time);
});

// ---- Loading scripts ------------------------------------------------------

function showError(error) {
  const box = $('error');
  box.textContent = '';
  if (!error) return;
  if (error.field) {
    box.append('field ');
    const span = document.createElement('span');
    span.className = 'field';
    span.textContent = error.field;
    box.append(span, ': ');
  }
  box.append(error.message);
}

async function load(script) {
  const text = typeof script === 'string' ? script : JSON.stringify(script, null, 2);
  $('editor').value = text;
  // The example menu names the script only when it is that example.
  const example = examples.find((e) => e.text === text);
  $('examples').value = example ? example.name : '';
  const params = new URLSearchParams();
  if ($('mode').value) params.set('mode', $('mode').value);
  if ($('model').value) params.set('model', $('model').value);
  const started = performance.now();
  const response = await fetch(`/api/script?${params}`, { method: 'POST', body: text, headers: { 'Content-Type': 'application/json' } });
  if (!response.ok) {
    let body;
    try { body = await response.json(); } catch { body = { error: `HTTP ${response.status}`, field: '' }; }
    const error = { message: body.error, field: body.field };
    showError(error);
    $('status').textContent = '';
    throw new Error(body.field && !body.error.includes(body.field) ? `${body.field}: ${body.error}` : body.error);
  }
  const decoded = decodeFrames(await response.arrayBuffer());
  showError(null);
  setPlaying(false);
  clip = decoded;
  // The scrub bar steps through the frames.
  $('scrub').max = String(clip.count - 1);
  drawCurves();
  show(clip.columns.time_s[0]);
  const ms = performance.now() - started;
  $('status').textContent = `${clip.count} frames at ${clip.fps} fps, ${(clip.count / clip.fps).toFixed(2)} s; loaded in ${ms.toFixed(0)} ms`;
  return { count: clip.count, fps: clip.fps, ms };
}

$('load').addEventListener('click', () => load($('editor').value).catch(() => {}));
$('mode').addEventListener('change', () => load($('editor').value).catch(() => {}));
$('model').addEventListener('change', () => load($('editor').value).catch(() => {}));

let examples = [];
$('examples').addEventListener('change', () => {
  const example = examples.find((e) => e.name === $('examples').value);
  if (example) load(example.text).catch(() => {});
});

// The rotation an object shows, read back: its forward axis (0, 0, 1)
// turned by its quaternion, as D(yaw, pitch)'s angles.
function angles(object) {
  const f = new THREE.Vector3(0, 0, 1).applyQuaternion(object.quaternion);
  return { yaw: Math.atan2(f.x, f.z) / DEG, pitch: Math.asin(Math.max(-1, Math.min(1, f.y))) / DEG };
}

async function start() {
  const [models, list] = await Promise.all([
    fetch('/api/models').then(async (r) => {
      const body = await r.json();
      if (!r.ok) throw new Error(body.error);
      return body;
    }),
    fetch('/api/examples').then((r) => r.json()),
  ]);
  $('backend').textContent = models.local ? 'in process (--local)' : 'headeye-server';
  for (const m of models.models) {
    const option = document.createElement('option');
    option.value = models.local ? '' : m.name;
    option.textContent = m.name;
    option.title = m.description + (m.sha256 ? ` (${m.sha256})` : '');
    $('model').append(option);
  }
  examples = list;
  const own = document.createElement('option');
  own.value = '';
  own.textContent = '(your script)';
  $('examples').append(own);
  for (const e of examples) {
    const option = document.createElement('option');
    option.value = option.textContent = e.name;
    $('examples').append(option);
  }
  if (examples.length > 0) await load(examples[0].text);
}

window.headeye = {
  load,
  get frames() { return clip ? frameObjects(clip) : []; },
  seek(t) { setPlaying(false); show(t); },
  play() { setPlaying(true); },
  // The rotations now applied to the 3-D objects, in degrees (the eyes
  // relative to the head), and the blink closure shown (0-1); with t, after
  // seek(t).
  pose(t) {
    if (t !== undefined) this.seek(t);
    return {
      head: angles(head),
      leftEye: angles(leftEye.eye),
      rightEye: angles(rightEye.eye),
      lid: leftEye.blink.rotation.x / (LID_CLOSED_DEG * DEG),
      upperLid: -leftEye.follow.rotation.x / DEG,
      time,
    };
  },
  // The 3-D view's pixels (RGBA, rows top down) and where each eye's
  // centre is on them, for the screenshot test.
  snapshot() {
    renderer.render(scene, camera);
    const c = document.createElement('canvas');
    c.width = canvas.width;
    c.height = canvas.height;
    const g = c.getContext('2d');
    g.drawImage(canvas, 0, 0);
    const eyes = {};
    for (const [name, e] of [['leftEye', leftEye], ['rightEye', rightEye]]) {
      const p = e.eye.getWorldPosition(new THREE.Vector3()).project(camera);
      eyes[name] = { x: (p.x + 1) / 2 * c.width, y: (1 - p.y) / 2 * c.height };
    }
    return { width: c.width, height: c.height, pixels: Array.from(g.getImageData(0, 0, c.width, c.height).data), eyes };
  },
  ready: null,
};
window.headeye.ready = start().catch((e) => {
  showError({ message: String(e.message || e), field: '' });
  throw e;
});
