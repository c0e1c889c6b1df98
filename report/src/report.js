// rmpc report: draws the runs embedded by `rmpc report` (the JSON in #rmpc-data, made by
// runtime/report/src/report_json.cpp). Charts are uPlot, the 3D replay and the side and top
// views (the paper's Fig. 3) are three.js. Every number drawn comes from the JSON; the only
// quantity computed here is the objects' predicted positions in the replay (see predictObjects).
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const uPlot = window.uPlot;
const data = JSON.parse(document.getElementById('rmpc-data').textContent);
const arm = data.arm;
const dt = arm.dt;
const runColors = ['#1f66c2', '#e07b00', '#2a9d3a', '#9b37b5'];
const objectColors = ['#d62728', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
const modeCodes = { nominal: 0, slowed: 1, rmpc: 2, rejoin: 3, stopped: 4 };
const modeNames = ['nominal', 'slowed', 'rmpc', 'rejoin', 'stopped'];
const jointNames = ['alpha', 'beta', 'gamma', 'theta'];
const tMax = Math.max(...data.runs.map((r) => r.t[r.t.length - 1] + dt));
const charts = [];
const replayListeners = [];

function fmt(v, digits, unit) {
  if (v === null || v === undefined || Number.isNaN(v)) return '—';
  return `${v.toFixed(digits)}${unit ? ' ' + unit : ''}`;
}

// ---- Charts -------------------------------------------------------------------------------

const chartWidth = () => Math.min(1240, document.body.clientWidth - 32);

// One chart of several series on the common time axis; `tables` are [t, y...] per run, joined.
function chart(parent, title, yLabel, tables, series, opts = {}) {
  const joined = tables.length === 1 ? tables[0] : uPlot.join(tables);
  const u = new uPlot(
    {
      title,
      width: opts.width || chartWidth(),
      height: opts.height || 220,
      cursor: { sync: { key: 'rmpc' } },
      scales: { x: { time: false, range: [0, tMax] }, y: opts.yScale || {} },
      axes: [{ label: 't (s)' }, { label: yLabel, size: 60, ...(opts.yAxis || {}) }],
      series: [{ label: 't', value: (u, v) => fmt(v, 2, 's') }, ...series],
      hooks: opts.hooks || {},
      legend: { live: true },
    },
    joined,
    parent,
  );
  // A click on a chart moves the replay there.
  u.over.addEventListener('click', () => {
    const t = u.posToVal(u.cursor.left, 'x');
    if (Number.isFinite(t)) replay.setTime(t);
  });
  charts.push(u);
  return u;
}

const constant = (t, v) => t.map(() => v);
const line = (label, stroke, extra = {}) => ({ label, stroke, width: 1.5, points: { show: false }, ...extra });
const dashed = (label, stroke, extra = {}) => line(label, stroke, { dash: [6, 4], width: 1.2, ...extra });

// Shades the samples of a run whose mode is in `colors` (behind the series).
function shadeModes(run, colors) {
  return (u) => {
    const ctx = u.ctx;
    const top = u.bbox.top, height = u.bbox.height;
    ctx.save();
    for (let k = 0; k < run.t.length; ) {
      const color = colors[run.mode[k]];
      let end = k + 1;
      while (end < run.t.length && run.mode[end] === run.mode[k]) end++;
      if (color) {
        const x0 = u.valToPos(run.t[k], 'x', true), x1 = u.valToPos(run.t[end - 1] + dt, 'x', true);
        ctx.fillStyle = color;
        ctx.fillRect(x0, top, Math.max(1, x1 - x0), height);
      }
      k = end;
    }
    ctx.restore();
  };
}
const modeShades = { rmpc: 'rgba(31,102,194,0.13)', rejoin: 'rgba(31,102,194,0.06)', stopped: 'rgba(214,39,40,0.18)', slowed: 'rgba(224,123,0,0.10)' };

function fig4(parent, run, ri) {
  const series = [line(`${run.controller}: P4 height z4`, runColors[ri], { width: 2, value: (u, v) => fmt(v, 3, 'm') })];
  const table = [run.t, run.p4[2]];
  series.push(dashed('tightened floor z_min + w_z', '#444', { paths: uPlot.paths.stepped({ align: 1 }) }));
  table.push(run.floor);
  series.push(dashed('z_min', '#999', { dash: [2, 3] }));
  table.push(constant(run.t, arm.z_min));
  run.objects.forEach((o, i) => {
    series.push(line(`object ${o.id} height (present)`, objectColors[i % objectColors.length], { width: 1, dash: [3, 2] }));
    table.push(o.h.map((h, k) => (o.present[k] ? h : null)));
  });
  chart(parent, `${run.controller}: height of P4`,
    'z (m)', [table], series, { height: 260, hooks: { drawAxes: [shadeModes(run, modeShades)], draw: [replayCursor] } });
}

function perRun(parent, title, yLabel, pick, extraSeries = [], extraColumns = [], opts = {}) {
  const tables = data.runs.map((r) => [r.t, pick(r)]);
  const series = data.runs.map((r, i) => line(r.controller, runColors[i], opts.seriesOpts ? opts.seriesOpts(i) : {}));
  if (extraColumns.length) {
    const tLong = data.runs.reduce((a, r) => (r.t.length > a.length ? r.t : a), []);
    tables.push([tLong, ...extraColumns.map((v) => constant(tLong, v))]);
    series.push(...extraSeries);
  }
  return chart(parent, title, yLabel, tables, series, opts);
}

// ---- Summary ------------------------------------------------------------------------------

function summaryTable(parent) {
  const rows = [
    ['task done', (s) => (s.task_done ? 'yes' : `no: ${s.unfinished || 'time ran out'}`)],
    ['completion time', (s) => (s.task_done ? fmt(s.completion_time, 2, 's') : '—')],
    ['cycles done', (s) => String(s.cycles_done)],
    ['simulated time', (s) => fmt(s.simulated_time, 2, 's')],
    ['samples', (s) => String(s.samples)],
    ['min whole-arm clearance', (s) => (s.min_clearance === null ? 'no object' : fmt(s.min_clearance, 3, 'm'))],
    ['collisions (arm moving)', (s) => String(s.collisions)],
    ['struck while stopped', (s) => String(s.struck_while_stopped)],
    ['time stopped', (s) => fmt(s.time_stopped, 2, 's')],
    ['time blocked at a station', (s) => `${fmt(s.time_blocked ?? 0, 2, 's')} (${s.blocks ?? 0})`],
    ['time in RMPC mode', (s) => fmt(s.time_rmpc, 2, 's')],
    ['solves', (s) => String(s.solves)],
    ['solve time median', (s) => (s.solves ? fmt(s.solve_ms_median, 2, 'ms') : '—')],
    ['solve time p99', (s) => (s.solves ? fmt(s.solve_ms_p99, 2, 'ms') : '—')],
    ['solve time max', (s) => (s.solves ? fmt(s.solve_ms_max, 2, 'ms') : '—')],
    ['fallbacks', (s) => String(s.fallbacks)],
    ['unavoidable contacts', (s) => String(s.unavoidable_contacts)],
    ['faults injected', (s) => String(s.faults_injected)],
    ['measurements refused', (s) => String(s.measurements_rejected)],
    ['object-samples predicted', (s) => String(s.predictions)],
    ['RMS jerk of P4', (s) => fmt(s.rms_jerk, 3, 'm/s³')],
    ['P4 vertical reversals', (s) => String(s.vertical_reversals)],
  ];
  const table = el('table', { class: 'summary', id: 'summary' });
  table.append(el('tr', {}, el('th'), ...data.runs.map((r) => el('th', { text: r.controller }))));
  for (const [name, get] of rows)
    table.append(el('tr', {}, el('td', { text: name }), ...data.runs.map((r) => el('td', { class: 'value', text: get(r.summary) }))));
  if (data.runs.length === 2 && data.runs.every((r) => r.summary.task_done)) {
    const ratio = data.runs[0].summary.completion_time / data.runs[1].summary.completion_time;
    table.append(el('tr', {}, el('td', { text: `completion time ${data.runs[0].controller} / ${data.runs[1].controller}` }),
      el('td', { class: 'value', text: ratio.toFixed(3) }), el('td', { class: 'value', text: 'paper: 0.603' })));
  }
  parent.append(table);
}

// ---- three.js scenes ----------------------------------------------------------------------

// The arm (capsules P1-P2-P3-P4 of the link radius), the objects (cylinders to scale), the
// detection circle, the reach circle, a 1 m floor grid; plus the plan and predictions.
function buildScene() {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.5);
  sun.position.set(5, -8, 12);
  scene.add(sun);

  const extent = Math.ceil(data.detection_radius + 1);
  const grid = new THREE.GridHelper(2 * extent, 2 * extent, 0xbbbbbb, 0xe4e4e4);
  grid.rotation.x = Math.PI / 2;  // the model's floor is z = 0
  scene.add(grid);
  const circle = (r, color, dashedLine) => {
    const pts = [];
    for (let i = 0; i <= 128; i++) pts.push(new THREE.Vector3(r * Math.cos((i / 128) * 2 * Math.PI), r * Math.sin((i / 128) * 2 * Math.PI), 0.01));
    const g = new THREE.BufferGeometry().setFromPoints(pts);
    const m = dashedLine ? new THREE.LineDashedMaterial({ color, dashSize: 0.3, gapSize: 0.2 }) : new THREE.LineBasicMaterial({ color });
    const l = new THREE.Line(g, m);
    if (dashedLine) l.computeLineDistances();
    scene.add(l);
  };
  circle(data.detection_radius, 0x333333, true);
  circle(arm.r_arm, 0x1f66c2, false);
  const base = new THREE.Mesh(new THREE.CylinderGeometry(0.35, 0.45, 0.2, 24), new THREE.MeshStandardMaterial({ color: 0x555555 }));
  base.rotation.x = Math.PI / 2;
  base.position.z = 0.1;
  scene.add(base);

  const linkMaterial = new THREE.MeshStandardMaterial({ color: 0x2b4c7e, metalness: 0.2, roughness: 0.5 });
  const links = [0, 1, 2].map(() => {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(data.link_radius, data.link_radius, 1, 16), linkMaterial);
    scene.add(m);
    return m;
  });
  const joints = [0, 1, 2, 3].map((i) => {
    const m = new THREE.Mesh(new THREE.SphereGeometry(data.link_radius * (i === 3 ? 1.6 : 1.15), 16, 12),
      new THREE.MeshStandardMaterial({ color: i === 3 ? 0xf0a000 : 0x2b4c7e }));
    scene.add(m);
    return m;
  });
  const objects = data.runs[0].objects.map((o, i) => {
    const m = new THREE.Mesh(new THREE.CylinderGeometry(o.radius, o.radius, 1, 32),
      new THREE.MeshStandardMaterial({ color: objectColors[i % objectColors.length], transparent: true, opacity: 0.85 }));
    m.rotation.x = Math.PI / 2;
    scene.add(m);
    return m;
  });
  // The predictions: a translucent cylinder at the end of the horizon and the axis' path.
  const ghosts = data.runs[0].objects.map((o, i) => {
    const color = objectColors[i % objectColors.length];
    const m = new THREE.Mesh(new THREE.CylinderGeometry(o.radius, o.radius, 1, 24),
      new THREE.MeshStandardMaterial({ color, transparent: true, opacity: 0.18, depthWrite: false }));
    m.rotation.x = Math.PI / 2;
    const path = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(), new THREE.Vector3()]), new THREE.LineBasicMaterial({ color }));
    scene.add(m, path);
    return { m, path };
  });
  const planGeometry = new THREE.BufferGeometry();
  planGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(3 * (arm.horizon + 1)), 3));
  const plan = new THREE.Line(planGeometry, new THREE.LineBasicMaterial({ color: 0x00a050 }));
  const planPoints = new THREE.Points(planGeometry, new THREE.PointsMaterial({ color: 0x00a050, size: 5, sizeAttenuation: false }));
  plan.frustumCulled = planPoints.frustumCulled = false;
  scene.add(plan, planPoints);

  // A vertical 1 m grid behind the arm's plane, the scale of the side views.
  const wall = new THREE.GridHelper(2 * extent, 2 * extent, 0xcccccc, 0xeeeeee);
  wall.visible = false;
  scene.add(wall);
  function setWall(theta) {
    wall.visible = theta !== null;
    if (theta === null) return;
    const dir = new THREE.Vector3(Math.cos(theta), Math.sin(theta), 0), normal = new THREE.Vector3(-Math.sin(theta), Math.cos(theta), 0);
    wall.quaternion.setFromRotationMatrix(new THREE.Matrix4().makeBasis(dir, normal, new THREE.Vector3(0, 0, 1)));
    wall.position.copy(normal).multiplyScalar(extent).setZ(extent);
  }

  const up = new THREE.Vector3(0, 1, 0);
  function setSegment(mesh, a, b) {
    const d = new THREE.Vector3().subVectors(b, a);
    mesh.position.copy(a).addScaledVector(d, 0.5);
    mesh.scale.set(1, Math.max(d.length(), 1e-6), 1);
    mesh.quaternion.setFromUnitVectors(up, d.clone().normalize());
  }
  const point = (run, name, k) => new THREE.Vector3(run[name][0][k], run[name][1][k], run[name][2][k]);

  // Shows run `run` at sample k; `extras` adds the plan and the predictions where there are any.
  function show(run, k, extras) {
    const p = [new THREE.Vector3(0, 0, 0), point(run, 'p2', k), point(run, 'p3', k), point(run, 'p4', k)];
    for (let i = 0; i < 3; i++) setSegment(links[i], p[i], p[i + 1]);
    p.forEach((q, i) => joints[i].position.copy(q));
    run.objects.forEach((o, i) => {
      const m = objects[i];
      m.visible = o.present[k] === 1;
      m.scale.set(1, o.h[k], 1);
      m.position.set(o.x[k], o.y[k], o.h[k] / 2);
    });
    const predictions = extras ? predictObjects(run, k) : [];
    ghosts.forEach((g, i) => {
      const pr = predictions[i];
      g.m.visible = g.path.visible = !!pr;
      if (!pr) return;
      const h = run.objects[i].h[k];
      g.m.scale.set(1, h, 1);
      g.m.position.set(pr.x, pr.y, h / 2);
      g.path.geometry.setFromPoints([new THREE.Vector3(run.objects[i].x[k], run.objects[i].y[k], h), new THREE.Vector3(pr.x, pr.y, h)]);
    });
    const j = extras ? planAt(run, k) : -1;
    plan.visible = planPoints.visible = j >= 0;
    if (j >= 0) {
      const steps = run.plans.p4[j];
      const attr = planGeometry.getAttribute('position');
      attr.setXYZ(0, p[3].x, p[3].y, p[3].z);
      steps.forEach((q, i) => attr.setXYZ(i + 1, q[0], q[1], q[2]));
      attr.needsUpdate = true;
      planGeometry.setDrawRange(0, steps.length + 1);
    }
    return p[3];
  }
  return { scene, show, joints, setWall };
}

// The plan of sample k, as an index into run.plans, or -1.
function planAt(run, k) {
  const s = run.plans.sample;
  let lo = 0, hi = s.length - 1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (s[mid] === k) return mid;
    if (s[mid] < k) lo = mid + 1; else hi = mid - 1;
  }
  return -1;
}

// Where each object is predicted at the end of the horizon (N dt ahead) while the RMPC is active,
// from the truth: its position plus its velocity from the last two samples times N dt. (The
// controller predicts from delayed, noisy measurements that the run's CSV does not hold.)
function predictObjects(run, k) {
  const mode = run.mode[k];
  if (mode !== 'rmpc' && mode !== 'rejoin') return [];
  const ahead = arm.horizon * dt;
  return run.objects.map((o) => {
    if (!o.present[k]) return null;
    const j = k > 0 && o.present[k - 1] ? k - 1 : k;
    const vx = k > j ? (o.x[k] - o.x[j]) / dt : 0, vy = k > j ? (o.y[k] - o.y[j]) / dt : 0;
    return { x: o.x[k] + vx * ahead, y: o.y[k] + vy * ahead };
  });
}

// ---- Fig. 3: side and top views -----------------------------------------------------------

const viewSizes = { side: { w: 292, h: 240 }, top: { w: 292, h: 292 } };
let viewRenderer = null;
let viewScene = null;

// Renders one orthographic view into a fresh 2D canvas (one WebGL context serves every view).
function renderView(run, k, kind) {
  if (!viewRenderer) {
    viewRenderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    viewScene = buildScene();
  }
  const size = viewSizes[kind];
  viewRenderer.setSize(size.w, size.h);
  viewScene.show(run, k, false);
  viewScene.setWall(kind === 'top' ? null : run.x[3][k]);
  const aspect = size.w / size.h;
  let camera;
  if (kind === 'top') {
    const half = data.detection_radius + 0.3;
    camera = new THREE.OrthographicCamera(-half * aspect, half * aspect, half, -half, 0.1, 100);
    camera.position.set(0, 0, 50);
    camera.up.set(0, 1, 0);
    camera.lookAt(0, 0, 0);
  } else {
    // Across the arm's vertical plane (base rotation theta), so the links show at true length.
    const theta = run.x[3][k];
    const halfH = (arm.z_max + 0.4) / 2;
    const halfW = halfH * aspect;
    const dir = new THREE.Vector3(Math.cos(theta), Math.sin(theta), 0);
    const centre = dir.clone().multiplyScalar(Math.max(halfW - 1.2, arm.r_arm / 2)).setZ(halfH - 0.2);
    camera = new THREE.OrthographicCamera(-halfW, halfW, halfH, -halfH, 0.1, 200);
    camera.position.copy(centre).add(new THREE.Vector3(Math.sin(theta), -Math.cos(theta), 0).multiplyScalar(60));
    camera.up.set(0, 0, 1);
    camera.lookAt(centre);
  }
  viewRenderer.render(viewScene.scene, camera);
  const c = el('canvas', { width: size.w, height: size.h, class: `fig3-${kind}` });
  c.getContext('2d').drawImage(viewRenderer.domElement, 0, 0);
  return c;
}

function objectLegend() {
  const p = el('p', { class: 'note' });
  data.runs[0].objects.forEach((o, i) => {
    const h = o.h.find((v, k) => o.present[k]) ?? o.h[0];
    p.append(el('span', { class: 'legend-swatch', style: `background:${objectColors[i % objectColors.length]}` }), `object ${o.id} (${h.toFixed(1)} m)`);
  });
  return p;
}

function fig3(parent, run, ri) {
  const row = el('div', { class: 'views' });
  parent.append(el('div', { id: `fig3-${run.controller}` }, el('h3', { text: `${run.controller}` }), objectLegend(), row));
  if (run.instants.length === 0) row.append(el('p', { class: 'note', text: 'No object was present during this run.' }));
  for (const k of run.instants) {
    const near = run.closest.find((c) => c.sample === k);
    const what = near ? `object ${run.objects[near.object].id} closest, clearance ${fmt(near.clearance, 3, 'm')}` : 'chosen instant';
    const view = el('div', { class: 'view' }, renderView(run, k, 'side'), renderView(run, k, 'top'),
      el('div', { class: 'caption', text: `t = ${run.t[k].toFixed(1)} s, ${run.mode[k]}: ${what}; theta ${run.x[3][k].toFixed(2)} rad` }));
    view.addEventListener('click', () => replay.show(ri, k));
    row.append(view);
  }
}

// ---- 3D replay ----------------------------------------------------------------------------

const replay = (() => {
  const s = section('3D replay',
    'Drag to orbit, wheel to zoom. While the RMPC is active (blue shading in Fig. 4) the green line is its planned end-effector path ' +
    `over the horizon (${arm.horizon} steps, from the run's plan file) and the faint cylinders are the objects ${arm.horizon * dt} s ahead, ` +
    'predicted here from the true positions (velocity from consecutive samples), not the controller\'s own predictions from its measurements.');
  const runSelect = el('select', { id: 'replay-run' }, ...data.runs.map((r, i) => el('option', { value: i, text: r.controller })));
  const slider = el('input', { type: 'range', id: 'replay-slider', min: 0, max: 0, step: 1, value: 0 });
  const play = el('button', { id: 'replay-play', text: 'play' });
  const speed = el('select', { id: 'replay-speed' }, ...[0.25, 0.5, 1, 2, 5, 10].map((v) => el('option', { value: v, text: `${v}x` })));
  speed.value = '2';
  const label = el('span', { id: 'replay-time' });
  s.append(el('div', { class: 'replay-controls' }, runSelect, play, speed, slider, label));
  const canvas = el('canvas', { id: 'replay-canvas' });
  s.append(canvas);
  const width = Math.min(1240, chartWidth()), height = 560;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setSize(width, height);
  const camera = new THREE.PerspectiveCamera(45, width / height, 0.1, 200);
  camera.up.set(0, 0, 1);
  camera.position.set(6.5, -8.5, 6.5);
  const controls = new OrbitControls(camera, canvas);
  controls.target.set(1, 0, 1.5);
  controls.update();
  const world = buildScene();
  let ri = 0, k = 0, playing = false, last = 0, clock = 0, p4 = null;

  const draw = () => {
    const run = data.runs[ri];
    p4 = world.show(run, k, true);
    renderer.render(world.scene, camera);
    label.textContent = `t = ${run.t[k].toFixed(1)} s  ${run.mode[k]}${planAt(run, k) >= 0 ? ' (plan shown)' : ''}`;
    replayListeners.forEach((f) => f(run.t[k]));
  };
  const setSample = (kk) => {
    const run = data.runs[ri];
    k = Math.max(0, Math.min(run.t.length - 1, Math.round(kk)));
    slider.value = k;
    clock = run.t[k];
    draw();
  };
  const show = (r, kk) => {
    ri = r;
    runSelect.value = r;
    slider.max = data.runs[r].t.length - 1;
    setSample(kk);
    canvas.scrollIntoView({ behavior: 'instant', block: 'center' });
  };
  runSelect.addEventListener('change', () => { ri = Number(runSelect.value); slider.max = data.runs[ri].t.length - 1; setSample(k); });
  slider.addEventListener('input', () => { playing = false; play.textContent = 'play'; setSample(Number(slider.value)); });
  play.addEventListener('click', () => {
    playing = !playing;
    play.textContent = playing ? 'pause' : 'play';
    if (playing && k >= data.runs[ri].t.length - 1) setSample(0);
    last = performance.now();
  });
  controls.addEventListener('change', () => renderer.render(world.scene, camera));
  const tick = (now) => {
    if (playing) {
      clock += ((now - last) / 1000) * Number(speed.value);
      const kk = Math.floor(clock / dt + 1e-9);
      if (kk >= data.runs[ri].t.length - 1) { playing = false; play.textContent = 'play'; }
      if (kk !== k) { k = Math.min(kk, data.runs[ri].t.length - 1); slider.value = k; draw(); }
    }
    last = now;
    requestAnimationFrame(tick);
  };
  slider.max = data.runs[0].t.length - 1;
  draw();
  requestAnimationFrame(tick);
  return {
    show,
    setTime: (t) => setSample(t / dt),
    setSample,
    // The end effector's position on the canvas (px), as drawn now.
    endEffectorOnScreen: () => {
      const v = world.joints[3].position.clone().project(camera);
      return { x: (v.x + 1) / 2 * width, y: (1 - v.y) / 2 * height, world: p4.toArray() };
    },
  };
})();

// A vertical line on every chart at the replay's time.
replayListeners.push((t) => {
  for (const u of charts) {
    u.replayT = t;
    u.redraw(false, false);
  }
});
function replayCursor(u) {
  if (u.replayT === undefined) return;
  const x = u.valToPos(u.replayT, 'x', true);
  const ctx = u.ctx;
  ctx.save();
  ctx.strokeStyle = 'rgba(0,0,0,0.45)';
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(x, u.bbox.top);
  ctx.lineTo(x, u.bbox.top + u.bbox.height);
  ctx.stroke();
  ctx.restore();
}

// ---- Fault events -------------------------------------------------------------------------

// The kinds of rmpc::sim::RunEventKind, in its order; a kind not listed gets a lane of its own.
const eventKinds = ['dropout', 'missed', 'invalid', 'outlier', 'frozen', 'late', 'rejected', 'predicted', 'stop', 'fallback', 'intervention', 'blocked', 'unblocked'];
const eventColors = ['#7f3c8d', '#11a579', '#f2b701', '#a0522d', '#3969ac', '#80ba5a', '#e68310', '#008695', '#d62728', '#4b4b8f', '#e73f74', '#8c564b', '#2ca02c'];
const eventColor = (k) => eventColors[eventKinds.indexOf(k)] ?? '#555555';
const kMaxEventRows = 5000;  // per run, in the table; the chart shows them all

const eventObject = (o) => (o < 0 ? 'all or none' : `object ${o}`);
const eventText = (ev, i) => `${ev.kind[i]}${ev.cause[i] ? ': ' + ev.cause[i] : ''} (${eventObject(ev.object[i])})`;

// One lane per kind, a marker at each event's time; hovering lists the events of that sample.
function eventChart(parent, run, ri) {
  const ev = run.events;
  const times = [...new Set(ev.t)].sort((a, b) => a - b);
  const at = new Map(times.map((t, i) => [t, i]));
  const kinds = [...eventKinds.filter((k) => ev.kind.includes(k)),
    ...new Set(ev.kind.filter((k) => !eventKinds.includes(k)))];
  const columns = kinds.map(() => times.map(() => null));
  ev.t.forEach((t, i) => { columns[kinds.indexOf(ev.kind[i])][at.get(t)] = kinds.indexOf(ev.kind[i]); });
  const hover = el('p', { class: 'event-hover', id: `events-hover-${ri}`, text: 'Hover over the markers for the events and their causes.' });
  const series = kinds.map((k, j) => ({
    label: k, stroke: eventColor(k), paths: () => null,
    points: { show: true, size: 9, fill: eventColor(k) },
    value: (u, v) => (v === null ? '' : k),
  }));
  const showEvents = (u) => {
    const idx = u.cursor.idx;
    if (idx === null || idx === undefined) return;
    const t = times[idx];
    const here = ev.t.map((x, i) => i).filter((i) => ev.t[i] === t);
    hover.textContent = `t = ${fmt(t, 2, 's')}: ` + here.map((i) => eventText(ev, i)).join('; ');
  };
  chart(parent, `${run.controller}: fault events`, 'event', [[times, ...columns]], series, {
    height: Math.max(160, 40 + 22 * kinds.length),
    yScale: { range: [-0.6, kinds.length - 0.4] },
    yAxis: { size: 80, splits: () => kinds.map((_, j) => j), values: (u, v) => v.map((x) => kinds[x] ?? '') },
    hooks: { draw: [replayCursor], setCursor: [showEvents] },
  });
  parent.append(hover);
}

function eventsTable(parent) {
  const table = el('table', { class: 'summary events', id: 'events' });
  table.append(el('thead', {}, el('tr', {}, ...['run', 't (s)', 'event', 'object', 'cause'].map((h) => el('th', { text: h })))));
  const body = el('tbody');
  table.append(body);
  for (const run of data.runs) {
    const ev = run.events;
    const shown = Math.min(ev.t.length, kMaxEventRows);
    for (let i = 0; i < shown; i++) {
      const tr = el('tr', {}, el('td', { text: run.controller }), el('td', { class: 'value', text: fmt(ev.t[i], 2) }),
        el('td', { text: ev.kind[i] }), el('td', { text: eventObject(ev.object[i]) }), el('td', { text: ev.cause[i] || '—' }));
      tr.addEventListener('click', () => replay.setTime(ev.t[i]));
      body.append(tr);
    }
    if (shown < ev.t.length)
      parent.append(el('p', { class: 'note', text: `${run.controller}: the table lists the first ${shown} of its ${ev.t.length} events; the chart shows them all.` }));
  }
  parent.append(el('div', { class: 'scroll events' }, table));
}

function eventsSection() {
  const source = data.runs.map((r) => `${r.controller}: ${r.events_file || (r.file ? 'no events file beside the run' : 'as simulated')}`).join('; ');
  const s = section('Fault events',
    'What the scenario\'s [faults] injected (dropout, missed, invalid, outlier, frozen, late), what the controller\'s guard made of it ' +
    '(rejected with its cause, predicted), and each stop as it begins or changes cause and each fallback, with its cause; ' +
    'a station an object keeps the arm from (blocked, with the station and the object) and the arm going on to it (unblocked). ' +
    `On the report's time axis, one lane per kind; hover over a marker for the events of that sample; a click on a row moves the replay there. From: ${source}.`, 'fault-events');
  const withEvents = data.runs.filter((r) => r.events.t.length > 0);
  if (!withEvents.length) s.append(el('p', { class: 'note', text: 'No run has a fault event.' }));
  for (const r of withEvents) eventChart(s, r, data.runs.indexOf(r));
  eventsTable(s);
}

// ---- The page -----------------------------------------------------------------------------

function page() {
  const header = el('header', {}, el('h1', { text: data.title }),
    el('p', { class: 'note', text: `Scenario ${data.scenario}, arm ${arm.name} (L = ${arm.links.join(', ')} m, R_arm ${arm.r_arm} m, ` +
      `z_min ${arm.z_min} m, delta_z ${arm.delta_z} m, delta_v ${arm.delta_v} m/s, dt ${dt} s, N ${arm.horizon}); link radius ${data.link_radius} m. ` +
      `Runs: ${data.runs.map((r) => `${r.controller} (${r.file})`).join(', ')}. Click a chart or a view to move the replay there.` }));
  document.body.prepend(header);

  const sum = section('Summary', 'From the runs\' CSV. Collisions, struck while stopped, cycles done and the least clearance are the simulator\'s (over its sub-steps), from the CSV\'s first line; wall time is not in the CSV.');
  summaryTable(sum);
  sum.after(document.querySelector('section:nth-of-type(1)'));  // the replay after the summary

  const f4 = section('Fig. 4: end-effector height over time',
    `The height z4 of P4; shaded: RMPC (blue), rejoin (light blue), stopped (red), slowed (orange); dashed: each object\'s height while present, and the tightened floor z_min + w_z: the object\'s height plus delta_z where it is under the arm (its disc, grown by the link radius and the RMPC\'s ${data.footprint_margin} m margin, touches the links projected on the floor; from the true positions, not the controller\'s predictions), else z_min.`, 'fig4');
  data.runs.forEach((r, i) => fig4(f4, r, i));

  const f3 = section('Fig. 3: side and top views at the closest approaches',
    `The arm\'s links (capsules of the link radius) and the cylinders to scale, at each object\'s closest approach to the whole arm (or at --at instants); orange: P4. Above: the side view, across the arm\'s vertical plane at its base rotation theta (so the links show at their true length; objects in front and behind are projected onto it). Below: the top view, with the detection circle (dashed, ${data.detection_radius} m) and the reach R_arm (blue). Grids: 1 m. A click on a view moves the replay there.`, 'fig3');
  data.runs.forEach((r, i) => fig3(f3, r, i));

  const hooks = { draw: [replayCursor] };
  const cl = section('Minimum whole-arm clearance', 'Over each sample\'s sub-step checks; gaps: no object present. Below 0: contact.');
  perRun(cl, 'whole-arm clearance', 'clearance (m)', (r) => r.clearance, [line('contact', '#d62728', { dash: [4, 4] })], [0], {
    hooks, yScale: { range: (u, min, max) => [Math.min(min, -0.05), Math.min(Math.max(max, 0.5), 4)] } });

  const withDense = data.runs.filter((r) => r.dense);
  if (withDense.length) {
    const dn = section('Continuous trajectory (rmpc validate)',
      'The validator\'s replay of the run\'s inputs through CVODE (its dense output, given with --dense) beside the samples: the whole-arm clearance and the height of P4 between the samples.');
    for (const r of withDense) {
      const i = data.runs.indexOf(r);
      const sampled = line(`${r.controller} at the samples`, runColors[i], { spanGaps: true });
      const continuous = line('continuous (CVODE)', '#555', { spanGaps: true, width: 1 });
      chart(dn, `${r.controller}: whole-arm clearance`, 'clearance (m)',
        [[r.t, r.clearance], [r.dense.t, r.dense.clearance]], [sampled, continuous], { hooks });
      chart(dn, `${r.controller}: height of P4`, 'z (m)',
        [[r.t, r.p4[2]], [r.dense.t, r.dense.p4z]], [{ ...sampled }, { ...continuous }], { hooks });
    }
  }

  const mt = section('Mode timeline', 'nominal, slowed (baseline), rmpc, rejoin, stopped.');
  perRun(mt, 'mode', 'mode', (r) => r.mode.map((m) => modeCodes[m] + 0.06 * data.runs.indexOf(r)), [], [], {
    hooks, height: 180, yScale: { range: [-0.3, 4.5] },
    yAxis: { size: 70, splits: () => [0, 1, 2, 3, 4], values: (u, v) => v.map((x) => modeNames[x] ?? '') },
    seriesOpts: () => ({ paths: uPlot.paths.stepped({ align: 1 }), width: 2 }) });

  eventsSection();

  const jt = section('Joint angles and rates against their bounds', 'Dashed: the arm file\'s bounds.');
  const jrow = el('div', { class: 'row' });
  jt.append(jrow);
  const half = Math.floor(chartWidth() / 2) - 8;
  for (let j = 0; j < 4; j++) {
    const [lo, hi] = arm.joint_bounds[j];
    perRun(jrow, `${jointNames[j]} (rad)`, 'rad', (r) => r.x[j], [dashed('lower', '#888'), dashed('upper', '#888')], [lo, hi], { hooks, width: half, height: 190 });
    const [rlo, rhi] = arm.rate_bounds[j];
    perRun(jrow, `${jointNames[j]} rate (rad/s)`, 'rad/s', (r) => r.u[j], [dashed('lower', '#888'), dashed('upper', '#888')], [rlo, rhi], { hooks, width: half, height: 190 });
  }

  const wallBudget = data.solve_budget_ms > 0;
  const st = section('Solve times', wallBudget
    ? `Each optimisation of the RMPC (ms); dashed: the budget of ${data.solve_budget_ms} ms, above which the plan is not used (a fallback).`
    : `Each optimisation of the RMPC (ms, this machine's wall time). The budget is ${data.solve_budget_iterations} Ipopt iterations, not a time, so that a run does not depend on the machine; a solve over it falls back.`);
  perRun(st, 'solve time', 'ms', (r) => r.solve_ms, wallBudget ? [dashed('budget', '#d62728')] : [], wallBudget ? [data.solve_budget_ms] : [], {
    hooks, seriesOpts: (i) => ({ paths: () => null, points: { show: true, size: 4, fill: runColors[i] } }) });
}

page();
window.rmpcReport = { replay, charts: () => charts.length, ready: true };
