// throwkit viewer page script (core/apps/viewer/page/viewer.js): draws the scene JSON that
// `throwkit view` inlines (layout: core/apps/viewer/src/viewer.cpp) with three.js. z is up, SI
// units, the plan's clock. URL parameters: t=SECONDS shows that time, paused; play=1 starts
// playing; w=PIXELS&h=PIXELS fixes the canvas size (default: the window). After every drawn frame #tk-report holds a JSON summary (errors, time, and each
// item's on-screen box) that tests/viewer reads back.
(function () {
  'use strict';
  const T = window.THREE;
  const S = JSON.parse(document.getElementById('tk-scene').textContent);
  const params = new URLSearchParams(window.location.search);

  const COLORS = {
    robot: 0xff8c1a, simRobot: 0x20b2aa, mount: 0x9a9a9a, box: 0x2060e0, object: 0xe01010,
    simObject: 0xc020c0, tool: 0x404040, flight: 0x10a010, release: 0xffd000, spread: 0x106010,
    simPath: 0xc020c0, basePath: 0x9467bd
  };
  const hex = (c) => '#' + c.toString(16).padStart(6, '0');

  // ---- renderer, camera, lights
  const host = document.getElementById('tk-canvas');
  const fixedW = parseInt(params.get('w'), 10), fixedH = parseInt(params.get('h'), 10);
  const fixed = fixedW > 0 && fixedH > 0;
  const width = () => (fixed ? fixedW : window.innerWidth), height = () => (fixed ? fixedH : window.innerHeight);
  const renderer = new T.WebGLRenderer({antialias: true, preserveDrawingBuffer: true});
  renderer.setPixelRatio(window.devicePixelRatio || 1);
  renderer.setSize(width(), height());
  renderer.setClearColor(0xf4f4f4);
  host.appendChild(renderer.domElement);
  const scene = new T.Scene();
  const camera = new T.PerspectiveCamera(45, width() / height(), 0.01, 100);
  camera.up.set(0, 0, 1);
  scene.add(new T.AmbientLight(0xffffff, 1.6));
  const sun = new T.DirectionalLight(0xffffff, 1.4);
  sun.position.set(1, -2, 4);
  scene.add(sun);

  const v3 = (a) => new T.Vector3(a[0], a[1], a[2]);
  const mat = (color, opacity) => new T.MeshLambertMaterial(
      opacity === undefined ? {color} : {color, transparent: true, opacity, depthWrite: false});
  function line(points, color, dashed) {
    const g = new T.BufferGeometry().setFromPoints(points.map(v3));
    const m = dashed ? new T.LineDashedMaterial({color, dashSize: 0.03, gapSize: 0.02})
                     : new T.LineBasicMaterial({color});
    const l = new T.Line(g, m);
    if (dashed) l.computeLineDistances();
    return l;
  }

  // ---- static world: floor grid, mounting surface, target box
  const floor = new T.GridHelper(6, 30, 0xbbbbbb, 0xdddddd);
  floor.rotation.x = Math.PI / 2;
  floor.position.z = S.floor_z;
  scene.add(floor);
  const mount = new T.Group();
  if (S.mount.type === 'box') {
    const m = new T.Mesh(new T.BoxGeometry(...S.mount.size), mat(COLORS.mount));
    m.position.copy(v3(S.mount.center));
    mount.add(m);
  } else {
    const h = S.mount.height - S.floor_z;
    const m = new T.Mesh(new T.BoxGeometry(0.6, 0.6, Math.max(h, 0.01)), mat(COLORS.mount));
    m.position.set(0, 0, S.mount.height - Math.max(h, 0.01) / 2);
    mount.add(m);
  }
  scene.add(mount);

  function targetBox(b, color, opacity) {
    const g = new T.Group();
    const L = b.size[0], W = b.size[1], D = b.depth, t = 0.01;
    const parts = [[[t, W + 2 * t, D], [L / 2 + t / 2, 0, -D / 2]], [[t, W + 2 * t, D], [-L / 2 - t / 2, 0, -D / 2]],
                   [[L, t, D], [0, W / 2 + t / 2, -D / 2]], [[L, t, D], [0, -W / 2 - t / 2, -D / 2]],
                   [[L + 2 * t, W + 2 * t, t], [0, 0, -D - t / 2]]];
    for (const [size, pos] of parts) {
      const m = new T.Mesh(new T.BoxGeometry(...size), mat(color, opacity));
      m.position.copy(v3(pos));
      g.add(m);
    }
    g.position.copy(v3(b.center));
    g.rotation.z = b.yaw;
    return g;
  }
  const box = targetBox(S.box, COLORS.box);
  scene.add(box);
  let simBox = null;
  if (S.sim) {
    const b = S.sim.box, c = S.box.center;
    const moved = Math.hypot(b.center[0] - c[0], b.center[1] - c[1], b.center[2] - c[2]) > 1e-4;
    if (moved) { simBox = targetBox(b, COLORS.simRobot, 0.45); scene.add(simBox); }
  }

  // ---- robots: the collision shapes, one group per body, posed per sample
  function shapeMesh(s, material, coarse) {
    let g;
    const n = coarse ? 10 : 20;
    if (s.type === 'sphere') g = new T.SphereGeometry(s.radius, n, coarse ? 6 : 14);
    else if (s.type === 'box') g = new T.BoxGeometry(s.size[0], s.size[1], s.size[2]);
    else { g = new T.CylinderGeometry(s.radius, s.radius, s.length, n, 1, coarse); g.rotateX(Math.PI / 2); }  // along z
    const m = new T.Mesh(g, material);
    m.position.copy(v3(s.pos));
    m.quaternion.set(s.quat[0], s.quat[1], s.quat[2], s.quat[3]);
    return m;
  }
  // wire: the simulated robot, drawn as a wireframe over the planned one.
  function makeRobot(color, wire) {
    const material = wire ? new T.MeshBasicMaterial({color, wireframe: true, transparent: true, opacity: 0.7})
                          : mat(color);
    const root = new T.Group();
    const base = new T.Group();  // moves with the mobile base
    root.add(base);
    const bodies = [];
    for (let b = 0; b < S.robot.bodies; ++b) { const g = new T.Group(); bodies.push(g); root.add(g); }
    for (const s of S.robot.shapes) (s.body < 0 ? base : bodies[s.body]).add(shapeMesh(s, material, wire));
    if (S.robot.chassis) {
      const c = new T.Mesh(new T.BoxGeometry(...S.robot.chassis.size), material);
      c.position.copy(v3(S.robot.chassis.pos));
      base.add(c);
    }
    return {root, base, bodies};
  }
  function poseRobot(r, track, k) {
    const p = track.poses[k];
    for (let b = 0; b < r.bodies.length; ++b) {
      const o = 7 * b;
      r.bodies[b].position.set(p[o], p[o + 1], p[o + 2]);
      r.bodies[b].quaternion.set(p[o + 3], p[o + 4], p[o + 5], p[o + 6]);
    }
    r.base.position.set(track.base[k][0], track.base[k][1], 0);
  }
  const robot = makeRobot(COLORS.robot);
  scene.add(robot.root);
  if (S.robot.chassis) {
    robot.base.add(mount);  // on a mobile base the mounting surface is its chassis
    scene.add(line(S.plan.base.map((b) => [b[0], b[1], S.floor_z + 0.003]), COLORS.basePath));  // its path on the floor
  }
  const simRobot = S.sim ? makeRobot(COLORS.simRobot, true) : null;
  if (simRobot) scene.add(simRobot.root);

  // ---- object, paths, release point, landing spread
  function objectMesh(color, opacity) {
    const s = S.object.size;
    const g = S.object.shape === 'sphere' ? new T.SphereGeometry(s[0] / 2, 24, 16) : new T.BoxGeometry(s[0], s[1], s[2]);
    return new T.Mesh(g, mat(color, opacity));
  }
  const P = S.plan;
  const object = objectMesh(COLORS.object);
  scene.add(object);
  const toolPath = line(P.tool, COLORS.tool);
  scene.add(toolPath);
  const flight = P.flight.p.length > 1 ? line(P.flight.p, COLORS.flight) : new T.Group();
  scene.add(flight);
  const release = new T.Mesh(new T.SphereGeometry(0.012, 16, 10), new T.MeshBasicMaterial({color: COLORS.release}));
  release.position.copy(v3(P.release.position));
  scene.add(release);
  const spread = new T.Group();
  for (const p of P.spread.landings) {
    const m = new T.Mesh(new T.SphereGeometry(0.006, 10, 8), new T.MeshBasicMaterial({color: COLORS.spread}));
    m.position.copy(v3(p));
    spread.add(m);
  }
  for (const a of P.spread.arcs) if (a.length > 1) spread.add(line(a, COLORS.flight, true));
  scene.add(spread);
  let simObject = null, simPath = null;
  if (S.sim) {
    simObject = objectMesh(COLORS.simObject, 0.85);
    scene.add(simObject);
    const pts = S.sim.object.filter((_, k) => S.sim.released[k]);
    if (pts.length > 1) { simPath = line(pts, COLORS.simPath); scene.add(simPath); }
  }

  // ---- time
  const dur = S.duration;
  function sampleIndex(track, t) {
    const n = track.t.length, t0 = track.t[0], dt = n > 1 ? track.t[1] - track.t[0] : 1;
    return Math.max(0, Math.min(n - 1, Math.round((t - t0) / dt)));
  }
  function interp(ts, ps, t) {
    if (t <= ts[0]) return v3(ps[0]);
    if (t >= ts[ts.length - 1]) return v3(ps[ps.length - 1]);
    let lo = 0, hi = ts.length - 1;
    while (hi - lo > 1) { const mid = (lo + hi) >> 1; if (ts[mid] <= t) lo = mid; else hi = mid; }
    const f = (t - ts[lo]) / Math.max(ts[hi] - ts[lo], 1e-12);
    return v3(ps[lo]).lerp(v3(ps[hi]), f);
  }
  function planObject(t) {
    if (t < P.release.time || P.flight.t.length < 2) return interp(P.sample_t, P.held, Math.min(t, P.release.time));
    return interp(P.flight.t, P.flight.p, t);
  }
  let time = 0;
  function setTime(t) {
    time = Math.max(0, Math.min(dur, t));
    poseRobot(robot, P, sampleIndex(P, time));
    object.position.copy(planObject(time));
    if (S.sim) {
      const k = sampleIndex(S.sim, time);
      poseRobot(simRobot, S.sim, k);
      simObject.position.copy(v3(S.sim.object[k]));
      const q = S.sim.object_quat[k];
      simObject.quaternion.set(q[0], q[1], q[2], q[3]);
    }
    slider.value = String(time);
    timeLabel.textContent = 't = ' + time.toFixed(3) + ' s';
  }

  // ---- camera: across the throwing plane, slightly from above, framing the whole throw (robot
  // base, tool path, flight, box); the scene sits left of centre, clear of the legend panel.
  const c = S.box.center;
  const dir = new T.Vector3(c[0], c[1], 0);
  if (dir.length() < 1e-6) dir.set(1, 0, 0);
  dir.normalize();
  const perp = new T.Vector3(-dir.y, dir.x, 0);
  const pts = [[0, 0, 0], c, ...P.tool, ...P.flight.p];
  const L = S.box.size[0] / 2, Wd = S.box.size[1] / 2;
  for (const [u, v] of [[L, Wd], [-L, Wd], [L, -Wd], [-L, -Wd]]) pts.push([c[0] + u, c[1] + v, c[2] - S.box.depth]);
  const bounds = new T.Box3().setFromPoints(pts.map(v3));
  const sphere = bounds.getBoundingSphere(new T.Sphere());
  const target = sphere.center.clone();
  const dist = 0.95 * Math.max(sphere.radius, 0.5) / Math.sin((camera.fov / 2) * Math.PI / 180);
  const view = perp.clone().multiplyScalar(-Math.cos(0.45)).addScaledVector(dir, -0.35)
      .add(new T.Vector3(0, 0, Math.sin(0.45))).normalize();
  camera.position.copy(target).addScaledVector(view, dist);
  camera.setViewOffset(width(), height(), 0.12 * width(), 0, width(), height());  // shift the scene left
  const controls = new T.OrbitControls(camera, renderer.domElement);
  controls.target.copy(target);
  controls.update();

  // ---- legend and info
  document.getElementById('tk-title').textContent = S.title;
  const legend = [[COLORS.robot, 'robot (planned, collision shapes)'], [COLORS.box, 'target box'],
                  [COLORS.object, 'object (predicted)'], [COLORS.tool, 'tool path'], [COLORS.flight, 'predicted flight'],
                  [COLORS.release, 'release point'], [COLORS.spread, 'landings over the delay window'],
                  [COLORS.mount, 'mounting surface']];
  if (S.robot.chassis) legend.push([COLORS.basePath, 'mobile base path (on the floor)']);
  if (S.sim) legend.push([COLORS.simRobot, 'robot (simulated, wireframe)'], [COLORS.simObject, 'object (simulated)']);
  document.getElementById('tk-legend').innerHTML = legend.map(
      ([col, name]) => '<div><span class="tk-sw" style="background:' + hex(col) + '"></span>' + name + '</div>').join('');
  const fmt = (a) => '(' + a.map((x) => x.toFixed(3)).join(', ') + ')';
  let info = 'release t = ' + P.release.time.toFixed(3) + ' s at ' + fmt(P.release.position) + ' m; target ' +
             fmt(S.box.center) + ' m; predicted landing ' + fmt(P.landing) + ' m';
  if (S.sim) {
    const o = S.sim.outcome;
    info += '<br>simulated: ' + (o.in_box ? 'in the box' : 'missed') + ', landing ' + fmt(o.landing) +
            ' m, error ' + (100 * o.landing_error).toFixed(1) + ' cm' + (o.reason ? ' (' + o.reason + ')' : '');
  }
  document.getElementById('tk-info').innerHTML = info;

  // ---- controls
  const slider = document.getElementById('tk-slider');
  const timeLabel = document.getElementById('tk-time');
  const playButton = document.getElementById('tk-play');
  const speed = document.getElementById('tk-speed');
  slider.max = String(dur);
  let playing = false, last = 0;
  function setPlaying(p) { playing = p; playButton.textContent = p ? 'Pause' : 'Play'; last = performance.now(); }
  playButton.addEventListener('click', () => { if (!playing && time >= dur) setTime(0); setPlaying(!playing); });
  slider.addEventListener('input', () => { setPlaying(false); setTime(parseFloat(slider.value)); draw(); });
  controls.addEventListener('change', draw);
  window.addEventListener('resize', () => {
    if (fixed) return;
    camera.aspect = width() / height();
    camera.setViewOffset(width(), height(), 0.12 * width(), 0, width(), height());
    renderer.setSize(width(), height());
    draw();
  });

  // ---- report: each item's box on screen (CSS pixels), for the tests
  function screenBox(obj) {
    const b = new T.Box3().setFromObject(obj);
    if (b.isEmpty()) return null;
    const w = width(), h = height();
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (let i = 0; i < 8; ++i) {
      const p = new T.Vector3(i & 1 ? b.max.x : b.min.x, i & 2 ? b.max.y : b.min.y, i & 4 ? b.max.z : b.min.z).project(camera);
      const x = (p.x + 1) / 2 * w, y = (1 - p.y) / 2 * h;
      x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    }
    return [Math.round(x0), Math.round(y0), Math.round(x1), Math.round(y1)];
  }
  function report() {
    const items = {robot, box, object, flight, toolPath, mount, release};
    const r = {ok: window.tkErrors.length === 0, errors: window.tkErrors, t: time, duration: dur,
               width: width(), height: height(), renderer: 'three.js r' + T.REVISION,
               colors: {}, items: {}, counts: {robot_meshes: 0, spread_landings: P.spread.landings.length}};
    if (S.sim) { items.simRobot = simRobot.root; items.simObject = simObject; }
    for (const [k, o] of Object.entries(items)) r.items[k] = screenBox(o.root || o);
    for (const [k, col] of Object.entries(COLORS)) r.colors[k] = hex(col);
    robot.root.traverse((o) => { if (o.isMesh) r.counts.robot_meshes++; });
    const gl = renderer.getContext();
    r.webgl = gl.getParameter(gl.VERSION);
    document.getElementById('tk-report').textContent = JSON.stringify(r);
  }
  function draw() { renderer.render(scene, camera); report(); }

  function frame(now) {
    if (playing) {
      const dt = (now - last) / 1000 * parseFloat(speed.value);
      last = now;
      setTime(time + dt);
      if (time >= dur) setPlaying(false);
      draw();
    }
    requestAnimationFrame(frame);
  }
  const t0 = parseFloat(params.get('t'));
  setTime(Number.isFinite(t0) ? t0 : 0);
  draw();
  if (params.get('play') === '1') setPlaying(true);
  requestAnimationFrame(frame);
  window.tkScene = {scene, camera, setTime, draw};
})();
