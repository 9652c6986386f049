#pragma once
// The HTML viewer's page (html_viewer.hpp writes it around three.js and the DATA object): one
// WebGL canvas split into a viewport per run, one time slider for all of them.
// The scene, in world coordinates (z up; a planar robot at y = 0): the ground with the
// low-friction patch, the stance leg, swing leg and body as cylinders, the GRF arrow at the stance
// foot (green inside the friction cone, red outside), the cone of half-angle atan μ, the thrust
// arrows. The colours are the gnuplot animation's (examples/animation.hpp); materials are unlit, so
// a screenshot shows them exactly (python/tests/test_viewer.py reads them back).
// The URL fragment #t=2.5 sets the slider and fires its input event (the slider's own code path)
// and pauses; without it the page plays. After each draw the page writes what it shows into
// <pre id="state"> as JSON: the time, each run's frame index and time, where its stance foot is on
// the screen, WebGL's state.
// Drag: orbit (both views), wheel: zoom, space: play/pause, arrow keys: a frame.

namespace primer::viewer::html_page {

inline constexpr const char* head = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";

inline constexpr const char* style = R"HTML(<style>
html, body { margin: 0; height: 100%; font: 14px sans-serif; color: #222; background: #fff; overflow: hidden; }
#view { position: relative; height: calc(100% - 44px); }
#view canvas { display: block; }
.label { position: absolute; top: 6px; padding: 3px 8px; background: rgba(255,255,255,0.85); white-space: pre;
         pointer-events: none; }
.divider { position: absolute; top: 0; bottom: 0; width: 2px; background: #bbb; pointer-events: none; }
#bar { height: 44px; display: flex; align-items: center; gap: 12px; padding: 0 12px; box-sizing: border-box;
       border-top: 1px solid #ccc; }
#slider { flex: 1; }
#time { min-width: 8em; font-variant-numeric: tabular-nums; }
#state { display: none; }
</style>
</head>
)HTML";

inline constexpr const char* body = R"HTML(<body>
<div id="view"></div>
<div id="bar"><button id="play">play</button><input id="slider" type="range" min="0" max="1" step="0.05" value="0"
  aria-label="time"><span id="time">t = 0.00 s</span></div>
<pre id="state">{"rendered":false}</pre>
)HTML";

inline constexpr const char* script = R"JS((function () {
"use strict";
const view = document.getElementById("view"), slider = document.getElementById("slider");
const playButton = document.getElementById("play"), timeText = document.getElementById("time");
const stateText = document.getElementById("state");
const C = { stance: "#1f5fbf", swing: "#f28e2b", body: "#333333", grfIn: "#1a7f37", grfOut: "#d1242f",
            thrust: "#a020f0", ground: "#8c6d46", groundAlt: "#7d6140", patch: "#6fa8dc", cone: "#888888",
            foot: "#111111" };
if (typeof THREE === "undefined") {
  stateText.textContent = JSON.stringify({ rendered: false, error: "three.js missing" });
  return;
}
let renderer;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
} catch (e) {
  stateText.textContent = JSON.stringify({ rendered: false, error: "no WebGL: " + e.message });
  return;
}
renderer.setPixelRatio(window.devicePixelRatio || 1);
renderer.setClearColor(0xffffff, 1);
renderer.autoClear = false;
view.appendChild(renderer.domElement);

const materials = {};
function material(colour, opacity) {
  const key = colour + (opacity || 1);
  if (!materials[key]) {
    const o = opacity || 1;
    materials[key] = new THREE.MeshBasicMaterial({ color: colour, transparent: o < 1, opacity: o, depthWrite: o >= 1,
                                                   side: THREE.DoubleSide });
  }
  return materials[key];
}
const Y = new THREE.Vector3(0, 1, 0);
const cylinder = new THREE.CylinderGeometry(1, 1, 1, 16), head = new THREE.ConeGeometry(1, 1, 16);
const frictionCone = new THREE.ConeGeometry(1, 1, 32, 1, true), ball = new THREE.SphereGeometry(1, 16, 12);
const v3 = (p) => new THREE.Vector3(p[0], p[1], p[2]);

// A cylinder of radius r from a to b; a ball at p; an arrow from p along v.
function segment(g, a, b, r, m) {
  const d = b.clone().sub(a), L = d.length();
  if (!(L > 1e-6)) return;
  const mesh = new THREE.Mesh(cylinder, m);
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.scale.set(r, L, r);
  mesh.quaternion.setFromUnitVectors(Y, d.normalize());
  g.add(mesh);
}
function joint(g, p, r, m) {
  const mesh = new THREE.Mesh(ball, m);
  mesh.position.copy(p);
  mesh.scale.set(r, r, r);
  g.add(mesh);
}
function arrow(g, p, v, r, m) {
  const L = v.length();
  if (!(L > 1e-4)) return;
  const h = Math.min(0.35 * L, 5 * r), dir = v.clone().normalize();
  const neck = p.clone().addScaledVector(dir, L - h);
  segment(g, p, neck, r, m);
  const mesh = new THREE.Mesh(head, m);
  mesh.position.copy(neck).addScaledVector(dir, h / 2);
  mesh.scale.set(2.4 * r, h, 2.4 * r);
  mesh.quaternion.setFromUnitVectors(Y, dir);
  g.add(mesh);
}
function polylines(g, ls, r, m) {
  for (const l of ls) {
    const ps = l.filter((p) => p.every((c) => c !== null)).map(v3);
    for (let i = 0; i + 1 < ps.length; ++i) segment(g, ps[i], ps[i + 1], r, m);
    for (const p of ps) joint(g, p, r * 1.25, m);
  }
}

// One viewport per run: its scene (static ground, dynamic robot), camera and label.
const orbit = { az: -Math.PI / 2, el: 0.2, dist: 3.6 };
let tEnd = 0, dt = 0.05;
const views = DATA.runs.map((run, i) => {
  const scene = new THREE.Scene(), fs = run.frames;
  tEnd = Math.max(tEnd, fs[fs.length - 1].t);
  if (fs.length > 1) dt = Math.min(dt, fs[1].t - fs[0].t);
  let x0 = Infinity, x1 = -Infinity;
  for (const f of fs) { x0 = Math.min(x0, f.foot[0]); x1 = Math.max(x1, f.foot[0]); }
  x0 -= 3; x1 += 3;
  const w = run.spatial ? 2.4 : 1.2;
  for (let x = Math.floor(x0 / 0.5) * 0.5, k = 0; x < x1; x += 0.5, ++k) {  // stripes every 0.5 m
    const tile = new THREE.Mesh(new THREE.BoxGeometry(0.5, w, 0.04), material(k % 2 ? C.groundAlt : C.ground));
    tile.position.set(x + 0.25, 0, -0.021);
    scene.add(tile);
  }
  for (const [a0, b0] of run.patches) {
    const a = Math.max(a0, x0), b = Math.min(b0, x1);
    if (!(b > a)) continue;
    const patch = new THREE.Mesh(new THREE.BoxGeometry(b - a, w + 0.02, 0.04), material(C.patch));
    patch.position.set((a + b) / 2, 0, -0.017);  // its top 3 mm above the ground's
    scene.add(patch);
  }
  const dynamic = new THREE.Group();
  scene.add(dynamic);
  const camera = new THREE.PerspectiveCamera(32, 1, 0.05, 100);
  camera.up.set(0, 0, 1);
  const label = document.createElement("div");
  label.className = "label";
  label.style.left = "calc(" + (100 * i / DATA.runs.length) + "% + 6px)";
  view.appendChild(label);
  if (i > 0) {
    const d = document.createElement("div");
    d.className = "divider";
    d.style.left = "calc(" + (100 * i / DATA.runs.length) + "% - 1px)";
    view.appendChild(d);
  }
  let top = 1;
  for (const f of fs) for (const l of f.body) for (const p of l) if (p[2] !== null) top = Math.max(top, p[2]);
  return { run, scene, dynamic, camera, label, k: -1, height: 0.5 * top };
});
if (DATA.runs.some((r) => r.spatial)) { orbit.az = -Math.PI / 2 + 0.5; orbit.el = 0.35; }
slider.max = String(Math.round(tEnd / dt) * dt);
slider.step = String(dt);

// The frame shown at time t: the nearest one (frames are 1/fps apart, give or take a tick).
function frameAt(fs, t) {
  let lo = 0, hi = fs.length - 1;
  while (lo < hi) {
    const mid = (lo + hi + 1) >> 1;
    if (fs[mid].t <= t) lo = mid; else hi = mid - 1;
  }
  return lo + 1 < fs.length && fs[lo + 1].t - t < t - fs[lo].t ? lo + 1 : lo;
}

function draw(v, t) {
  const fs = v.run.frames, k = frameAt(fs, t), f = fs[k], g = v.dynamic;
  v.k = k;
  while (g.children.length) g.remove(g.children[0]);
  polylines(g, f.stance, 0.022, material(C.stance));
  polylines(g, f.swing, 0.022, material(C.swing));
  polylines(g, f.body, 0.03, material(C.body));
  const foot = v3(f.foot), grf = v3(f.grf), cone = f.mu !== null;
  joint(g, foot, 0.03, material(C.foot));
  const inside = grf.z > 0 && (!cone || Math.hypot(grf.x, grf.y) <= f.mu * grf.z);
  arrow(g, foot, grf.clone().multiplyScalar(0.5 / v.run.weight), 0.016, material(inside ? C.grfIn : C.grfOut));
  if (cone) {
    const L = 0.35, mesh = new THREE.Mesh(frictionCone, material(C.cone, 0.28));
    mesh.position.set(foot.x, foot.y, foot.z + L / 2);
    mesh.scale.set(f.mu * L, L, f.mu * L);
    mesh.quaternion.setFromUnitVectors(Y, new THREE.Vector3(0, 0, -1));  // apex at the foot
    g.add(mesh);
  }
  for (const [p, F] of f.thrusts)
    arrow(g, v3(p), v3(F).multiplyScalar(0.3 / Math.max(v.run.max_thrust, 1e-9)), 0.014, material(C.thrust));
  let text = v.run.name + "\nt = " + f.t.toFixed(2) + " s" + (cone ? "   \u03bc = " + f.mu.toFixed(2) : "") +
             (f.patch ? "   on the patch" : "");
  if (f.sigma.length)
    text += "\n\u03c3 = [" + f.sigma.map((s, j) => (v.run.sigma_names[j] || j) + " " + s.toFixed(3)).join(", ") + "]";
  if (t > fs[fs.length - 1].t + dt / 2) text += "\nthe run ended at t = " + fs[fs.length - 1].t.toFixed(2) + " s";
  v.label.textContent = text;
  const target = new THREE.Vector3(foot.x + 0.3, foot.y, v.height);
  const c = Math.cos(orbit.el);
  v.camera.position.set(target.x + orbit.dist * c * Math.cos(orbit.az), target.y + orbit.dist * c * Math.sin(orbit.az),
                        target.z + orbit.dist * Math.sin(orbit.el));
  v.camera.lookAt(target);
  v.foot = foot;
}

// Where the stance foot is on the screen: from the view's centre, in half view-heights (x right,
// y up), which do not depend on the window's size (the vertical field of view is fixed).
function footOnScreen(v) {
  const p = v.foot.clone().project(v.camera);
  return [Number((p.x * v.camera.aspect).toFixed(4)), Number(p.y.toFixed(4))];
}

function render() {
  const W = view.clientWidth, H = view.clientHeight, n = views.length, w = W / n;
  renderer.setSize(W, H);
  renderer.setScissorTest(true);
  views.forEach((v, i) => {
    renderer.setViewport(i * w, 0, w, H);
    renderer.setScissor(i * w, 0, w, H);
    renderer.clear();
    v.camera.aspect = w / H;
    v.camera.updateProjectionMatrix();
    renderer.render(v.scene, v.camera);
  });
}

let time = 0, playing = false, last = null;
function show(t) {
  time = Math.min(Math.max(t, 0), tEnd);
  views.forEach((v) => draw(v, time));
  render();
  timeText.textContent = "t = " + time.toFixed(2) + " s";
  const gl = renderer.getContext();
  stateText.textContent = JSON.stringify({
    rendered: true, webgl: !!gl && !gl.isContextLost(), three: THREE.REVISION, t: time, slider: Number(slider.value),
    playing, runs: views.map((v) => ({ name: v.run.name, frame: v.k, t: v.run.frames[v.k].t,
                                      patch: !!v.run.frames[v.k].patch, frames: v.run.frames.length,
                                      foot: footOnScreen(v) })) });
}
// The slider's input event: every way of setting the time goes through here.
slider.addEventListener("input", () => show(Number(slider.value)));
function setPlaying(p) {
  playing = p;
  playButton.textContent = p ? "pause" : "play";
  last = null;
  if (p) requestAnimationFrame(tick);
}
function tick(now) {
  if (!playing) return;
  if (last !== null) {
    let t = time + (now - last) / 1000;
    if (t > tEnd) t = 0;
    slider.value = String(t);
    show(t);  // the slider snaps to its step; the play keeps the exact time
  }
  last = now;
  requestAnimationFrame(tick);
}
playButton.addEventListener("click", () => setPlaying(!playing));
slider.addEventListener("pointerdown", () => setPlaying(false));
window.addEventListener("keydown", (e) => {
  if (e.key === " ") { setPlaying(!playing); e.preventDefault(); }
  else if (e.key === "ArrowRight" || e.key === "ArrowLeft") {
    setPlaying(false);
    slider.value = String(time + (e.key === "ArrowRight" ? dt : -dt));
    slider.dispatchEvent(new Event("input"));
    e.preventDefault();
  }
});
// The orbit camera: drag turns both views about their robots, the wheel zooms.
let drag = null;
renderer.domElement.addEventListener("pointerdown", (e) => { drag = [e.clientX, e.clientY]; });
window.addEventListener("pointerup", () => { drag = null; });
window.addEventListener("pointermove", (e) => {
  if (!drag) return;
  orbit.az -= 0.008 * (e.clientX - drag[0]);
  orbit.el = Math.min(1.45, Math.max(-0.1, orbit.el + 0.008 * (e.clientY - drag[1])));
  drag = [e.clientX, e.clientY];
  show(time);
});
renderer.domElement.addEventListener("wheel", (e) => {
  orbit.dist = Math.min(20, Math.max(0.8, orbit.dist * Math.pow(1.1, Math.sign(e.deltaY))));
  show(time);
  e.preventDefault();
}, { passive: false });
window.addEventListener("resize", () => show(time));

// #t=2.5: that time, paused, set through the slider's input event; otherwise play from 0.
const m = /(?:^#|&)t=([0-9.eE+-]+)/.exec(location.hash);
if (m) {
  slider.value = m[1];
  slider.dispatchEvent(new Event("input"));
} else {
  show(0);
  setPlaying(true);
}
})();
)JS";

}  // namespace primer::viewer::html_page
