// piano playground: the page's views. Every number shown comes from the server's JSON
// API (piano serve), which runs the library's algorithms; this file only draws and plays
// back the traces the API returns.
"use strict";

// ---------- shared helpers ----------

const $ = (id) => document.getElementById(id);

async function api(path, body) {
  const opts = body === undefined ? {} : {
    method: "POST",
    headers: { "content-type": "application/json" },
    body: JSON.stringify(body),
  };
  const res = await fetch(path, opts);
  const text = await res.text();
  let data;
  try { data = JSON.parse(text); } catch (_) { data = text; }
  if (!res.ok) throw new Error((data && data.error) || `HTTP ${res.status}`);
  return data;
}

// POSTs `body` to a streaming endpoint: `progress` events go to `onProgress`, the
// `result` event's JSON is returned, an `error` event is thrown. Aborting `signal` closes
// the stream, and the server cancels the job.
async function apiStream(path, body, onProgress, signal) {
  const res = await fetch(path, {
    method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body), signal,
  });
  if (!res.ok) {
    const text = await res.text();
    let data = null;
    try { data = JSON.parse(text); } catch (_) { /* not JSON */ }
    throw new Error((data && data.error) || `HTTP ${res.status}`);
  }
  const reader = res.body.getReader(), decoder = new TextDecoder();
  let buf = "";
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buf += decoder.decode(value, { stream: true });
    let end;
    while ((end = buf.indexOf("\n\n")) >= 0) {
      const block = buf.slice(0, end);
      buf = buf.slice(end + 2);
      let name = "", data = "";
      for (const line of block.split("\n")) {
        if (line.startsWith("event:")) name = line.slice(6).trim();
        else if (line.startsWith("data:")) data += line.slice(5).trim();
      }
      if (name === "progress") onProgress(JSON.parse(data));
      else if (name === "result") { reader.cancel(); return JSON.parse(data); }
      else if (name === "error") throw new Error(JSON.parse(data).error);
    }
  }
  throw new Error("the stream ended without a result");
}

const fmt = (v, d = 4) => (v === null || v === undefined) ? "none" : Number(v).toFixed(d);

// A player: play, pause, step, speed and reset over `total()` frames; `draw(frame)`
// shows a frame. The frame count of the last run is in data-frames of the player box.
function makePlayer(name, draw) {
  const box = document.querySelector(`.player[data-for="${name}"]`);
  box.innerHTML = `
    <button data-act="play">Play</button>
    <button data-act="pause">Pause</button>
    <button data-act="step">Step</button>
    <button data-act="reset">Reset</button>
    <label>speed <input data-act="speed" type="range" min="0" max="6" value="3"></label>
    <span class="frame"></span>`;
  const p = { frame: 0, total: 0, timer: null, box };
  const speed = () => [1, 2, 5, 20, 60, 200, 1000][box.querySelector('[data-act="speed"]').value];
  const show = () => {
    box.querySelector(".frame").textContent = `${p.frame} / ${p.total}`;
    box.dataset.frame = p.frame;
    box.dataset.frames = p.total;
    draw(p.frame);
  };
  p.pause = () => { if (p.timer) clearInterval(p.timer); p.timer = null; };
  p.play = () => {
    p.pause();
    if (p.frame >= p.total) p.frame = 0;
    p.timer = setInterval(() => {
      p.frame = Math.min(p.total, p.frame + speed());
      show();
      if (p.frame >= p.total) p.pause();
    }, 30);
  };
  p.load = (total, autoplay = true) => { p.pause(); p.total = total; p.frame = 0; show(); if (autoplay) p.play(); };
  p.end = () => { p.pause(); p.frame = p.total; show(); };
  p.redraw = show;
  box.addEventListener("click", (e) => {
    const act = e.target.dataset.act;
    if (act === "play") p.play();
    if (act === "pause") p.pause();
    if (act === "step") { p.pause(); p.frame = Math.min(p.total, p.frame + 1); show(); }
    if (act === "reset") { p.pause(); p.frame = 0; show(); }
  });
  return p;
}

// A world-to-canvas transform with y up: world box [x0, x1] × [y0, y1].
function view(canvas, x0, y0, x1, y1) {
  const sx = canvas.width / (x1 - x0), sy = canvas.height / (y1 - y0);
  return {
    px: (x, y) => [(x - x0) * sx, canvas.height - (y - y0) * sy],
    world: (cx, cy) => [x0 + cx / sx, y0 + (canvas.height - cy) / sy],
    scale: sx,
  };
}

function mousePos(canvas, e) {
  const r = canvas.getBoundingClientRect();
  return [(e.clientX - r.left) * canvas.width / r.width, (e.clientY - r.top) * canvas.height / r.height];
}

// ---------- tabs ----------

function showView(name) {
  for (const v of document.querySelectorAll(".view")) v.classList.toggle("active", v.id === `view-${name}`);
  for (const a of document.querySelectorAll("#tabs a")) a.classList.toggle("active", a.dataset.view === name);
}
window.addEventListener("hashchange", () => showView(location.hash.slice(1) || "grid"));

// ---------- grid search ----------

const grid = { w: 40, h: 30, blocked: null, start: [3, 15], goal: [36, 15], result: null, edits: [] };

function gridNew(w, h) {
  grid.w = w; grid.h = h; grid.blocked = new Uint8Array(w * h); grid.result = null; grid.edits = [];
}

// Whether cell (x, y) is blocked on the true map at D* Lite's step `frame`: the painted
// map, then the edits made while driving, in order, up to that step.
function gridBlockedAt(x, y, frame) {
  let b = grid.blocked[y * grid.w + x] === 1;
  for (const e of grid.edits) if (e.step <= frame && e.cell[0] === x && e.cell[1] === y) b = e.blocked;
  return b;
}

function gridFromMovingAi(text) {
  const lines = text.split(/\r?\n/);
  const h = +lines.find((l) => l.startsWith("height")).split(/\s+/)[1];
  const w = +lines.find((l) => l.startsWith("width")).split(/\s+/)[1];
  const at = lines.findIndex((l) => l.trim() === "map") + 1;
  gridNew(w, h);
  for (let y = 0; y < h; y++) {
    const row = lines[at + y] || "";
    for (let x = 0; x < w; x++) grid.blocked[y * w + x] = ".G".includes(row[x] || "@") ? 0 : 1;
  }
}

function gridToMovingAi() {
  let s = `type octile\nheight ${grid.h}\nwidth ${grid.w}\nmap\n`;
  for (let y = 0; y < grid.h; y++) {
    let row = "";
    for (let x = 0; x < grid.w; x++) row += grid.blocked[y * grid.w + x] ? "@" : ".";
    s += row + "\n";
  }
  return s;
}

function gridCell(canvas) {
  return Math.min(canvas.width / grid.w, canvas.height / grid.h);
}

function gridDraw(frame) {
  const c = $("grid-canvas"), g = c.getContext("2d"), s = gridCell(c);
  g.clearRect(0, 0, c.width, c.height);
  g.fillStyle = "#fff"; g.fillRect(0, 0, grid.w * s, grid.h * s);
  const r = grid.result;
  if (r) {
    const order = r.order;
    const n = Math.min(frame, order.length);
    for (let i = 0; i < n; i++) {
      const [x, y] = order[i];
      g.fillStyle = i === n - 1 ? "#f28e2b" : "#bcd7ee";
      g.fillRect(x * s, y * s, s, s);
    }
  }
  g.fillStyle = "#444";
  for (let y = 0; y < grid.h; y++) for (let x = 0; x < grid.w; x++) {
    if (grid.blocked[y * grid.w + x]) g.fillRect(x * s, y * s, s, s);
  }
  const drivingEdits = r && r.algorithm === "dstar-lite" ? grid.edits : [];
  for (const e of drivingEdits) {
    if (e.step > frame) continue;
    const [x, y] = e.cell, b = gridBlockedAt(x, y, frame);
    g.fillStyle = b ? "#8c2d04" : "#fff"; g.fillRect(x * s, y * s, s, s);
  }
  if (r && r.algorithm === "dstar-lite") {
    // The plan the robot holds at this step: the last repair at or before it.
    let k = -1;
    r.replans.forEach((p, i) => { if (p.step <= frame) k = i; });
    if (k >= 0 && r.replans[k].plan.length > 1) {
      const at = Math.min(frame, r.path.length - 1) - r.replans[k].step;
      const rest = r.replans[k].plan.slice(Math.max(0, at));
      g.strokeStyle = "#7b3294"; g.setLineDash([s / 2, s / 3]); g.lineWidth = Math.max(1.5, s / 5); g.beginPath();
      rest.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, (x + 0.5) * s, (y + 0.5) * s));
      g.stroke(); g.setLineDash([]);
    }
    const done = r.replans.filter((p) => p.step <= frame);
    $("grid-repairs").textContent = `${done.length} of ${r.replans.length} (${done.reduce((a, p) => a + p.expansions, 0)} expansions)`;
    const sensor = +$("grid-sensor").value, here = r.path[Math.min(frame, r.path.length - 1)];
    g.strokeStyle = "#7b329466"; g.lineWidth = 1;
    g.strokeRect((here[0] - sensor) * s, (here[1] - sensor) * s, (2 * sensor + 1) * s, (2 * sensor + 1) * s);
  } else $("grid-repairs").textContent = "–";
  $("grid-edits").textContent = drivingEdits.length ? `${drivingEdits.length} (${r.edits_applied} changed the map)` : "–";
  if (r && r.path.length > 1) {
    // A*-like searches: the path once every expansion is shown; D* Lite: the robot drives.
    const drive = r.algorithm === "dstar-lite";
    const upto = drive ? Math.min(frame + 1, r.path.length) : (frame >= r.order.length ? r.path.length : 0);
    if (upto > 1) {
      g.strokeStyle = "#2166ac"; g.lineWidth = Math.max(2, s / 3); g.beginPath();
      r.path.slice(0, upto).forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, (x + 0.5) * s, (y + 0.5) * s));
      g.stroke();
    }
    if (drive && upto >= 1) {
      const [x, y] = r.path[upto - 1];
      g.fillStyle = "#7b3294"; g.beginPath(); g.arc((x + 0.5) * s, (y + 0.5) * s, s * 0.6, 0, 7); g.fill();
    }
  }
  for (const [cell, col] of [[grid.start, "#1a9850"], [grid.goal, "#d73027"]]) {
    g.fillStyle = col; g.beginPath(); g.arc((cell[0] + 0.5) * s, (cell[1] + 0.5) * s, Math.max(3, s * 0.45), 0, 7); g.fill();
  }
  $("grid-start").textContent = grid.start.join(",");
  $("grid-goal").textContent = grid.goal.join(",");
}

const gridPlayer = makePlayer("grid", gridDraw);

// The grid request of the page's world; D* Lite's carries the edits made while driving.
function gridRequest() {
  const body = {
    map: gridToMovingAi(), start: grid.start, goal: grid.goal, algo: $("grid-algo").value,
    weight: +$("grid-weight").value, four: $("grid-four").checked, sensor: +$("grid-sensor").value,
  };
  if (body.algo === "dstar-lite" && grid.edits.length) body.edits = grid.edits;
  return body;
}

// The map changed under D* Lite's robot at the frame shown: plan again with the edits
// and go on from the same step (the robot's moves up to it are the same).
let gridReplanning = null;
async function gridEditWhileDriving() {
  // Edits made while a request is out are sent with the next one.
  if (gridReplanning) { gridReplanning.again = true; return; }
  const frame = gridPlayer.frame, playing = gridPlayer.timer !== null;
  gridPlayer.pause();
  gridReplanning = { again: true };
  try {
    while (gridReplanning.again) {
      gridReplanning.again = false;
      const r = await api("/api/grid", gridRequest());
      gridShow(r);
      gridPlayer.total = r.path.length;
      gridPlayer.frame = Math.min(frame, r.path.length);
      gridPlayer.redraw();
    }
  } catch (e) { $("grid-error").textContent = e.message; }
  gridReplanning = null;
  if (playing) gridPlayer.play();
}

function gridShow(r) {
  grid.result = r;
  $("grid-length").textContent = fmt(r.length, 6);
  $("grid-expansions").textContent = r.expansions;
  $("grid-time").textContent = `${(r.search_time_s * 1000).toFixed(2)} ms`;
  $("grid-shown").textContent = r.algorithm === "dstar-lite" ? `robot path (${r.replans.length} replans)` : "expansion order";
}

async function gridRun() {
  $("grid-error").textContent = "";
  // A new run drives on the painted map: edits belong to the drive they were made in.
  grid.edits = [];
  const body = gridRequest();
  try {
    const r = await api("/api/grid", body);
    gridShow(r);
    gridPlayer.load(r.algorithm === "dstar-lite" ? r.path.length : r.order.length);
  } catch (e) {
    $("grid-error").textContent = e.message;
  }
}

function gridMouse() {
  const c = $("grid-canvas");
  let mode = null;
  const cellAt = (e) => {
    const [mx, my] = mousePos(c, e), s = gridCell(c);
    const x = Math.floor(mx / s), y = Math.floor(my / s);
    return x >= 0 && y >= 0 && x < grid.w && y < grid.h ? [x, y] : null;
  };
  const apply = (e) => {
    const cell = cellAt(e);
    if (!cell) return;
    const r = grid.result;
    if (r && r.algorithm === "dstar-lite" && (mode === "paint" || mode === "erase") && gridPlayer.frame > 0 && gridPlayer.frame < gridPlayer.total) {
      // Driving: the true map changes now, at the robot's current step.
      const step = gridPlayer.frame, blocked = mode === "paint";
      const robot = r.path[Math.min(step, r.path.length - 1)];
      const same = (a) => a[0] === cell[0] && a[1] === cell[1];
      if (same(robot) || same(grid.goal) || gridBlockedAt(cell[0], cell[1], step) === blocked) return;
      grid.edits.push({ step, cell, blocked });
      gridEditWhileDriving();
      return;
    }
    if (mode === "start" || mode === "goal") {
      if (!grid.blocked[cell[1] * grid.w + cell[0]]) grid[mode] = cell;
    } else {
      const same = (a) => a[0] === cell[0] && a[1] === cell[1];
      if (!same(grid.start) && !same(grid.goal)) grid.blocked[cell[1] * grid.w + cell[0]] = mode === "erase" ? 0 : 1;
    }
    grid.result = null; grid.edits = []; gridPlayer.load(0, false);
  };
  c.addEventListener("pointerdown", (e) => {
    const cell = cellAt(e);
    if (!cell) return;
    const same = (a) => a[0] === cell[0] && a[1] === cell[1];
    mode = same(grid.start) ? "start" : same(grid.goal) ? "goal" : e.shiftKey ? "erase" : "paint";
    apply(e);
  });
  c.addEventListener("pointermove", (e) => { if (mode) apply(e); });
  window.addEventListener("pointerup", () => { mode = null; });
}

async function gridInit() {
  gridNew(40, 30);
  for (let y = 5; y < 25; y++) grid.blocked[y * grid.w + 20] = 1;
  gridMouse();
  $("grid-run").onclick = gridRun;
  $("grid-clear").onclick = () => { grid.blocked.fill(0); grid.result = null; grid.edits = []; gridPlayer.load(0, false); };
  $("grid-map").onchange = async () => {
    const name = $("grid-map").value;
    if (!name) { gridNew(40, 30); grid.start = [3, 15]; grid.goal = [36, 15]; }
    else {
      gridFromMovingAi(await api(`/api/maps/${name}`));
      // First and last free cells as start and goal.
      const free = [];
      for (let i = 0; i < grid.w * grid.h; i++) if (!grid.blocked[i]) free.push(i);
      grid.start = [free[0] % grid.w, Math.floor(free[0] / grid.w)];
      const last = free[free.length - 1];
      grid.goal = [last % grid.w, Math.floor(last / grid.w)];
    }
    gridPlayer.load(0, false);
  };
  try {
    for (const m of await api("/api/maps")) {
      const o = document.createElement("option");
      o.value = m.name; o.textContent = `${m.file} (${m.width} × ${m.height})`;
      $("grid-map").appendChild(o);
    }
  } catch (e) { $("grid-error").textContent = e.message; }
  gridPlayer.load(0, false);
}

// ---------- sampling planners in the plane ----------

const plane = {
  bounds: [0, 0, 10, 10],
  polygons: [
    [[3, 0], [4, 0], [4, 6.5], [3, 6.5]],
    [[6, 3.5], [7, 3.5], [7, 10], [6, 10]],
  ],
  draft: [],
  start: [1, 1],
  goal: [9, 9],
  result: null,
  samples: null,
  live: [],
  liveTime: 0,
};

function planScene() {
  const r = +$("plan-radius").value;
  return {
    name: "playground",
    space: "R2",
    bounds: { min: plane.bounds.slice(0, 2), max: plane.bounds.slice(2) },
    robot: r > 0 ? { type: "disc", radius: r } : { type: "point" },
    obstacles: plane.polygons.map((p) => ({ type: "polygon", vertices: p })),
    start: plane.start,
    goal: plane.goal,
  };
}

function planDraw(frame) {
  const c = $("plan-canvas"), g = c.getContext("2d"), v = view(c, ...plane.bounds);
  g.clearRect(0, 0, c.width, c.height);
  g.fillStyle = "#555";
  for (const p of plane.polygons) {
    g.beginPath(); p.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.closePath(); g.fill();
  }
  if (plane.draft.length) {
    g.strokeStyle = "#555"; g.beginPath();
    plane.draft.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.stroke();
    for (const [x, y] of plane.draft) { g.fillStyle = "#555"; g.fillRect(...v.px(x, y).map((u) => u - 2), 4, 4); }
  }
  const r = plane.result;
  if (r) {
    const st = r.graph.states, n = Math.min(frame, st.length);
    const colors = ["#4e79a7", "#e15759", "#59a14f", "#b07aa1", "#f28e2b"];
    g.lineWidth = 1;
    for (const [a, b] of r.graph.edges) {
      if (Math.max(a, b) >= n) continue;
      g.strokeStyle = colors[(r.graph.labels[b] || 0) % colors.length] + "99";
      g.beginPath(); g.moveTo(...v.px(...st[a])); g.lineTo(...v.px(...st[b])); g.stroke();
    }
    for (let i = 0; i < n; i++) {
      g.fillStyle = colors[(r.graph.labels[i] || 0) % colors.length];
      const [x, y] = v.px(...st[i]); g.fillRect(x - 1.5, y - 1.5, 3, 3);
    }
    if (r.path && frame >= st.length) {
      g.strokeStyle = "#ff7f0e"; g.lineWidth = 3; g.beginPath();
      r.path.forEach((q, i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(q[0], q[1]))); g.stroke();
    }
  }
  const rad = Math.max(5, +$("plan-radius").value * v.scale);
  for (const [q, col] of [[plane.start, "#1a9850"], [plane.goal, "#d73027"]]) {
    g.fillStyle = col; g.beginPath(); g.arc(...v.px(...q), rad, 0, 7); g.fill();
  }
  if (plane.samples) {
    const col = { uniform: "#1f77b4", gaussian: "#d62728", bridge_test: "#9467bd", obstacle_based: "#8c564b", max_clearance: "#17becf" };
    g.fillStyle = col[plane.samples.sampler] || "#000";
    for (const [x, y] of plane.samples.points) { const [px, py] = v.px(x, y); g.beginPath(); g.arc(px, py, 2.2, 0, 7); g.fill(); }
  }
  planCostPlot();
}

// The best cost over time: the live reports while the planner runs (each at the time
// it was read), then the finished run's exact history.
function planCostPlot() {
  const c = $("plan-cost"), g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  const r = plane.result;
  const pts = r ? r.cost_history : plane.live;
  const until = r ? r.time_s : plane.liveTime;
  g.font = "11px sans-serif";
  if (!pts || !pts.length) {
    g.fillStyle = "#888";
    g.fillText(r ? "no cost improvements recorded (one solution, or none)" : plane.running ? "waiting for a first solution" : "run a planner", 10, 20);
    return;
  }
  const costs = pts.map((p) => p[1]), hi = Math.max(...costs), lo = Math.min(...costs);
  const maxT = Math.max(until || 0, pts[pts.length - 1][0], 1e-6);
  const X = (t) => 40 + (c.width - 50) * t / maxT, Y = (v) => c.height - 20 - (c.height - 40) * (hi === lo ? 0.5 : (v - lo) / (hi - lo));
  g.strokeStyle = "#4e79a7"; g.lineWidth = 2; g.beginPath();
  pts.forEach(([t, v], i) => {
    if (i === 0) g.moveTo(X(t), Y(v)); else g.lineTo(X(t), Y(pts[i - 1][1])), g.lineTo(X(t), Y(v));
  });
  g.lineTo(X(maxT), Y(pts[pts.length - 1][1]));
  g.stroke();
  g.fillStyle = "#333";
  g.fillText(hi.toFixed(3), 0, 14); g.fillText(lo.toFixed(3), 0, c.height - 22); g.fillText(`${maxT.toFixed(2)} s`, c.width - 50, c.height - 5);
}

const planPlayer = makePlayer("sampling", planDraw);

async function planRun() {
  $("plan-error").textContent = "";
  if (plane.draft.length >= 3) planClose();
  const params = {};
  if ($("plan-range").value !== "") params.range = +$("plan-range").value;
  const body = {
    scene: planScene(), planner: $("plan-planner").value, seed: +$("plan-seed").value,
    iterations: +$("plan-iterations").value, params,
  };
  if ($("plan-sampler").value) body.sampler = $("plan-sampler").value;
  if (plane.running) plane.running.abort();
  const running = new AbortController();
  plane.running = running;
  $("plan-live").textContent = "starting";
  plane.result = null; plane.live = []; plane.liveTime = 0;
  try {
    const r = await apiStream("/api/plan/stream", body, (p) => {
      plane.live.push(...p.best); plane.liveTime = p.elapsed_s;
      const states = p.graph_states === null ? "" : `, ${p.graph_states} graph states`;
      const best = plane.live.length ? `, best ${plane.live[plane.live.length - 1][1].toFixed(4)}` : "";
      $("plan-live").textContent = `${p.elapsed_s.toFixed(1)} s, ${p.collision_checks} collision checks${states}${best}`;
      planCostPlot();
    }, running.signal);
    $("plan-live").textContent = "done";
    plane.result = r;
    $("plan-solved").textContent = r.solved ? "yes" : `no (${r.status})`;
    $("plan-length").textContent = fmt(r.length, 6);
    $("plan-best").textContent = fmt(r.best_cost, 6);
    $("plan-iters").textContent = r.iterations;
    $("plan-checks").textContent = r.collision_checks;
    $("plan-states").textContent = r.graph_states;
    $("plan-time").textContent = `${(r.time_s * 1000).toFixed(1)} ms`;
    planPlayer.load(r.graph.states.length);
  } catch (e) {
    $("plan-error").textContent = running.signal.aborted ? "cancelled (the server stopped the planner)" : e.message;
    $("plan-live").textContent = running.signal.aborted ? "cancelled" : "failed";
  } finally {
    if (plane.running === running) plane.running = null;
  }
}

function planClose() {
  if (plane.draft.length >= 3) plane.polygons.push(plane.draft);
  plane.draft = []; plane.result = null; plane.samples = null; planPlayer.load(0, false);
}

// The chosen valid-state sampler's draws on this world, as dots.
async function planSamples() {
  $("plan-error").textContent = "";
  if (plane.draft.length >= 3) planClose();
  const sampler = $("plan-sampler").value || "uniform";
  try {
    const r = await api("/api/samples", { scene: planScene(), sampler, count: +$("plan-dot-count").value, seed: +$("plan-seed").value });
    plane.samples = r;
    $("plan-dots").textContent = `${r.sampler}: ${r.returned} of ${r.calls} calls, ${r.collision_checks} checks`;
    planPlayer.redraw();
  } catch (e) { $("plan-error").textContent = e.message; }
}

function planMouse() {
  const c = $("plan-canvas");
  let drag = null;
  const at = (e) => view(c, ...plane.bounds).world(...mousePos(c, e));
  c.addEventListener("pointerdown", (e) => {
    const p = at(e), near = (q) => Math.hypot(q[0] - p[0], q[1] - p[1]) < 0.3;
    if (near(plane.start)) drag = "start";
    else if (near(plane.goal)) drag = "goal";
    else { plane.draft.push([+p[0].toFixed(3), +p[1].toFixed(3)]); plane.result = null; planPlayer.load(0, false); }
  });
  c.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const [x, y] = at(e);
    plane[drag] = [+Math.min(10, Math.max(0, x)).toFixed(3), +Math.min(10, Math.max(0, y)).toFixed(3)];
    plane.result = null; planPlayer.load(0, false);
  });
  c.addEventListener("dblclick", () => { plane.draft.pop(); planClose(); });
  window.addEventListener("pointerup", () => { drag = null; });
}

async function fillPlanners(select, preferred) {
  const wanted = ["rrt", "rrt-connect", "est", "prm", "rrt-star", "informed-rrt-star", "bit-star"];
  try {
    const all = await api("/api/planners");
    const names = all.map((p) => p.name);
    const order = wanted.filter((n) => names.includes(n)).concat(names.filter((n) => !wanted.includes(n)));
    for (const n of order) {
      const o = document.createElement("option");
      o.value = n; o.textContent = n; o.title = (all.find((p) => p.name === n) || {}).doc || "";
      select.appendChild(o);
    }
    select.value = preferred;
  } catch (e) { console.error(e); }
}

async function planInit() {
  planMouse();
  $("plan-run").onclick = planRun;
  $("plan-cancel").onclick = () => { if (plane.running) plane.running.abort(); };
  $("plan-close").onclick = planClose;
  $("plan-samples").onclick = planSamples;
  $("plan-clear").onclick = () => { plane.polygons = []; plane.draft = []; plane.result = null; plane.samples = null; planPlayer.load(0, false); };
  $("plan-radius").onchange = () => planPlayer.redraw();
  await fillPlanners($("plan-planner"), "rrt-connect");
  planPlayer.load(0, false);
}

// ---------- bug algorithms (the sampling view's world) ----------

const bugs = { result: null };

function bugDraw(frame) {
  const c = $("bug-canvas"), g = c.getContext("2d"), v = view(c, ...plane.bounds);
  g.clearRect(0, 0, c.width, c.height);
  g.fillStyle = "#555";
  for (const p of plane.polygons) {
    g.beginPath(); p.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.closePath(); g.fill();
  }
  g.strokeStyle = "#999"; g.setLineDash([4, 4]); g.beginPath();
  g.moveTo(...v.px(...plane.start)); g.lineTo(...v.px(...plane.goal)); g.stroke(); g.setLineDash([]);
  const r = bugs.result;
  if (r) {
    const n = Math.min(frame + 1, r.trace.length);
    g.strokeStyle = "#2166ac"; g.lineWidth = 2; g.beginPath();
    r.trace.slice(0, n).forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.stroke();
    for (const e of r.events) {
      if (e.index >= n || e.kind === "end") continue;
      g.fillStyle = e.kind === "hit" ? "#d73027" : "#1a9850";
      const [x, y] = v.px(...e.at); g.fillRect(x - 4, y - 4, 8, 8);
    }
    const [x, y] = v.px(...r.trace[n - 1]);
    if (r.algorithm === "tangent") {
      g.strokeStyle = "#7b329455"; g.beginPath(); g.arc(x, y, +$("bug-range").value * v.scale, 0, 7); g.stroke();
    }
    g.fillStyle = "#7b3294"; g.beginPath(); g.arc(x, y, 6, 0, 7); g.fill();
  }
  for (const [q, col] of [[plane.start, "#1a9850"], [plane.goal, "#d73027"]]) {
    g.fillStyle = col; g.beginPath(); g.arc(...v.px(...q), 5, 0, 7); g.fill();
  }
}

const bugPlayer = makePlayer("bug", bugDraw);

async function bugRun() {
  $("bug-error").textContent = "";
  const scene = planScene();
  scene.robot = { type: "point" };
  try {
    const r = await api("/api/bug", { scene, algo: $("bug-algo").value, side: $("bug-side").value, range: +$("bug-range").value });
    bugs.result = r;
    $("bug-status").textContent = r.status;
    $("bug-length").textContent = fmt(r.path_length, 6);
    $("bug-distance").textContent = fmt(r.straight_distance, 6);
    $("bug-hits").textContent = r.events.filter((e) => e.kind === "hit").length;
    bugPlayer.load(r.trace.length - 1);
  } catch (e) { $("bug-error").textContent = e.message; }
}

function bugInit() {
  const c = $("bug-canvas");
  let drag = null;
  const at = (e) => view(c, ...plane.bounds).world(...mousePos(c, e));
  c.addEventListener("pointerdown", (e) => {
    const p = at(e), near = (q) => Math.hypot(q[0] - p[0], q[1] - p[1]) < 0.3;
    drag = near(plane.start) ? "start" : near(plane.goal) ? "goal" : null;
  });
  c.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const [x, y] = at(e);
    plane[drag] = [+Math.min(10, Math.max(0, x)).toFixed(3), +Math.min(10, Math.max(0, y)).toFixed(3)];
    bugs.result = null; bugPlayer.load(0, false);
  });
  window.addEventListener("pointerup", () => { drag = null; });
  $("bug-run").onclick = bugRun;
  window.addEventListener("hashchange", () => { if (location.hash === "#bug") bugPlayer.redraw(); });
  bugPlayer.load(0, false);
}

// ---------- C-space: a 2-link arm and its torus ----------

const arm = {
  links: [1.0, 0.8],
  obstacles: [{ type: "circle", center: [1.1, 0.9], radius: 0.3 }, { type: "circle", center: [-0.9, 1.1], radius: 0.3 }, { type: "circle", center: [0.8, -1.2], radius: 0.35 }],
  q: [0, 0],
  goal: [2.6, 0.9],
  raster: null,
  result: null,
};

function armScene() {
  return {
    name: "playground arm", space: "Tn",
    robot: { type: "chain", base: [0, 0], links: arm.links, width: 0.08 },
    obstacles: arm.obstacles, start: arm.q, goal: arm.goal,
  };
}

function armDraw(frame) {
  const r = arm.result;
  let q = arm.q;
  if (r && r.path && frame > 0) {
    // Play the path in the workspace: interpolate along its states (short way round).
    const path = r.path, t = frame / 100 * (path.length - 1);
    const i = Math.min(path.length - 2, Math.floor(t)), f = t - i;
    const lerp = (a, b) => { let d = b - a; d -= 2 * Math.PI * Math.round(d / (2 * Math.PI)); return a + f * d; };
    q = path.length > 1 ? [lerp(path[i][0], path[i + 1][0]), lerp(path[i][1], path[i + 1][1])] : path[0];
  }
  const w = $("cs-work"), g = w.getContext("2d"), v = view(w, -2.2, -2.2, 2.2, 2.2);
  g.clearRect(0, 0, w.width, w.height);
  g.fillStyle = "#555";
  for (const o of arm.obstacles) { g.beginPath(); g.arc(...v.px(...o.center), o.radius * v.scale, 0, 7); g.fill(); }
  const joints = (qq) => {
    const p1 = [arm.links[0] * Math.cos(qq[0]), arm.links[0] * Math.sin(qq[0])];
    const p2 = [p1[0] + arm.links[1] * Math.cos(qq[0] + qq[1]), p1[1] + arm.links[1] * Math.sin(qq[0] + qq[1])];
    return [[0, 0], p1, p2];
  };
  for (const [qq, col, lw] of [[arm.goal, "#d7302777", 4], [q, "#2166ac", 6]]) {
    g.strokeStyle = col; g.lineWidth = lw; g.beginPath();
    joints(qq).forEach((p, i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(...p))); g.stroke();
  }
  const t = $("cs-torus"), h = t.getContext("2d"), tv = view(t, -Math.PI, -Math.PI, Math.PI, Math.PI);
  h.clearRect(0, 0, t.width, t.height);
  if (arm.raster) {
    const n = arm.raster.resolution, s = t.width / n;
    h.fillStyle = "#999";
    arm.raster.rows.forEach((row, j) => { for (let i = 0; i < n; i++) if (row[i] === "@") h.fillRect(i * s, t.height - (j + 1) * s, s + 0.5, s + 0.5); });
  }
  if (r && r.path) {
    h.strokeStyle = "#ff7f0e"; h.lineWidth = 2;
    for (let i = 0; i + 1 < r.path.length; i++) {
      const a = r.path[i], b = r.path[i + 1];
      // Edges across the torus seam are drawn as two pieces would be; skip the seam jump.
      if (Math.abs(a[0] - b[0]) > Math.PI || Math.abs(a[1] - b[1]) > Math.PI) continue;
      h.beginPath(); h.moveTo(...tv.px(...a)); h.lineTo(...tv.px(...b)); h.stroke();
    }
  }
  const wrap = (a) => a - 2 * Math.PI * Math.floor((a + Math.PI) / (2 * Math.PI));
  for (const [qq, col] of [[q, "#2166ac"], [arm.goal, "#d73027"]]) {
    h.fillStyle = col; h.beginPath(); h.arc(...tv.px(wrap(qq[0]), wrap(qq[1])), 5, 0, 7); h.fill();
  }
  $("cs-start").textContent = arm.q.map((a) => a.toFixed(3)).join(", ");
  $("cs-goal").textContent = arm.goal.map((a) => a.toFixed(3)).join(", ");
}

const csPlayer = makePlayer("cspace", armDraw);

async function armRaster() {
  try { arm.raster = await api("/api/cspace", { scene: armScene(), resolution: 128 }); }
  catch (e) { $("cs-error").textContent = e.message; }
  csPlayer.redraw();
}

async function armRun() {
  $("cs-error").textContent = "";
  try {
    const r = await api("/api/plan", {
      scene: armScene(), planner: $("cs-planner").value, seed: +$("cs-seed").value, iterations: +$("cs-iterations").value,
    });
    arm.result = r;
    $("cs-solved").textContent = r.solved ? "yes" : `no (${r.status})`;
    $("cs-length").textContent = fmt(r.length, 6);
    $("cs-states").textContent = r.graph_states;
    $("cs-checks").textContent = r.collision_checks;
    csPlayer.load(100);
  } catch (e) { $("cs-error").textContent = e.message; }
}

async function armInit() {
  const t = $("cs-torus");
  let drag = null;
  const set = (e) => {
    const q = view(t, -Math.PI, -Math.PI, Math.PI, Math.PI).world(...mousePos(t, e));
    arm[drag] = [+q[0].toFixed(3), +q[1].toFixed(3)]; arm.result = null; csPlayer.load(0, false);
  };
  t.addEventListener("pointerdown", (e) => { drag = e.shiftKey ? "goal" : "q"; set(e); });
  t.addEventListener("pointermove", (e) => { if (drag) set(e); });
  window.addEventListener("pointerup", () => { drag = null; });
  $("cs-run").onclick = armRun;
  await fillPlanners($("cs-planner"), "rrt-connect");
  await armRaster();
}

// ---------- C-space: a translating polygon and its Minkowski C-obstacles ----------

const tpoly = {
  // An L-shaped robot in its own frame (reference point at the origin).
  robot: [[-0.4, -0.3], [0.6, -0.3], [0.6, 0.0], [0.0, 0.0], [0.0, 0.5], [-0.4, 0.5]],
  probe: [5, 8],
  result: null,
};

function tpScene() {
  const theta = +$("tp-theta").value;
  return {
    name: "playground translating polygon", space: "SE2",
    bounds: { min: plane.bounds.slice(0, 2), max: plane.bounds.slice(2) },
    robot: { type: "polygon", vertices: tpoly.robot },
    obstacles: plane.polygons.map((p) => ({ type: "polygon", vertices: p })),
    start: [5, 5, theta], goal: [5, 5, theta],
  };
}

function tpDraw() {
  const r = tpoly.result;
  const poly = (g, v, pts, fill) => { g.fillStyle = fill; g.beginPath(); pts.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.closePath(); g.fill(); };
  for (const id of ["tp-work", "tp-cspace"]) {
    const c = $(id), g = c.getContext("2d"), v = view(c, ...plane.bounds);
    g.clearRect(0, 0, c.width, c.height);
    if (id === "tp-cspace" && r) for (const pieces of r.cobstacles) for (const p of pieces) poly(g, v, p, "#8c96a3");
    for (const p of plane.polygons) poly(g, v, p, id === "tp-work" ? "#555" : "#55555588");
    const [qx, qy] = tpoly.probe;
    const hit = r && r.probe && r.probe.collides;
    if (id === "tp-work" && r) poly(g, v, r.robot.map(([x, y]) => [x + qx, y + qy]), hit ? "#d73027cc" : "#1a9850cc");
    g.fillStyle = hit ? "#d73027" : "#1a9850"; g.beginPath(); g.arc(...v.px(qx, qy), 4, 0, 7); g.fill();
  }
}

let tpPending = null;
async function tpRun() {
  // One request at a time; a drag's later positions replace the waiting one.
  if (tpPending) { tpPending.again = true; return; }
  tpPending = { again: true };
  $("tp-error").textContent = "";
  try {
    while (tpPending.again) {
      tpPending.again = false;
      const r = await api("/api/cobstacles", { scene: tpScene(), theta: +$("tp-theta").value, probe: tpoly.probe });
      tpoly.result = r;
      $("tp-probe").textContent = tpoly.probe.map((a) => a.toFixed(3)).join(", ");
      $("tp-inside").textContent = r.probe.in_cobstacle ? "yes" : "no";
      $("tp-collides").textContent = r.probe.collides ? "collision" : "free";
      $("tp-pieces").textContent = r.cobstacles.reduce((a, p) => a + p.length, 0);
      $("tp-theta-text").textContent = `${r.theta.toFixed(2)} rad`;
      tpDraw();
    }
  } catch (e) { $("tp-error").textContent = e.message; }
  tpPending = null;
}

function tpInit() {
  const c = $("tp-cspace");
  let drag = false;
  const set = (e) => {
    const [x, y] = view(c, ...plane.bounds).world(...mousePos(c, e));
    tpoly.probe = [+x.toFixed(3), +y.toFixed(3)]; tpDraw(); tpRun();
  };
  c.addEventListener("pointerdown", (e) => { drag = true; set(e); });
  c.addEventListener("pointermove", (e) => { if (drag) set(e); });
  window.addEventListener("pointerup", () => { drag = false; });
  $("tp-theta").oninput = tpRun;
  window.addEventListener("hashchange", () => { if (location.hash === "#cspace") tpRun(); });
  return tpRun();
}

// ---------- Dubins and Reeds–Shepp ----------

const curve = { from: [2, 2, 0], to: [8.5, 2, Math.PI / 2], result: null, frame: 0 };

// The car: its outline in its own frame (reference point on the rear axle) and the
// systems it can be planned with, in the scene format's `system` field.
const kinoView = {
  car: [[-0.1, -0.15], [0.5, -0.15], [0.5, 0.15], [-0.1, 0.15]],
  systems: {
    kinematic_car: { type: "kinematic_car", wheelbase: 0.4, controls: { min: [-1, -0.6], max: [1, 0.6] }, propagation: { step: 0.1, duration: [1, 10] } },
    unicycle: { type: "unicycle", controls: { min: [-1, -1.5], max: [1, 1.5] }, propagation: { step: 0.1, duration: [1, 10] } },
  },
  result: null,
  frame: 0,
};

function kinoScene() {
  return {
    name: "playground car", space: "SE2",
    bounds: { min: plane.bounds.slice(0, 2), max: plane.bounds.slice(2) },
    robot: { type: "polygon", vertices: kinoView.car },
    obstacles: plane.polygons.map((p) => ({ type: "polygon", vertices: p })),
    start: curve.from, goal: curve.to, goal_tolerance: 0.5,
    system: kinoView.systems[$("kino-system").value],
  };
}

function carAt(g, v, [x, y, th], fill) {
  g.fillStyle = fill; g.beginPath();
  kinoView.car.forEach(([a, b], i) => {
    const px = x + a * Math.cos(th) - b * Math.sin(th), py = y + a * Math.sin(th) + b * Math.cos(th);
    (i ? g.lineTo : g.moveTo).call(g, ...v.px(px, py));
  });
  g.closePath(); g.fill();
}

function curveDraw() {
  const c = $("curve-canvas"), g = c.getContext("2d"), v = view(c, ...plane.bounds);
  g.clearRect(0, 0, c.width, c.height);
  g.fillStyle = "#555";
  for (const p of plane.polygons) {
    g.beginPath(); p.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.closePath(); g.fill();
  }
  const k = kinoView.result;
  if (k) {
    // The tree of propagated motions, then the trajectory with the car along it.
    g.strokeStyle = "#4e79a766"; g.lineWidth = 1;
    for (const line of k.tree.edges) {
      g.beginPath(); line.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.stroke();
    }
    if (k.trajectory) {
      g.strokeStyle = "#ff7f0e"; g.lineWidth = 2.5; g.beginPath();
      k.trajectory.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.stroke();
      const i = Math.min(kinoView.frame, k.trajectory.length - 1);
      carAt(g, v, k.trajectory[i], "#ff7f0ecc");
      // The control held at this point: segments of `steps` steps, 2 traced points each.
      let at = i, seg = null;
      for (const s of k.controls) { if (at <= s.steps * 2) { seg = s; break; } at -= s.steps * 2; }
      $("kino-now").textContent = seg ? `[${seg.control.map((u) => u.toFixed(3)).join(", ")}] for ${seg.duration.toFixed(2)} s` : "–";
    }
  }
  const r = curve.result;
  if (r && $("curve-show").checked) {
    g.strokeStyle = "#2166ac"; g.lineWidth = 2; g.beginPath();
    r.poses.forEach(([x, y], i) => (i ? g.lineTo : g.moveTo).call(g, ...v.px(x, y))); g.stroke();
    if (curve.frame > 0) carAt(g, v, r.poses[Math.min(r.poses.length - 1, curve.frame)], "#7b3294cc");
  }
  for (const [p, col] of [[curve.from, "#1a9850"], [curve.to, "#d73027"]]) {
    const [cx, cy] = v.px(p[0], p[1]), [tx, ty] = v.px(p[0] + Math.cos(p[2]), p[1] + Math.sin(p[2]));
    carAt(g, v, p, col + "55");
    g.strokeStyle = col; g.fillStyle = col; g.lineWidth = 3;
    g.beginPath(); g.arc(cx, cy, 8, 0, 7); g.fill();
    g.beginPath(); g.moveTo(cx, cy); g.lineTo(tx, ty); g.stroke();
    g.beginPath(); g.arc(tx, ty, 5, 0, 7); g.fill();
  }
  $("curve-from").textContent = curve.from.map((a) => a.toFixed(3)).join(", ");
  $("curve-to").textContent = curve.to.map((a) => a.toFixed(3)).join(", ");
}

const kinoPlayer = makePlayer("kino", (f) => { kinoView.frame = f; curveDraw(); });

async function kinoRun() {
  $("kino-error").textContent = "";
  try {
    const r = await api("/api/kino", {
      scene: kinoScene(), planner: $("kino-planner").value, seed: +$("kino-seed").value, iterations: +$("kino-iterations").value,
    });
    kinoView.result = r;
    $("kino-solved").textContent = r.solved ? "yes" : `no (${r.status})`;
    $("kino-duration").textContent = fmt(r.duration, 3);
    $("kino-length").textContent = fmt(r.length, 6);
    $("kino-goal").textContent = fmt(r.goal_distance, 4);
    $("kino-controls").textContent = r.controls ? r.controls.length : "none";
    $("kino-states").textContent = r.graph_states;
    $("kino-checks").textContent = r.collision_checks;
    $("kino-replay").textContent = r.replay ? (r.replay.valid ? "valid" : "INVALID") : "–";
    kinoPlayer.load(r.trajectory ? r.trajectory.length - 1 : 0);
  } catch (e) { $("kino-error").textContent = e.message; }
}

function kinoInit() {
  $("kino-run").onclick = kinoRun;
  kinoPlayer.load(0, false);
}

const curvePlayer = makePlayer("curves", (f) => { curve.frame = f; curveDraw(); });

async function curveRun() {
  $("curve-error").textContent = "";
  try {
    const r = await api("/api/curve", { kind: $("curve-kind").value, from: curve.from, to: curve.to, radius: +$("curve-radius").value, samples: 200 });
    curve.result = r;
    $("curve-length").textContent = fmt(r.length, 6);
    $("curve-word").textContent = r.word;
    curvePlayer.load(r.poses.length - 1, false);
  } catch (e) { $("curve-error").textContent = e.message; }
}

function curveInit() {
  const c = $("curve-canvas");
  let drag = null;
  const at = (e) => view(c, ...plane.bounds).world(...mousePos(c, e));
  c.addEventListener("pointerdown", (e) => {
    const p = at(e);
    for (const key of ["from", "to"]) {
      const q = curve[key];
      if (Math.hypot(q[0] + Math.cos(q[2]) - p[0], q[1] + Math.sin(q[2]) - p[1]) < 0.3) drag = [key, "turn"];
      else if (Math.hypot(q[0] - p[0], q[1] - p[1]) < 0.3) drag = [key, "move"];
    }
  });
  c.addEventListener("pointermove", (e) => {
    if (!drag) return;
    const p = at(e), q = curve[drag[0]];
    if (drag[1] === "move") { q[0] = +p[0].toFixed(3); q[1] = +p[1].toFixed(3); } else q[2] = +Math.atan2(p[1] - q[1], p[0] - q[0]).toFixed(4);
    kinoView.result = null; kinoPlayer.load(0, false);
    curveRun();
  });
  window.addEventListener("pointerup", () => { drag = null; });
  $("curve-kind").onchange = curveRun;
  $("curve-show").onchange = () => curveDraw();
  window.addEventListener("hashchange", () => { if (location.hash === "#curves") curveDraw(); });
  $("curve-radius").onchange = curveRun;
  curveRun();
}

// ---------- MDP: value iteration on a grid world ----------

const mdpView = { rows: [], terminals: {}, worlds: [], result: null };

function mdpModel() {
  return {
    discount: +$("mdp-discount").value,
    grid: {
      rows: mdpView.rows.map((r) => r.join("")),
      terminals: { "+": 1.0, "-": -1.0, ...mdpView.terminals },
      success_probability: +$("mdp-success").value,
      step_reward: +$("mdp-step").value,
    },
  };
}

function mdpLoad(model) {
  mdpView.rows = model.grid.rows.map((r) => [...r]);
  mdpView.terminals = { ...(model.grid.terminals || {}) };
  $("mdp-success").value = model.grid.success_probability ?? 1;
  $("mdp-step").value = model.grid.step_reward ?? 0;
  $("mdp-discount").value = model.discount;
  mdpView.result = null; mdpPlayer.load(0, false);
}

function mdpCell(c) {
  const h = mdpView.rows.length, w = mdpView.rows[0].length;
  return Math.floor(Math.min(c.width / w, c.height / h));
}

function mdpDraw(frame) {
  const c = $("mdp-canvas"), g = c.getContext("2d"), s = mdpCell(c);
  g.clearRect(0, 0, c.width, c.height);
  const r = mdpView.result;
  const sweep = r && frame > 0 ? r.sweeps[Math.min(frame, r.sweeps.length) - 1] : null;
  let lo = 0, hi = 0;
  if (r) { for (const v of r.values) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }
  g.font = `${Math.max(8, Math.floor(s / 4.5))}px sans-serif`; g.textAlign = "center"; g.textBaseline = "middle";
  mdpView.rows.forEach((row, y) => row.forEach((ch, x) => {
    const X = x * s, Y = y * s;
    const cell = r ? r.cells[y * r.width + x] : null;
    if (ch === "#") { g.fillStyle = "#444"; g.fillRect(X, Y, s, s); return; }
    const value = cell && cell.state !== undefined ? (sweep ? sweep.values[cell.state] : 0) : null;
    const exit = !".S".includes(ch) ? ({ "+": 1, "-": -1, ...mdpView.terminals })[ch] : undefined;
    if (exit !== undefined) g.fillStyle = exit > 0 ? "#1a9850" : exit < 0 ? "#d73027" : "#2166ac";
    else if (value === null) g.fillStyle = "#fff";
    else {
      // White at 0, green for positive values, red for negative ones.
      const t = value >= 0 ? (hi > 0 ? value / hi : 0) : (lo < 0 ? value / lo : 0);
      const [R, G, B] = value >= 0 ? [26, 152, 80] : [215, 48, 39];
      g.fillStyle = `rgb(${255 + (R - 255) * t * 0.6},${255 + (G - 255) * t * 0.6},${255 + (B - 255) * t * 0.6})`;
    }
    g.fillRect(X, Y, s, s);
    g.strokeStyle = "#ccc"; g.strokeRect(X, Y, s, s);
    g.fillStyle = "#222";
    if (exit !== undefined) { g.fillStyle = "#fff"; g.fillText(String(exit), X + s / 2, Y + s / 2); }
    else if (value !== null && s >= 28) g.fillText(value.toFixed(3), X + s / 2, Y + s * 0.78);
    if (ch === "S") { g.strokeStyle = "#2166ac"; g.lineWidth = 3; g.strokeRect(X + 2, Y + 2, s - 4, s - 4); g.lineWidth = 1; }
    const a = sweep && cell && cell.kind === "free" ? sweep.policy[cell.state] : null;
    if (a !== null && a !== undefined) {
      // Action order north, east, south, west (piano_uncertainty::mdp::MOVES).
      const [dx, dy] = [[0, -1], [1, 0], [0, 1], [-1, 0]][a];
      const cx = X + s / 2, cy = Y + s * 0.4, L = s * 0.28;
      g.strokeStyle = "#222"; g.lineWidth = 2; g.beginPath();
      g.moveTo(cx - dx * L, cy - dy * L); g.lineTo(cx + dx * L, cy + dy * L);
      g.lineTo(cx + dx * L * 0.4 - dy * L * 0.5, cy + dy * L * 0.4 + dx * L * 0.5);
      g.moveTo(cx + dx * L, cy + dy * L);
      g.lineTo(cx + dx * L * 0.4 + dy * L * 0.5, cy + dy * L * 0.4 - dx * L * 0.5);
      g.stroke(); g.lineWidth = 1;
    }
  }));
  $("mdp-sweep").textContent = r ? `${Math.min(frame, r.sweeps.length)} of ${r.iterations}` : "–";
  $("mdp-residual").textContent = sweep ? sweep.residual.toExponential(3) : "–";
  const start = r && r.start ? r.cells[r.start[1] * r.width + r.start[0]].state : null;
  $("mdp-start-value").textContent = sweep && start !== null ? fmt(sweep.values[start], 6) : "–";
}

const mdpPlayer = makePlayer("mdp", mdpDraw);

async function mdpRun() {
  $("mdp-error").textContent = "";
  try {
    const r = await api("/api/mdp", { model: mdpModel(), epsilon: +$("mdp-epsilon").value });
    mdpView.result = r;
    $("mdp-iterations").textContent = r.iterations;
    $("mdp-converged").textContent = r.converged ? "yes" : "no";
    $("mdp-bound").textContent = r.value_error_bound === null ? "none (discount 1)" : r.value_error_bound.toExponential(3);
    $("mdp-time").textContent = `${(r.time_s * 1000).toFixed(2)} ms`;
    mdpPlayer.load(r.sweeps.length);
  } catch (e) { $("mdp-error").textContent = e.message; }
}

async function mdpInit() {
  const c = $("mdp-canvas");
  let painting = false;
  const paint = (e) => {
    const [px, py] = mousePos(c, e), s = mdpCell(c);
    const x = Math.floor(px / s), y = Math.floor(py / s);
    if (y < 0 || y >= mdpView.rows.length || x < 0 || x >= mdpView.rows[0].length) return;
    const ch = $("mdp-paint").value;
    if (ch === "S") mdpView.rows.forEach((row) => row.forEach((v, i) => { if (v === "S") row[i] = "."; }));
    if (mdpView.rows[y][x] === ch) return;
    mdpView.rows[y][x] = ch;
    mdpView.result = null; mdpPlayer.load(0, false);
  };
  c.addEventListener("pointerdown", (e) => { painting = true; paint(e); });
  c.addEventListener("pointermove", (e) => { if (painting) paint(e); });
  window.addEventListener("pointerup", () => { painting = false; });
  $("mdp-run").onclick = mdpRun;
  $("mdp-world").onchange = () => mdpLoad(mdpView.worlds.find((w) => w.name === $("mdp-world").value).model);
  try {
    mdpView.worlds = await api("/api/mdp/worlds");
    for (const w of mdpView.worlds) {
      const o = document.createElement("option"); o.value = w.name; o.textContent = w.file; $("mdp-world").appendChild(o);
    }
    mdpLoad(mdpView.worlds[0].model);
  } catch (e) { $("mdp-error").textContent = e.message; }
}

// ---------- POMDP: bounds, α-vectors and the belief of an episode ----------

const pomdpView = { result: null };

function pomdpDraw(frame) {
  const r = pomdpView.result;
  // The belief after `frame` steps of the first episode (0: the initial belief).
  const c = $("pomdp-belief"), g = c.getContext("2d");
  g.clearRect(0, 0, c.width, c.height);
  if (!r) { g.fillStyle = "#888"; g.fillText("solve a model", 10, 20); }
  let belief = null;
  if (r) {
    const step = frame > 0 ? r.episode[Math.min(frame, r.episode.length) - 1] : null;
    belief = step ? step.belief : r.initial_belief;
    // Every state in model order when there are at most 16, else the 16 most likely.
    const all = belief.map((p, i) => [p, i]);
    const order = all.length <= 16 ? all : all.sort((a, b) => b[0] - a[0] || a[1] - b[1]).slice(0, 16);
    const bw = (c.width - 20) / order.length;
    g.font = "11px sans-serif"; g.textAlign = "center";
    order.forEach(([p, i], k) => {
      const h = (c.height - 60) * p, x = 10 + k * bw;
      g.fillStyle = "#4e79a7"; g.fillRect(x + 3, c.height - 40 - h, bw - 6, h);
      g.fillStyle = "#222"; g.fillText(p.toFixed(3), x + bw / 2, c.height - 44 - h);
      g.save(); g.translate(x + bw / 2, c.height - 30); g.fillText(r.states[i].slice(0, 14), 0, 0); g.restore();
    });
    $("pomdp-step-text").textContent = step
      ? `step ${Math.min(frame, r.episode.length)}: did ${step.action}, observed ${step.observation}`
      : "the initial belief";
  }
  // Bounds by iteration.
  const b = $("pomdp-bounds"), h = b.getContext("2d");
  h.clearRect(0, 0, b.width, b.height);
  if (r && r.bound_history.length) {
    const pts = r.bound_history, vals = [];
    for (const p of pts) { if (p.lower !== null) vals.push(p.lower); if (p.upper !== null) vals.push(p.upper); }
    const lo = Math.min(...vals), hi = Math.max(...vals), maxIt = Math.max(1, ...pts.map((p) => p.iterations));
    const X = (it) => 40 + (b.width - 50) * it / maxIt, Y = (v) => b.height - 20 - (b.height - 40) * (hi === lo ? 0.5 : (v - lo) / (hi - lo));
    for (const [key, col] of [["lower", "#1a9850"], ["upper", "#d73027"]]) {
      h.strokeStyle = col; h.lineWidth = 2; h.beginPath();
      let on = false;
      for (const p of pts) { if (p[key] === null) continue; (on ? h.lineTo : h.moveTo).call(h, X(p.iterations), Y(p[key])); on = true; }
      h.stroke();
    }
    h.fillStyle = "#333"; h.font = "11px sans-serif";
    h.fillText(hi.toFixed(3), 0, 14); h.fillText(lo.toFixed(3), 0, b.height - 22); h.fillText(`iteration ${maxIt}`, b.width - 90, b.height - 5);
  }
  // α-vectors of a two-state model: lines over b(second state) in [0, 1].
  const a = $("pomdp-alpha"), k = a.getContext("2d");
  k.clearRect(0, 0, a.width, a.height);
  if (r && r.states.length === 2 && r.alpha.length) {
    const vals = r.alpha.flatMap((v) => v.values), lo = Math.min(...vals), hi = Math.max(...vals);
    const X = (p) => 40 + (a.width - 50) * p, Y = (v) => a.height - 20 - (a.height - 40) * (hi === lo ? 0.5 : (v - lo) / (hi - lo));
    const colours = ["#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f", "#edc948"];
    for (const v of r.alpha) {
      k.strokeStyle = colours[r.actions.indexOf(v.action) % colours.length]; k.lineWidth = 1.5; k.beginPath();
      k.moveTo(X(0), Y(v.values[0])); k.lineTo(X(1), Y(v.values[1])); k.stroke();
    }
    if (belief) { k.strokeStyle = "#222"; k.setLineDash([4, 4]); k.beginPath(); k.moveTo(X(belief[1]), 10); k.lineTo(X(belief[1]), a.height - 20); k.stroke(); k.setLineDash([]); }
    k.fillStyle = "#333"; k.font = "11px sans-serif";
    k.fillText(`b(${r.states[1]})`, a.width - 110, a.height - 5); k.fillText("0", 36, a.height - 5);
    r.actions.forEach((name, i) => { k.fillStyle = colours[i % colours.length]; k.fillText(name, 45 + 85 * i, 12); });
  } else if (r) { k.fillStyle = "#888"; k.fillText(`${r.vectors} vectors over ${r.states.length} states`, 10, 20); }
}

const pomdpPlayer = makePlayer("pomdp", pomdpDraw);

async function pomdpRun() {
  $("pomdp-error").textContent = "";
  try {
    const r = await api("/api/pomdp", {
      model: $("pomdp-model").value, solver: $("pomdp-solver").value, iterations: +$("pomdp-iterations").value,
      seed: +$("pomdp-seed").value, runs: +$("pomdp-runs").value, steps: +$("pomdp-steps").value,
    });
    pomdpView.result = r;
    $("pomdp-lower").textContent = fmt(r.lower_bound, 6);
    $("pomdp-upper").textContent = fmt(r.upper_bound, 6);
    $("pomdp-iters").textContent = r.iterations;
    $("pomdp-vectors").textContent = r.vectors;
    $("pomdp-mean").textContent = r.simulated ? fmt(r.simulated.mean, 6) : "none";
    $("pomdp-ci").textContent = r.simulated ? fmt(r.simulated.ci95, 6) : "none";
    $("pomdp-time").textContent = `${(r.time_s * 1000).toFixed(1)} ms`;
    pomdpPlayer.load(r.episode.length, false);
  } catch (e) { $("pomdp-error").textContent = e.message; }
}

async function pomdpInit() {
  $("pomdp-run").onclick = pomdpRun;
  try {
    for (const m of await api("/api/pomdp/models")) {
      const o = document.createElement("option"); o.value = m.name; o.textContent = `${m.name} (${m.states} states)`; $("pomdp-model").appendChild(o);
    }
  } catch (e) { $("pomdp-error").textContent = e.message; }
  pomdpPlayer.load(0, false);
}

// ---------- the Panda (piano-arm's own 3D player) ----------

// The player is the page piano-arm's player_html writes (`piano plan SET.json --problem N
// --html FILE`), shown in a frame; the buttons above drive its time slider.
const panda = { result: null, loading: false };

function pandaFrame(f) {
  const doc = $("panda-player").contentDocument;
  const slider = doc && doc.getElementById("time");
  if (!slider) return;
  slider.value = Math.min(f, +slider.max);
  slider.dispatchEvent(new Event("input"));
}

// Until a button is pressed the library's player plays on its own (at its own pace).
const pandaPlayer = makePlayer("arm", (f) => { if (panda.result && !panda.loading) pandaFrame(f); });

async function pandaRun() {
  $("panda-error").textContent = "";
  const [set, index] = $("panda-problem").value.split(":");
  try {
    const r = await api("/api/arm", {
      set, problem: +index, planner: $("panda-planner").value, seed: +$("panda-seed").value,
      iterations: +$("panda-iterations").value, frames: +$("panda-frames").value,
    });
    panda.result = r;
    $("panda-solved").textContent = r.solved ? "yes" : "no";
    $("panda-status").textContent = r.status;
    $("panda-length").textContent = fmt(r.length, 4);
    $("panda-waypoints").textContent = r.path ? r.path.length : "none";
    $("panda-checks").textContent = r.collision_checks;
    $("panda-motions").textContent = r.motion_checks;
    $("panda-iters").textContent = r.iterations;
    $("panda-states").textContent = r.graph_states;
    $("panda-time").textContent = `${(r.time_s * 1000).toFixed(2)} ms`;
    $("panda-recheck").textContent = r.path ? `${r.invalid_motions}, ${r.invalid_motions_4x} invalid segments` : "none";
    $("panda-obstacles").textContent = r.obstacles;
    const frame = $("panda-player");
    frame.onload = () => { panda.loading = true; pandaPlayer.load(r.frames - 1, false); panda.loading = false; };
    frame.srcdoc = r.player_html;
  } catch (e) { $("panda-error").textContent = e.message; }
}

async function pandaInit() {
  $("panda-run").onclick = pandaRun;
  try {
    const info = await api("/api/arm/problems");
    for (const s of info.sets) {
      for (const p of s.problems) {
        const o = document.createElement("option");
        o.value = `${s.set}:${p.index}`;
        o.textContent = `${s.set} #${p.index} (${p.obstacles} obstacles${p.valid ? "" : ", marked invalid"})`;
        $("panda-problem").appendChild(o);
      }
    }
    for (const name of info.planners) {
      const o = document.createElement("option"); o.value = name; o.textContent = name; $("panda-planner").appendChild(o);
    }
  } catch (e) { $("panda-error").textContent = e.message; }
  pandaPlayer.load(0, false);
}

// ---------- learned sampling (piano-learn) ----------

const learnView = { result: null };

function learnCanvas(canvas, r, which, frame) {
  const k = canvas.getContext("2d"), s = canvas.width;
  const px = (q) => [q[0] * s, (1 - q[1]) * s];
  k.fillStyle = "#fff"; k.fillRect(0, 0, s, s);
  if (!r) return;
  const side = r[which], cell = s / r.cells;
  const max = Math.max(1, ...side.bins);
  // The density: draws per cell, square-root scale so the uniform share stays visible.
  side.bins.forEach((n, idx) => {
    if (!n) return;
    const t = Math.sqrt(n / max), i = idx % r.cells, j = Math.floor(idx / r.cells);
    k.fillStyle = `rgb(255,${Math.round(255 * (1 - 0.85 * t))},${Math.round(255 * (1 - t))})`;
    k.fillRect(i * cell, s - (j + 1) * cell, cell + 0.5, cell + 0.5);
  });
  k.fillStyle = "rgba(70,70,70,0.85)";
  for (const b of r.rects) { const [x0, y1] = px(b.min), [x1, y0] = px(b.max); k.fillRect(x0, y0, x1 - x0, y1 - y0); }
  k.fillStyle = which === "learned" ? "#c05000" : "#333";
  for (const q of side.dots.slice(0, frame)) { const [x, y] = px(q); k.fillRect(x - 1, y - 1, 2, 2); }
  if (which === "learned") {
    k.fillStyle = "#036";
    for (const c of r.centres) { const [x, y] = px(c); k.beginPath(); k.arc(x, y, 2, 0, 2 * Math.PI); k.fill(); }
  }
  const path = r.paths[which === "learned" ? 1 : 0];
  if (path && frame >= side.dots.length) {
    k.strokeStyle = "#06c"; k.lineWidth = 2; k.beginPath();
    path.forEach((q, i) => { const [x, y] = px(q); if (i === 0) k.moveTo(x, y); else k.lineTo(x, y); });
    k.stroke();
  }
  for (const [q, c] of [[r.start, "#080"], [r.goal, "#c00"]]) { const [x, y] = px(q); k.fillStyle = c; k.beginPath(); k.arc(x, y, 5, 0, 2 * Math.PI); k.fill(); }
}

function learnDraw(frame) {
  learnCanvas($("learn-canvas"), learnView.result, "learned", frame);
  learnCanvas($("learn-uniform"), learnView.result, "uniform", frame);
}

const learnPlayer = makePlayer("learn", learnDraw);

async function learnRun() {
  $("learn-error").textContent = "";
  try {
    const r = await api("/api/learn", {
      problem: +$("learn-problem").value, sampler: $("learn-sampler").value, bias: +$("learn-bias").value,
      draws: +$("learn-draws").value, seed: +$("learn-seed").value, iterations: +$("learn-iterations").value,
    });
    learnView.result = r;
    const [u, l] = r.runs;
    $("learn-label").textContent = `${r.sampler}, λ = ${r.bias}, σ = ${r.sigma}`;
    $("learn-retrieved").textContent = r.centres.length;
    $("learn-ingap").textContent = `${r.learned.in_gap} / ${r.uniform.in_gap}`;
    $("learn-solved").textContent = l.solved ? "yes" : "no";
    $("learn-checks").textContent = l.checks;
    $("learn-length").textContent = fmt(l.length, 4);
    $("learn-u-solved").textContent = u.solved ? "yes" : "no";
    $("learn-u-checks").textContent = u.checks;
    $("learn-u-length").textContent = fmt(u.length, 4);
    $("learn-time").textContent = `${(l.time_s * 1000).toFixed(2)} ms, ${(u.time_s * 1000).toFixed(2)} ms`;
    learnPlayer.load(r.learned.dots.length, true);
  } catch (e) { $("learn-error").textContent = e.message; }
}

async function learnInit() {
  $("learn-run").onclick = learnRun;
  try {
    const info = await api("/api/learn/problems");
    for (const p of info.problems) {
      const o = document.createElement("option"); o.value = p.index; o.textContent = `${info.family} #${p.index}`; $("learn-problem").appendChild(o);
    }
  } catch (e) { $("learn-error").textContent = e.message; }
  learnPlayer.load(0, false);
  learnDraw(0);
}

// ---------- task and motion planning (piano-tamp) ----------

const tampView = { result: null };

function tampText(e, n) {
  if (e.kind === "plan") return `Task plan ${n} (${e.plan.length} actions): ${e.plan.join(" ")}`;
  if (e.kind === "cached") return `first ${e.actions} actions refined before (cache)`;
  if (e.kind === "refined") return `refined ${e.action}`;
  if (e.kind === "motion_failed") return `Motion planning failed! ${e.action}: ${e.reason}${e.colliding.length ? ` (in collision: ${e.colliding.join(", ")})` : ""}`;
  return `constraint added: ${e.constraint}`;
}

// The storyboard shown after `shown` events: the final plan's actions refined so far.
function tampBoard(r, shown) {
  let last = -1;
  r.events.forEach((e, i) => { if (e.kind === "plan") last = i; });
  if (shown <= last || last < 0) return 0;
  let k = 0;
  for (const e of r.events.slice(last, shown)) { if (e.kind === "cached") k += e.actions; if (e.kind === "refined") k += 1; }
  return Math.min(k, r.storyboards.length - 1);
}

function tampDraw(frame) {
  const r = tampView.result, log = $("tamp-log");
  log.innerHTML = "";
  if (!r) return;
  let n = 0;
  r.events.slice(0, frame).forEach((e, i) => {
    if (e.kind === "plan") n += 1;
    const li = document.createElement("li");
    li.textContent = tampText(e, n);
    li.className = { plan: "plan", motion_failed: "failure", constraint: "constraint" }[e.kind] || "";
    if (i === frame - 1) li.classList.add("current");
    log.appendChild(li);
  });
  if (frame >= r.events.length) {
    const li = document.createElement("li");
    li.textContent = r.status === "solved" ? `Solved: ${r.plan.length} actions after ${r.task_plans} task plans, ${r.motion_failures} motion failures` : `No solution: ${r.message}`;
    li.className = "plan";
    log.appendChild(li);
  }
  log.scrollTop = log.scrollHeight;
  const k = tampBoard(r, frame);
  $("tamp-storyboard").dataset.panels = k + 1;
  $("tamp-storyboard").innerHTML = r.storyboards[k];
}

const tampPlayer = makePlayer("tamp", tampDraw);

async function tampRun() {
  $("tamp-error").textContent = "";
  try {
    const r = await api("/api/tamp", {
      example: $("tamp-example").value, planner: $("tamp-planner").value, constraint: $("tamp-constraint").value,
      max_steps: +$("tamp-steps").value, max_plans: +$("tamp-plans").value,
    });
    tampView.result = r;
    $("tamp-status").textContent = r.status;
    $("tamp-task-plans").textContent = r.task_plans;
    $("tamp-failures").textContent = r.motion_failures;
    $("tamp-constraints").textContent = r.constraints_added;
    $("tamp-cached").textContent = r.cached_actions;
    $("tamp-length").textContent = r.plan.length;
    $("tamp-time").textContent = `${(r.times.total_s * 1000).toFixed(2)} ms (${(r.times.task_s * 1000).toFixed(2)}, ${(r.times.motion_s * 1000).toFixed(2)})`;
    // One event per frame: slow enough to read.
    tampPlayer.load(r.events.length, false);
    tampPlayer.end();
  } catch (e) { $("tamp-error").textContent = e.message; }
}

async function tampInit() {
  $("tamp-run").onclick = tampRun;
  try {
    for (const e of await api("/api/tamp/examples")) {
      const o = document.createElement("option"); o.value = e.name; o.textContent = e.name; $("tamp-example").appendChild(o);
    }
  } catch (e) { $("tamp-error").textContent = e.message; }
  tampPlayer.load(0, false);
}

// ---------- start ----------

showView(location.hash.slice(1) || "grid");
window.playground = {
  grid, plane, bugs, arm, tpoly, curve, kino: kinoView, mdp: mdpView, pomdp: pomdpView,
  panda, learn: learnView, tamp: tampView,
  ready: Promise.all([gridInit(), planInit(), bugInit(), armInit(), tpInit(), curveInit(), kinoInit(), mdpInit(), pomdpInit(), pandaInit(), learnInit(), tampInit()]),
};
