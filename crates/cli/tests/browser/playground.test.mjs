// Browser tests of `piano serve`'s playground: Debian's Chromium driven by
// playwright-core. Each view is loaded, drawn on with the mouse, run, and the number the
// page shows is compared with `piano … --json` on the same world and seed; a screenshot
// of each view goes to artefacts/ (kept as a test artefact, not compared).
//
//   PIANO_BIN=target/debug/piano node playground.test.mjs
//
// Environment: PIANO_BIN (default ../../../../target/debug/piano), CHROMIUM (default
// /usr/bin/chromium), ARTEFACTS (default ./artefacts).

import { chromium } from "playwright-core";
import { spawn, spawnSync } from "node:child_process";
import { mkdtempSync, mkdirSync, writeFileSync, readFileSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join, dirname, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import assert from "node:assert/strict";

const here = dirname(fileURLToPath(import.meta.url));
const repo = resolve(here, "../../../..");
const piano = resolve(process.env.PIANO_BIN || join(repo, "target/debug/piano"));
const browserPath = process.env.CHROMIUM || "/usr/bin/chromium";
const artefacts = resolve(process.env.ARTEFACTS || join(here, "artefacts"));
mkdirSync(artefacts, { recursive: true });
const scratch = mkdtempSync(join(tmpdir(), "piano-browser-"));

// `piano ARGS --json`: exit 0 (found) or 1 (ran, found nothing) both print the JSON.
function cli(args) {
  const r = spawnSync(piano, args, { cwd: repo, encoding: "utf8" });
  if (r.status !== 0 && r.status !== 1) throw new Error(`piano ${args.join(" ")}: exit ${r.status}: ${r.stderr}`);
  return JSON.parse(r.stdout);
}

function startServer() {
  return new Promise((ok, fail) => {
    const child = spawn(piano, ["serve", "--port", "0"], { cwd: repo, stdio: ["ignore", "pipe", "inherit"] });
    let buf = "";
    child.stdout.on("data", (d) => {
      buf += d;
      const m = buf.match(/listening on (http:\/\/\S+\/)/);
      if (m) ok({ child, url: m[1] });
    });
    child.on("exit", (code) => fail(new Error(`piano serve exited with ${code}`)));
  });
}

const results = [];
async function check(name, fn) {
  const t0 = Date.now();
  try {
    await fn();
    results.push([name, "ok", Date.now() - t0]);
    console.log(`ok   ${name} (${Date.now() - t0} ms)`);
  } catch (e) {
    results.push([name, "FAILED", Date.now() - t0]);
    console.log(`FAIL ${name}: ${e.stack || e}`);
  }
}

const { child: server, url } = await startServer();
const profile = mkdtempSync(join(tmpdir(), "piano-chromium-"));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: browserPath,
  headless: true,
  viewport: { width: 1400, height: 1000 },
  args: [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
  ],
});
const page = context.pages()[0] || (await context.newPage());
const pageErrors = [];
page.on("pageerror", (e) => pageErrors.push(String(e)));

async function open(view) {
  await page.goto(`${url}#${view}`);
  await page.evaluate(() => window.playground.ready);
}

// The canvas pixel of a canvas coordinate (the canvases are shown at their own size).
async function at(canvasId, x, y) {
  const box = await page.locator(`#${canvasId}`).boundingBox();
  return [box.x + x, box.y + y];
}

// Clicks a run button and waits for the view's number (or its error line) to change.
async function runAndWait(button, numberId) {
  const errorId = numberId.split("-")[0] + "-error";
  await page.evaluate(([id, err]) => {
    document.getElementById(id).textContent = "…";
    document.getElementById(err).textContent = "";
  }, [numberId, errorId]);
  await page.click(`#${button}`);
  await page.waitForFunction(([id, err]) => document.getElementById(id).textContent !== "…" || document.getElementById(err).textContent !== "",
    [numberId, errorId], { timeout: 60000 });
  const error = await page.locator(`#${errorId}`).textContent();
  if (error) throw new Error(`the page shows an error: ${error}`);
}

const text = (id) => page.locator(`#${id}`).textContent();

// The sampling view's two walls as the page starts with them (the page keeps its state
// between views, and some steps change the world).
const WALLS = [[[3, 0], [4, 0], [4, 6.5], [3, 6.5]], [[6, 3.5], [7, 3.5], [7, 10], [6, 10]]];

await check("grid: paint a wall, drag the goal, every search equals piano grid --json", async () => {
  await open("grid");
  // The empty 40 x 30 grid, 20 px cells: a wall down column 10 from row 2 to row 27.
  let [x, y] = await at("grid-canvas", 10 * 20 + 10, 2 * 20 + 10);
  await page.mouse.move(x, y); await page.mouse.down();
  for (let row = 2; row <= 27; row++) { [x, y] = await at("grid-canvas", 210, row * 20 + 10); await page.mouse.move(x, y, { steps: 2 }); }
  await page.mouse.up();
  // Drag the goal from (36, 15) to (30, 4).
  [x, y] = await at("grid-canvas", 36 * 20 + 10, 15 * 20 + 10);
  await page.mouse.move(x, y); await page.mouse.down();
  [x, y] = await at("grid-canvas", 30 * 20 + 10, 4 * 20 + 10);
  await page.mouse.move(x, y, { steps: 5 }); await page.mouse.up();
  assert.equal(await text("grid-goal"), "30,4");
  const map = await page.evaluate(() => gridToMovingAi());
  const rows = map.trim().split("\n").slice(4);
  for (let row = 2; row <= 27; row++) assert.equal(rows[row][10], "@", `painted wall at 10,${row}`);
  assert.equal(rows[1][10], ".", "nothing painted above the stroke");
  const file = join(scratch, "drawn.map");
  writeFileSync(file, map);
  for (const algo of ["astar", "dijkstra", "bfs", "jps", "wastar", "dstar-lite"]) {
    await page.selectOption("#grid-algo", algo);
    await runAndWait("grid-run", "grid-expansions");
    const want = cli(["grid", file, "--start", "3,15", "--goal", "30,4", "--algo", algo, "--json"]).results[0];
    assert.equal(await text("grid-length"), want.length.toFixed(6), `${algo} length`);
    assert.equal(await text("grid-expansions"), String(want.expansions), `${algo} expansions`);
  }
  // Player: step shows one more frame; the end shows the path.
  await page.click('.player[data-for="grid"] [data-act="reset"]');
  await page.click('.player[data-for="grid"] [data-act="step"]');
  assert.equal(await page.locator('.player[data-for="grid"]').getAttribute("data-frame"), "1");
  await page.evaluate(() => { const p = document.querySelector('.player[data-for="grid"]'); p.querySelector('[data-act="play"]').click(); });
  await page.screenshot({ path: join(artefacts, "grid.png") });
});

await check("grid: a bundled Moving AI map (arena) equals piano grid --json", async () => {
  await open("grid");
  await page.selectOption("#grid-map", "arena");
  await page.waitForFunction(() => window.playground.grid.w === 49);
  await page.selectOption("#grid-algo", "astar");
  await runAndWait("grid-run", "grid-expansions");
  const [s, g] = await page.evaluate(() => [window.playground.grid.start, window.playground.grid.goal]);
  const want = cli(["grid", "fixtures/movingai/arena.map", "--start", s.join(","), "--goal", g.join(","), "--algo", "astar", "--json"]).results[0];
  assert.equal(await text("grid-length"), want.length.toFixed(6));
  assert.equal(await text("grid-expansions"), String(want.expansions));
  await page.screenshot({ path: join(artefacts, "grid-arena.png") });
});

await check("sampling: draw a polygon, plan, numbers equal piano plan --json", async () => {
  await open("sampling");
  // 60 px per unit, y up: a triangle in the gap between the two walls.
  for (const [wx, wy] of [[4.3, 3], [5.5, 4], [4.3, 5]]) {
    const [x, y] = await at("plan-canvas", wx * 60, 600 - wy * 60);
    await page.mouse.click(x, y);
  }
  await page.click("#plan-close");
  assert.equal(await page.evaluate(() => window.playground.plane.polygons.length), 3);
  const scene = await page.evaluate(() => planScene());
  const file = join(scratch, "drawn.scene.json");
  writeFileSync(file, JSON.stringify(scene));
  for (const [planner, seed, iterations] of [["rrt-connect", 5, 2000], ["rrt-star", 2, 1500], ["prm", 1, 500], ["bit-star", 3, 300]]) {
    await page.selectOption("#plan-planner", planner);
    await page.fill("#plan-seed", String(seed));
    await page.fill("#plan-iterations", String(iterations));
    await runAndWait("plan-run", "plan-checks");
    const want = cli(["plan", file, "--planner", planner, "--seed", String(seed), "--iterations", String(iterations), "--json"]);
    assert.equal(await text("plan-length"), want.length === null ? "none" : want.length.toFixed(6), `${planner} length`);
    assert.equal(await text("plan-checks"), String(want.collision_checks), `${planner} collision checks`);
    assert.equal(await text("plan-states"), String(want.graph_states), `${planner} graph states`);
    assert.equal(await text("plan-iters"), String(want.iterations), `${planner} iterations`);
  }
  await page.evaluate(() => document.querySelector('.player[data-for="sampling"] [data-act="pause"]').click());
  await page.evaluate(() => document.querySelector('.player[data-for="sampling"] [data-act="play"]').click());
  await page.waitForTimeout(300);
  await page.screenshot({ path: join(artefacts, "sampling.png") });
});

await check("bug: the sampling view's world, every bug algorithm equals piano bug --json", async () => {
  await open("bug");
  // Drag the goal from (9, 9) to (9, 2): behind the second wall's lower end.
  let [x, y] = await at("bug-canvas", 9 * 60, 600 - 9 * 60);
  await page.mouse.move(x, y); await page.mouse.down();
  [x, y] = await at("bug-canvas", 9 * 60, 600 - 2 * 60);
  await page.mouse.move(x, y, { steps: 4 }); await page.mouse.up();
  const scene = await page.evaluate(() => { const s = planScene(); s.robot = { type: "point" }; return s; });
  assert.ok(Math.hypot(scene.goal[0] - 9, scene.goal[1] - 2) < 0.1, `goal ${scene.goal}`);
  const file = join(scratch, "bug.scene.json");
  writeFileSync(file, JSON.stringify(scene));
  for (const algo of ["bug0", "bug1", "bug2", "tangent"]) {
    await page.selectOption("#bug-algo", algo);
    await runAndWait("bug-run", "bug-length");
    const want = cli(["bug", file, "--algo", algo, "--json"]);
    assert.equal(await text("bug-status"), want.status, `${algo} status`);
    assert.equal(await text("bug-length"), want.path_length.toFixed(6), `${algo} length`);
  }
  await page.waitForTimeout(500);
  await page.screenshot({ path: join(artefacts, "bug.png") });
});

await check("cspace: set the goal on the torus, plan, numbers equal piano plan --json", async () => {
  await open("cspace");
  await page.waitForFunction(() => window.playground.arm.raster !== null);
  // Shift-drag on the torus canvas sets the goal: 400 px for 2π, centre = (0, 0).
  const [x, y] = await at("cs-torus", 200 - 2.0 / Math.PI * 200, 200 + 0.5 / Math.PI * 200);
  await page.keyboard.down("Shift"); await page.mouse.click(x, y); await page.keyboard.up("Shift");
  const scene = await page.evaluate(() => armScene());
  assert.ok(Math.abs(scene.goal[0] + 2.0) < 0.05 && Math.abs(scene.goal[1] + 0.5) < 0.05, `goal ${scene.goal}`);
  const file = join(scratch, "arm.scene.json");
  writeFileSync(file, JSON.stringify(scene));
  await runAndWait("cs-run", "cs-checks");
  const want = cli(["plan", file, "--planner", "rrt-connect", "--seed", "1", "--iterations", "5000", "--json"]);
  assert.equal(await text("cs-length"), want.length === null ? "none" : want.length.toFixed(6));
  assert.equal(await text("cs-checks"), String(want.collision_checks));
  await page.waitForTimeout(500);
  await page.screenshot({ path: join(artefacts, "cspace.png") });
});

await check("curves: drag a pose, the shown length is the API's closed form", async () => {
  await open("curves");
  await page.waitForFunction(() => window.playground.curve.result !== null);
  // Drag the goal pose from (8.5, 2) to (8, 1.5).
  let [x, y] = await at("curve-canvas", 8.5 * 60, 600 - 2 * 60);
  await page.mouse.move(x, y); await page.mouse.down();
  [x, y] = await at("curve-canvas", 8 * 60, 600 - 1.5 * 60);
  await page.mouse.move(x, y, { steps: 4 }); await page.mouse.up();
  await page.waitForTimeout(300);
  for (const kind of ["dubins", "reeds-shepp"]) {
    await page.selectOption("#curve-kind", kind);
    await page.waitForFunction((k) => window.playground.curve.result && window.playground.curve.result.kind === k, kind);
    const body = await page.evaluate(() => ({ from: window.playground.curve.from, to: window.playground.curve.to }));
    const res = await fetch(`${url}api/curve`, { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify({ kind, ...body, radius: 1 }) });
    const want = await res.json();
    assert.equal(await text("curve-length"), want.length.toFixed(6), kind);
    const d = Math.hypot(body.to[0] - body.from[0], body.to[1] - body.from[1]);
    assert.ok(want.length >= d - 1e-9, "no shorter than the straight line");
  }
  await page.click('.player[data-for="curves"] [data-act="play"]');
  await page.waitForTimeout(500);
  await page.screenshot({ path: join(artefacts, "curves.png") });
});

await check("grid: D* Lite repairs its plan when a wall is painted while it drives", async () => {
  await open("grid");
  // The empty 40 x 30 grid (the page keeps its state between views): start (3, 15), goal (36, 15).
  await page.evaluate(async () => { const m = document.getElementById("grid-map"); m.value = ""; await m.onchange(); });
  await page.selectOption("#grid-algo", "dstar-lite");
  await runAndWait("grid-run", "grid-expansions");
  const before = await page.evaluate(() => window.playground.grid.result.path.length);
  // Stop the robot at its fifth move and paint a wall across its way: column 12, rows 8 to 22.
  await page.click('.player[data-for="grid"] [data-act="reset"]');
  for (let i = 0; i < 5; i++) await page.click('.player[data-for="grid"] [data-act="step"]');
  let [x, y] = await at("grid-canvas", 12 * 20 + 10, 8 * 20 + 10);
  await page.mouse.move(x, y); await page.mouse.down();
  for (let row = 8; row <= 22; row++) { [x, y] = await at("grid-canvas", 12 * 20 + 10, row * 20 + 10); await page.mouse.move(x, y, { steps: 2 }); }
  await page.mouse.up();
  await page.waitForFunction(() => {
    const g = window.playground.grid;
    return g.edits.length === 15 && g.result && g.result.edits_applied === 15;
  }, null, { timeout: 20000 });
  const edits = await page.evaluate(() => window.playground.grid.edits);
  assert.ok(edits.every((e) => e.step === 5 && e.blocked), JSON.stringify(edits));
  assert.equal(await page.locator('.player[data-for="grid"]').getAttribute("data-frame"), "5", "the robot stays where the map changed");
  // The page shows the server's answer to the request with the edits.
  const body = await page.evaluate(() => gridRequest());
  const want = await (await fetch(`${url}api/grid`, { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body) })).json();
  assert.equal(await text("grid-length"), want.length.toFixed(6));
  assert.equal(await text("grid-expansions"), String(want.expansions));
  // The robot's moves after the change keep off the new wall, and it still arrives.
  const path = await page.evaluate(() => window.playground.grid.result.path);
  assert.ok(path.slice(5).every(([cx, cy]) => !(cx === 12 && cy >= 8 && cy <= 22)), "drove through the painted wall");
  assert.deepEqual(path[path.length - 1], [36, 15]);
  assert.ok(path.length >= before, `a detour is no shorter: ${path.length} < ${before}`);
  await page.click('.player[data-for="grid"] [data-act="step"]');
  await page.click('.player[data-for="grid"] [data-act="step"]');
  assert.match(await text("grid-repairs"), /^\d+ of \d+ \(\d+ expansions\)$/);
  await page.screenshot({ path: join(artefacts, "grid-dstar-edit.png") });
});

await check("sampling: RRT*'s best cost streams live; the sampler's dots are the API's", async () => {
  await open("sampling");
  await page.evaluate(() => { window.playground.plane.polygons = [[[4, 4], [6, 4], [6, 6], [4, 6]]]; });
  await page.selectOption("#plan-planner", "rrt-star");
  await page.fill("#plan-iterations", "1000000");
  await page.click("#plan-run");
  await page.waitForFunction(() => /best \d/.test(document.getElementById("plan-live").textContent), null, { timeout: 20000 });
  const live = await page.evaluate(() => window.playground.plane.live);
  assert.ok(live.length > 0 && live.every((p, i) => i === 0 || p[1] < live[i - 1][1]), JSON.stringify(live));
  // The straight line between the page's own start and goal (an earlier step moved the goal).
  const [s, g] = await page.evaluate(() => [window.playground.plane.start, window.playground.plane.goal]);
  const straight = Math.hypot(g[0] - s[0], g[1] - s[1]);
  assert.ok(live.every((p) => p[1] >= straight - 1e-9), `no cost below the straight line ${straight}`);
  await page.screenshot({ path: join(artefacts, "sampling-live-cost.png") });
  await page.click("#plan-cancel");
  await page.waitForFunction(() => document.getElementById("plan-live").textContent === "cancelled", null, { timeout: 5000 });
  for (const sampler of ["uniform", "gaussian", "bridge_test"]) {
    await page.selectOption("#plan-sampler", sampler);
    await runAndWait("plan-samples", "plan-dots");
    // The request the page makes: its own seed and dot count (earlier steps may change them).
    const seed = +(await page.inputValue("#plan-seed"));
    const count = +(await page.inputValue("#plan-dot-count"));
    const body = { scene: await page.evaluate(() => planScene()), sampler, count, seed };
    const want = await (await fetch(`${url}api/samples`, { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify(body) })).json();
    assert.equal(await text("plan-dots"), `${sampler}: ${want.returned} of ${count} calls, ${want.collision_checks} checks`);
    assert.deepEqual(await page.evaluate(() => window.playground.plane.samples.points), want.points);
    await page.screenshot({ path: join(artefacts, `sampling-dots-${sampler}.png`) });
  }
});

await check("cspace: a translating polygon's C-obstacles hold the colliding translations", async () => {
  await open("cspace");
  await page.evaluate(async (w) => { window.playground.plane.polygons = w; await tpRun(); }, WALLS);
  await page.waitForFunction(() => window.playground.tpoly.result !== null);
  // 40 px per unit, y up. Onto the first wall (x 3..4, y 0..6.5): a collision.
  let [x, y] = await at("tp-cspace", 3.5 * 40, 400 - 3 * 40);
  await page.mouse.click(x, y);
  await page.waitForFunction(() => document.getElementById("tp-collides").textContent === "collision", null, { timeout: 10000 });
  assert.equal(await text("tp-inside"), "yes");
  // Into the gap between the walls: free.
  [x, y] = await at("tp-cspace", 5 * 40, 400 - 8 * 40);
  await page.mouse.click(x, y);
  await page.waitForFunction(() => document.getElementById("tp-collides").textContent === "free", null, { timeout: 10000 });
  assert.equal(await text("tp-inside"), "no");
  // The pieces are piano cspace's for the same scene and heading.
  const scene = await page.evaluate(() => tpScene());
  const want = await (await fetch(`${url}api/cobstacles`, { method: "POST", headers: { "content-type": "application/json" }, body: JSON.stringify({ scene, theta: scene.start[2] }) })).json();
  assert.equal(await text("tp-pieces"), String(want.cobstacles.reduce((a, p) => a + p.length, 0)));
  const file = join(scratch, "tpoly.scene.json");
  writeFileSync(file, JSON.stringify(scene));
  const svg = join(scratch, "tpoly.svg");
  const r = spawnSync(piano, ["cspace", file, "--theta", String(scene.start[2]), "--svg", svg], { cwd: repo, encoding: "utf8" });
  assert.equal(r.status, 0, r.stderr);
  const drawn = (readFileSync(svg, "utf8").match(/<polygon[^>]*fill="#8c96a3"/g) || []).length;
  assert.equal(drawn, want.cobstacles.reduce((a, p) => a + p.length, 0), "as many pieces as piano cspace draws");
  await page.screenshot({ path: join(artefacts, "cspace-translating.png") });
});

await check("kinodynamic: the car's plan between the two poses equals piano plan --json", async () => {
  await open("curves");
  await page.evaluate((w) => { window.playground.plane.polygons = w; }, WALLS);
  await page.waitForFunction(() => window.playground.curve.result !== null);
  await page.selectOption("#kino-planner", "kino-rrt");
  await page.fill("#kino-seed", "1");
  await page.fill("#kino-iterations", "3000");
  await runAndWait("kino-run", "kino-checks");
  const scene = await page.evaluate(() => kinoScene());
  const file = join(scratch, "car.scene.json");
  writeFileSync(file, JSON.stringify(scene));
  const want = cli(["plan", file, "--planner", "kino-rrt", "--seed", "1", "--iterations", "3000", "--json"]);
  assert.equal(await text("kino-checks"), String(want.collision_checks));
  assert.equal(await text("kino-states"), String(want.graph_states));
  assert.equal(await text("kino-length"), want.length === null ? "none" : want.length.toFixed(6));
  assert.equal(await text("kino-controls"), want.controls ? String(want.controls.length) : "none");
  if (want.controls) {
    await page.click('.player[data-for="kino"] [data-act="reset"]');
    await page.click('.player[data-for="kino"] [data-act="step"]');
    const u = want.controls[0].control.map((v) => v.toFixed(3)).join(", ");
    assert.equal(await text("kino-now"), `[${u}] for ${want.controls[0].duration.toFixed(2)} s`);
    await page.click('.player[data-for="kino"] [data-act="play"]');
    await page.waitForTimeout(500);
  }
  await page.screenshot({ path: join(artefacts, "kinodynamic.png") });
});

await check("sampling: a long run streams its progress and Cancel stops it", async () => {
  await open("sampling");
  // A wall across the whole square: no planner can solve it, so RRT runs until stopped.
  await page.evaluate(() => { window.playground.plane.polygons = [[[4.8, -1], [5.2, -1], [5.2, 11], [4.8, 11]]]; });
  await page.selectOption("#plan-planner", "rrt");
  await page.fill("#plan-iterations", "1000000");
  await page.click("#plan-run");
  await page.waitForFunction(() => /collision checks/.test(document.getElementById("plan-live").textContent), null, { timeout: 20000 });
  const live = await text("plan-live");
  assert.ok(+live.split(", ")[1].split(" ")[0] > 0, live);
  await page.screenshot({ path: join(artefacts, "sampling-streaming.png") });
  await page.click("#plan-cancel");
  await page.waitForFunction(() => document.getElementById("plan-live").textContent === "cancelled", null, { timeout: 5000 });
  assert.match(await text("plan-error"), /cancelled/);
  // The server is free again: a short run answers.
  await page.evaluate(() => { window.playground.plane.polygons = []; });
  await page.fill("#plan-iterations", "200");
  await runAndWait("plan-run", "plan-checks");
  assert.equal(await text("plan-solved"), "yes");
});

await check("mdp: paint a wall, value iteration sweep by sweep equals piano mdp --json", async () => {
  await open("mdp");
  await page.waitForFunction(() => window.playground.mdp.rows.length === 3);
  // The 4 x 3 world, 200 px cells: paint a wall on the top row's third cell (3,3).
  const [x, y] = await at("mdp-canvas", 2 * 200 + 100, 100);
  await page.mouse.click(x, y);
  const model = await page.evaluate(() => mdpModel());
  assert.deepEqual(model.grid.rows, ["..#+", ".#.-", "S..."]);
  const file = join(scratch, "painted.mdp.json");
  writeFileSync(file, JSON.stringify(model));
  await runAndWait("mdp-run", "mdp-iterations");
  const want = cli(["mdp", file, "--json"]);
  assert.equal(await text("mdp-iterations"), String(want.iterations));
  const start = want.states.indexOf("(1,1)");
  await page.click('.player[data-for="mdp"] [data-act="pause"]');
  await page.evaluate(() => { const p = document.querySelector('.player[data-for="mdp"]'); p.querySelector('[data-act="reset"]').click(); });
  // Frame 3 shows the values after three sweeps: piano mdp --iterations 3.
  for (let i = 0; i < 3; i++) await page.click('.player[data-for="mdp"] [data-act="step"]');
  const three = cli(["mdp", file, "--iterations", "3", "--json"]);
  assert.equal(await text("mdp-start-value"), three.values[start].toFixed(6), "after 3 sweeps");
  assert.equal(await text("mdp-residual"), three.residual.toExponential(3), "residual of sweep 3");
  await page.click('.player[data-for="mdp"] [data-act="play"]');
  await page.waitForFunction(() => { const p = document.querySelector('.player[data-for="mdp"]'); return p.dataset.frame === p.dataset.frames; }, null, { timeout: 30000 });
  assert.equal(await text("mdp-start-value"), want.values[start].toFixed(6), "converged value at the start");
  await page.screenshot({ path: join(artefacts, "mdp.png") });
});

await check("pomdp: tiger with SARSOP, bounds and simulation equal piano pomdp --json", async () => {
  await open("pomdp");
  await page.waitForFunction(() => document.querySelectorAll("#pomdp-model option").length > 1);
  await page.selectOption("#pomdp-model", "tiger");
  for (const [solver, iterations, seed] of [["sarsop", 500, 3], ["pbvi", 30, 2]]) {
    await page.selectOption("#pomdp-solver", solver);
    await page.fill("#pomdp-iterations", String(iterations));
    await page.fill("#pomdp-seed", String(seed));
    await runAndWait("pomdp-run", "pomdp-vectors");
    const want = cli(["pomdp", "fixtures/pomdp/tiger.95.POMDP", "--solver", solver, "--iterations", String(iterations),
      "--seed", String(seed), "--simulate", "100", "--steps", "20", "--json"]);
    const show = (v) => (v === null ? "none" : v.toFixed(6));
    assert.equal(await text("pomdp-lower"), show(want.lower_bound), `${solver} lower bound`);
    assert.equal(await text("pomdp-upper"), show(want.upper_bound), `${solver} upper bound`);
    assert.equal(await text("pomdp-vectors"), String(want.vectors), `${solver} vectors`);
    assert.equal(await text("pomdp-mean"), want.simulated.mean.toFixed(6), `${solver} simulated mean`);
  }
  // Step into the episode: the first step's text names a tiger action and observation.
  await page.click('.player[data-for="pomdp"] [data-act="step"]');
  assert.match(await text("pomdp-step-text"), /^step 1: did (listen|open-left|open-right), observed tiger-(left|right)$/);
  await page.screenshot({ path: join(artefacts, "pomdp.png") });
});

await check("arm: the Panda on box #1, numbers equal piano plan --json, the 3D player steps", async () => {
  await open("arm");
  await page.waitForFunction(() => document.querySelectorAll("#panda-problem option").length > 1);
  await page.selectOption("#panda-problem", "box:1");
  await page.selectOption("#panda-planner", "rrt-connect");
  await page.fill("#panda-seed", "7");
  await page.fill("#panda-iterations", "50000");
  await page.fill("#panda-frames", "30");
  await runAndWait("panda-run", "panda-checks");
  const want = cli(["plan", "fixtures/arm/panda/box.json", "--problem", "1", "--planner", "rrt-connect", "--seed", "7",
    "--iterations", "50000", "--json"]);
  assert.equal(await text("panda-checks"), String(want.collision_checks), "states checked");
  assert.equal(await text("panda-length"), want.length.toFixed(4), "path length");
  assert.equal(await text("panda-iters"), String(want.iterations), "iterations");
  assert.equal(await text("panda-waypoints"), String(want.path.length), "waypoints");
  // The library's player in the frame: reset and three steps show its fourth frame.
  const player = page.frameLocator("#panda-player");
  await player.locator("#label").waitFor();
  await page.click('.player[data-for="arm"] [data-act="reset"]');
  for (let i = 0; i < 3; i++) await page.click('.player[data-for="arm"] [data-act="step"]');
  assert.equal(await player.locator("#label").textContent(), "frame 4 / 30");
  assert.equal(await player.locator("#time").inputValue(), "3");
  await page.click('.player[data-for="arm"] [data-act="play"]');
  await page.waitForFunction(() => { const p = document.querySelector('.player[data-for="arm"]'); return p.dataset.frame === p.dataset.frames; }, null, { timeout: 30000 });
  assert.equal(await player.locator("#label").textContent(), "frame 30 / 30");
  await page.screenshot({ path: join(artefacts, "arm.png") });
});

await check("learn: the local-primitive density on passages_test #1, runs equal piano learn eval --json", async () => {
  const db = join(scratch, "passages.db.json");
  const c = spawnSync(piano, ["learn", "collect", "fixtures/learn/passages_train.json", "--out", db], { cwd: repo, encoding: "utf8" });
  assert.equal(c.status, 0, c.stderr);
  await open("learn");
  await page.waitForFunction(() => document.querySelectorAll("#learn-problem option").length > 1);
  await page.selectOption("#learn-problem", "1");
  await page.selectOption("#learn-sampler", "local");
  await page.fill("#learn-seed", "2");
  await page.fill("#learn-draws", "6000");
  await runAndWait("learn-run", "learn-checks");
  const want = cli(["learn", "eval", "fixtures/learn/passages_test.json", "--db", db, "--problems", "1",
    "--samplers", "uniform,local", "--bias", "0.5", "--seeds", "2", "--iterations", "100000", "--json"]);
  const run = (sampler) => want.runs.find((r) => r.seed === 2 && r.sampler === sampler);
  assert.equal(await text("learn-checks"), String(run("local").checks), "learned: states checked");
  assert.equal(await text("learn-u-checks"), String(run("uniform").checks), "uniform: states checked");
  assert.equal(await text("learn-retrieved"), String(run("local").retrieved), "retrieved configurations");
  // The density crowds the gap: more learned draws land there than uniform ones.
  const [learned, uniform] = (await text("learn-ingap")).split(" / ").map(Number);
  assert.ok(learned > 4 * Math.max(uniform, 1), `in the gap: learned ${learned}, uniform ${uniform}`);
  await page.evaluate(() => document.querySelector('.player[data-for="learn"] [data-act="speed"]').value = 6);
  await page.waitForFunction(() => { const p = document.querySelector('.player[data-for="learn"]'); return p.dataset.frame === p.dataset.frames; }, null, { timeout: 30000 });
  await page.screenshot({ path: join(artefacts, "learn.png") });
});

await check("tamp: the table setting's loop equals piano tamp --json, the log and storyboard step", async () => {
  await open("tamp");
  await page.waitForFunction(() => document.querySelectorAll("#tamp-example option").length > 1);
  await page.selectOption("#tamp-example", "table-setting");
  await page.selectOption("#tamp-planner", "sat");
  await runAndWait("tamp-run", "tamp-status");
  const want = cli(["tamp", "fixtures/tamp/table/domain.pddl", "fixtures/tamp/table/setting-1.pddl",
    "fixtures/tamp/table/table.tamp.json", "--json"]);
  assert.equal(await text("tamp-status"), want.status);
  assert.equal(await text("tamp-task-plans"), String(want.task_plans), "task plans");
  assert.equal(await text("tamp-failures"), String(want.motion_failures), "motion failures");
  assert.equal(await text("tamp-constraints"), String(want.constraints_added), "constraints");
  assert.equal(await text("tamp-length"), String(want.plan.length), "plan length");
  // Step through the log from the start: the first task plan, then its motion failure
  // and the constraint it adds, before the storyboard fills in.
  await page.click('.player[data-for="tamp"] [data-act="reset"]');
  await page.click('.player[data-for="tamp"] [data-act="step"]');
  assert.match(await page.locator("#tamp-log li").first().textContent(), /^Task plan 1 \(/);
  let steps = 1;
  while ((await page.locator("#tamp-log li.failure").count()) === 0 && steps < 50) {
    await page.click('.player[data-for="tamp"] [data-act="step"]'); steps++;
  }
  assert.match(await page.locator("#tamp-log li.failure").first().textContent(), /^Motion planning failed! /);
  assert.equal(await page.locator("#tamp-storyboard").getAttribute("data-panels"), "1", "the start only while plan 1 fails");
  await page.click('.player[data-for="tamp"] [data-act="step"]');
  assert.equal(await page.locator("#tamp-log li.constraint").first().textContent(), `constraint added: ${want.constraints[0]}`);
  await page.click('.player[data-for="tamp"] [data-act="play"]');
  await page.waitForFunction(() => { const p = document.querySelector('.player[data-for="tamp"]'); return p.dataset.frame === p.dataset.frames; }, null, { timeout: 30000 });
  assert.equal(await page.locator("#tamp-storyboard").getAttribute("data-panels"), String(want.plan.length + 1), "every panel at the end");
  assert.match(await page.locator("#tamp-log li").last().textContent(), /^Solved: /);
  await page.screenshot({ path: join(artefacts, "tamp.png"), fullPage: true });
});

await check("no script errors on the page", async () => {
  assert.deepEqual(pageErrors, []);
});

await context.close();
server.kill();
rmSync(profile, { recursive: true, force: true });
rmSync(scratch, { recursive: true, force: true });
const failed = results.filter((r) => r[1] !== "ok");
console.log(`${results.length - failed.length} passed, ${failed.length} failed; screenshots in ${artefacts}`);
process.exit(failed.length ? 1 : 0);
