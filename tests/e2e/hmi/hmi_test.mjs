// The HMI in a real browser (issue 8's test list), run by hmi_e2e.sh with the services up.
//   node hmi_test.mjs picking|job
// picking: load the sample T-joint (placed at its nominal pose in the cell), click three points
//   on its seam, check p1/p2 markers and tool frames where the cad service put them, reorder
//   and remove points. job: also attach the sample scan, run the job, check the verdict, the
//   RMSE shown against the job API, the RAPID program's robtargets; then a deformed part is
//   flagged with no download. Screenshots of every stage go to $HMI_OUT.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { createRequire } from 'node:module';
import path from 'node:path';

const require = createRequire(path.join(path.resolve(process.env.HMI_NODE_MODULES), 'noop.js'));
const { chromium } = require('playwright-core');

const part = process.argv[2];
const ORCH = process.env.SEAMPATH_ORCHESTRATOR_URL, SCAN = process.env.SEAMPATH_SCAN_URL;
const OUT = process.env.HMI_OUT, WORK = process.env.HMI_WORK;
const cell = process.env.HMI_CELL ? JSON.parse(fs.readFileSync(process.env.HMI_CELL, 'utf8')) : null;
const pass = (what) => console.log(`PASS: ${what}`);
class Skip extends Error {}

// --- geometry helpers ----------------------------------------------------------------------
const sub = (a, b) => a.map((v, i) => v - b[i]);
const dot = (a, b) => a.reduce((s, v, i) => s + v * b[i], 0);
const norm = (a) => Math.sqrt(dot(a, a));
const unit = (a) => a.map((v) => v / norm(a));
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const dist = (a, b) => norm(sub(a, b));
function rotate([w, x, y, z], v) {  // q v q*, quaternion [w, x, y, z]
  const t = cross([x, y, z], v).map((c) => 2 * c);
  return v.map((c, i) => c + w * t[i] + cross([x, y, z], t)[i]);
}
const place = (pose, p) => rotate(pose.quaternion, p).map((c, i) => c + pose.position[i]);

// The CAD's nominal placement: the demo cell's (issue 7), else the same numbers
// (tools/workpiece/src/demo_cell.cpp: 600, −100, 0, turned 30° about z).
const nominal = cell?.nominal_pose ??
  { position: [600, -100, 0], quaternion: [Math.cos(Math.PI / 12), 0, 0, Math.sin(Math.PI / 12)] };
// The +y seam of the T-joint (tools/workpiece/tjoint.hpp): y = web_thickness/2, z = flange_thickness.
const seam = [40, 100, 160].map((x) => place(nominal, [x, 5, 10]));

// With launch.sh --auth (the job part): the operator and viewer tokens of its env file.
const TOKEN = process.env.SEAMPATH_TOKEN ?? '', VIEWER_TOKEN = process.env.SEAMPATH_VIEWER_TOKEN ?? '';
const auth = (base) => (TOKEN && base === ORCH ? { Authorization: `Bearer ${TOKEN}` } : {});

async function api(method, target, body, base = ORCH) {
  const res = await fetch(base + target, {
    method, body: body === undefined ? undefined : JSON.stringify(body),
    headers: { ...auth(base), ...(body === undefined ? {} : { 'Content-Type': 'application/json' }) },
  });
  const text = await res.text();
  if (!res.ok) throw new Error(`${method} ${target}: ${res.status} ${text}`);
  return text ? JSON.parse(text) : null;
}

// --- the browser ---------------------------------------------------------------------------
let shot = 0;
async function screenshot(page, name) {
  const file = path.join(OUT, `${String(++shot).padStart(2, '0')}-${name}.png`);
  await page.screenshot({ path: file });
  console.log(`screenshot: ${file}`);
}
// Waits for a predicate run in the page (as a function: the page's CSP forbids eval of strings);
// each one also waits for window.seampathState.busy === 0, no HMI request in flight.
const idle = (page, predicate, arg = null, timeout = 30_000) =>
  page.waitForFunction(predicate, arg, { timeout, polling: 50 });

const browser = await chromium.launch({
  executablePath: process.env.HMI_CHROMIUM,
  headless: true,
  // WebGL on the CPU (no GPU here); nothing but loopback is reachable, so no background traffic.
  args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
});
const pageErrors = [];
try {
  const context = await browser.newContext({ viewport: { width: 1400, height: 900 }, acceptDownloads: true });
  const page = await context.newPage();
  page.on('pageerror', (e) => pageErrors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') console.log(`browser console: ${m.text()}`); });

  await page.goto(`${ORCH}/`);
  if (!TOKEN) {
    await page.waitForFunction(() => document.getElementById('who').textContent.length > 0);
    assert.match(await page.textContent('#who'), /open server/);
    pass('the HMI is served at / and signs in to the open local API');
  } else {
    // A wrong token is refused; a viewer may sign in but not upload; the operator may.
    const signIn = async (token) => {
      await page.waitForSelector('#sign-in[open]');
      await page.fill('#token', token);
      await page.click('#sign-in-button');
    };
    await signIn('not-a-token');
    await page.waitForFunction(() => document.getElementById('sign-in-error').textContent.includes('not accepted'));
    await signIn(VIEWER_TOKEN);
    await page.waitForFunction(() => !document.getElementById('sign-in').open &&
      document.getElementById('who').textContent.includes('signed in'));
    await page.setInputFiles('#cad-file', path.join(WORK, 'tjoint.ply'));
    await idle(page, () => window.seampathState.busy === 0 && document.getElementById('message').classList.contains('error'));
    assert.match(await page.textContent('#message'), /may only look/);
    await screenshot(page, 'viewer-token-refused');
    await page.click('#sign-out');
    await signIn(TOKEN);
    await page.waitForFunction(() => !document.getElementById('sign-in').open &&
      document.getElementById('who').textContent.includes('signed in'));
    assert.equal(await page.evaluate(() => sessionStorage.getItem('seampath.token')), TOKEN);
    pass('sign-in: a wrong token refused, the viewer token may not upload (said in words), the operator token kept in sessionStorage');
  }

  // 1. Load the CAD: upload → proxy load → drawn from the stored bytes.
  await page.fill('#cad-pose', JSON.stringify(nominal));
  await page.setInputFiles('#cad-file', path.join(WORK, 'tjoint.ply'));
  await idle(page, () => { const s = window.seampathState; return s.busy === 0 && s.cad?.name === 'tjoint.ply'; });
  const cad = await page.evaluate(() => window.seampathState.cad);
  const summary = await api('GET', `/v1/hmi/meshes/${cad.meshId}`);
  assert.deepEqual(cad.bbox, summary.bbox);
  assert.match(await page.textContent('#cad-info'), /triangles/);
  assert.doesNotMatch(await page.textContent('#message'), /disagree/);  // the drawing matches cad's box
  await screenshot(page, 'cad-loaded');
  pass(`T-joint loaded at its nominal pose: mesh ${cad.meshId}, box ${JSON.stringify(cad.bbox)}`);

  // 2. Three clicks on the seam, each where the seam point appears on the screen.
  for (let k = 0; k < 3; k++) {
    const s = await page.evaluate((p) => window.seampathState.toScreen(p), seam[k]);
    await page.mouse.click(s.x, s.y);
    await idle(page, (n) => { const s = window.seampathState; return s.busy === 0 && s.controlPoints.length === n; }, k + 1);
  }
  const checkPath = async (expectedSeam) => {
    const { cps, markers, rays } = await page.evaluate(() => ({
      cps: window.seampathState.controlPoints, markers: window.seampathState.markers, rays: window.seampathState.rays }));
    assert.equal(cps.length, expectedSeam.length);
    const fromApi = await api('POST', `/v1/hmi/meshes/${cad.meshId}/path`, { rays });
    assert.deepEqual(cps, fromApi.control_points);  // what the HMI holds is what cad computes
    cps.forEach((cp, i) => {
      assert.ok(dist(cp.p2, expectedSeam[i]) < 1.5, `p2 ${cp.p2} is ${dist(cp.p2, expectedSeam[i])} mm off the seam point ${expectedSeam[i]}`);
      // DESIGN.md §3: p1 lies on the bounding box grown by the 10 mm clearance.
      const onBox = [0, 1, 2].some((a) => Math.abs(cp.p1[a] - (cad.bbox.min[a] - 10)) < 1e-6 || Math.abs(cp.p1[a] - (cad.bbox.max[a] + 10)) < 1e-6);
      assert.ok(onBox, `p1 ${cp.p1} lies on the bounding box grown by 10 mm`);
      const p1 = markers.filter((m) => m.kind === 'p1')[i], p2 = markers.filter((m) => m.kind === 'p2')[i];
      assert.ok(dist(p1.position, cp.p1) < 1e-6 && dist(p2.position, cp.p2) < 1e-6, 'markers drawn at p1 and p2');
      const frame = markers.find((m) => m.kind === 'frame' && m.index === i);
      assert.ok(dist(frame.position, cp.weld.position) < 1e-6 && dist(cp.weld.position, cp.p2) < 1e-9, 'frame at the weld point');
      const { x, y, z } = frame.axes;
      assert.ok(dot(x, unit(sub(cp.p2, cp.p1))) > 1 - 1e-9, 'frame x along u = p2 − p1');
      assert.ok(Math.abs(dot(x, y)) < 1e-9 && dist(cross(x, y), z) < 1e-9, 'frame right-handed and orthonormal');
    });
  };
  await checkPath(seam);
  await screenshot(page, 'three-points-picked');
  await page.click('button[data-view=top]');  // from above, p1 (blue, on the box) and p2 (green) part
  await screenshot(page, 'three-points-from-above');
  await page.click('button[data-view=iso]');
  pass('three clicks on the seam: p1 on the bounding box grown by 10 mm, p2 within 1.5 mm of the seam, frames x ∥ u, drawn where cad put them');

  // Reorder and remove: the frames follow (q depends on the order).
  await page.click('#points li:nth-child(1) button[title="move down"]');
  await idle(page, (p) => { const s = window.seampathState; return s.busy === 0 && Math.abs(s.controlPoints[0].p2[0] - p[0]) < 2; }, seam[1]);
  await checkPath([seam[1], seam[0], seam[2]]);
  await page.click('#points li:nth-child(2) button[title="move up"]');
  await idle(page, (p) => { const s = window.seampathState; return s.busy === 0 && Math.abs(s.controlPoints[0].p2[0] - p[0]) < 2; }, seam[0]);
  await page.click('#points li:nth-child(3) button[title="remove"]');
  await idle(page, () => { const s = window.seampathState; return s.busy === 0 && s.controlPoints.length === 2; });
  await checkPath(seam.slice(0, 2));
  const s3 = await page.evaluate((p) => window.seampathState.toScreen(p), seam[2]);
  await page.mouse.click(s3.x, s3.y);
  await idle(page, () => { const s = window.seampathState; return s.busy === 0 && s.controlPoints.length === 3; });
  await checkPath(seam);
  pass('points reordered, removed and added again; path and frames recomputed each time');

  // A click beside the part is a miss, said in words, and adds nothing.
  await page.mouse.click(990, 70);  // the top-right corner of the view, beside the part
  await idle(page, () => window.seampathState.busy === 0);
  assert.match(await page.textContent('#message'), /missed the part/);
  assert.equal(await page.evaluate(() => window.seampathState.controlPoints.length), 3);
  pass('a click off the part says it missed and adds no point');

  if (part === 'job') await runJobs(page, checkPath);
  assert.deepEqual(pageErrors, [], 'no uncaught errors in the page');
} catch (e) {
  if (!(e instanceof Skip)) throw e;
  console.log(`SKIP: ${e.message}`);
  process.exitCode = 77;
} finally {
  await browser.close();
}

// --- the job part --------------------------------------------------------------------------
async function simulateScan(plyFile, name) {
  const bytes = fs.readFileSync(plyFile);
  const up = await fetch(`${ORCH}/v1/artifacts`, { method: 'POST', body: bytes, headers: { ...auth(ORCH), 'Content-Type': 'application/ply' } });
  const mesh = (await up.json()).id;
  const sim = await api('POST', '/v1/scans/simulate', {
    mesh, units: 'mm', mesh_pose: cell.true_pose, calibration: cell.calibration, robot_pose: cell.robot_pose,
    hand_eye: cell.hand_eye, options: { noise_sigma: 2 },
  }, SCAN);
  const png = Buffer.from(await (await fetch(`${ORCH}/v1/artifacts/${sim.image}`, { headers: auth(ORCH) })).arrayBuffer());
  fs.writeFileSync(path.join(WORK, `${name}.png`), png);
  fs.writeFileSync(path.join(WORK, `${name}.json`),
    JSON.stringify({ calibration: cell.calibration, robot_pose: cell.robot_pose, hand_eye: cell.hand_eye }));
}

async function attachScan(page, name) {
  await page.evaluate(() => document.querySelectorAll('#scans button').forEach((b) => b.click()));
  await page.setInputFiles('#scan-image', path.join(WORK, `${name}.png`));
  await page.setInputFiles('#scan-settings', path.join(WORK, `${name}.json`));
  await page.click('#add-scan');
  await idle(page, () => { const s = window.seampathState; return s.busy === 0 && s.scans.length === 1; });
}

async function submitAndWait(page, label) {
  await page.fill('#job-label', label);
  await page.click('#submit-job');
  await page.waitForFunction(() => ['succeeded', 'flagged', 'failed', 'cancelled'].includes(
    document.getElementById('verdict').dataset.state) && window.seampathState.busy === 0, null, { timeout: 120_000 });
  await page.locator('#rmse').scrollIntoViewIfNeeded();  // verdict and RMSE in the screenshot
  const id = await page.evaluate(() => window.seampathState.job.id);
  return api('GET', `/v1/jobs/${id}`);
}

async function runJobs(page, checkPath) {
  const jobsApi = await fetch(`${ORCH}/v1/jobs?limit=1`, { headers: auth(ORCH) });
  if (jobsApi.status === 404) {
    throw new Skip('the orchestrator has no jobs API yet (issue 7)');
  }
  await simulateScan(path.join(WORK, 'tjoint.ply'), 'scan');
  await simulateScan(path.join(WORK, 'tjoint-deformed.ply'), 'scan-deformed');
  await attachScan(page, 'scan');
  // Pick again from the Scanner view, as an operator checking what the scanner sees would: the
  // approach vectors u then run along its lines of sight. (Picks from the iso view pass too.)
  await page.click('button[data-view=scanner]');
  await page.click('#clear-points');
  await idle(page, () => { const s = window.seampathState; return s.busy === 0 && s.controlPoints.length === 0; });
  for (let k = 0; k < 3; k++) {
    const s = await page.evaluate((p) => window.seampathState.toScreen(p), seam[k]);
    await page.mouse.click(s.x, s.y);
    await idle(page, (n) => { const s = window.seampathState; return s.busy === 0 && s.controlPoints.length === n; }, k + 1);
  }
  await checkPath(seam);
  await screenshot(page, 'scan-attached-picked-from-scanner');

  const job = await submitAndWait(page, 'tjoint-e2e');
  await screenshot(page, 'job-result');
  assert.equal(job.state, 'succeeded', `job ${job.id}: ${JSON.stringify(job.error ?? job.result?.reasons)}`);
  assert.match(await page.textContent('#verdict'), /OK to weld/);
  for (const [key, row] of [['global_rmse_mm', 'global'], ['local_rmse_mm', 'local']]) {
    const cell = await page.$(`#rmse tr[data-rmse=${row}] td[data-value]`);
    assert.equal(Number(await cell.getAttribute('data-value')), job.result[key], `${row} RMSE shown = job API`);
    assert.equal(await cell.textContent(), `${job.result[key].toFixed(3)} mm`);
  }
  pass(`job ${job.id} succeeded; RMSE shown equal the API (global ${job.result.global_rmse_mm}, local ${job.result.local_rmse_mm})`);
  const kinds = await page.evaluate(() => window.seampathState.result);
  assert.ok(kinds.includes('scan') && kinds.includes('registered-cad') && kinds.includes('translated-point'));

  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#downloads a[data-program=rapid]')]);
  const rapid = fs.readFileSync(await download.path(), 'utf8');
  fs.writeFileSync(path.join(OUT, download.suggestedFilename()), rapid);
  const targets = [...rapid.matchAll(/robtarget\s+\w+\s*:=\s*\[\s*\[([^\]]+)\]/g)].map((m) => m[1].split(',').map(Number));
  assert.ok(targets.length >= job.result.control_points.length, `RAPID has robtargets: ${rapid.slice(0, 400)}`);
  for (const cp of job.result.control_points) {
    assert.ok(targets.some((t) => dist(t, cp.translated) < 0.01), `a robtarget at the translated point ${cp.translated}`);
  }
  pass(`RAPID download (${download.suggestedFilename()}): a robtarget at each of the ${job.result.control_points.length} translated points`);

  await attachScan(page, 'scan-deformed');
  const flagged = await submitAndWait(page, 'tjoint-deformed-e2e');
  await screenshot(page, 'job-flagged');
  assert.equal(flagged.state, 'flagged');
  assert.match(await page.textContent('#verdict'), /Do not weld/);
  assert.equal(await page.$$eval('#downloads a', (a) => a.length), 0, 'a flagged job offers no download');
  assert.ok(await page.$$eval('#reasons li', (li) => li.length) > 0, 'the flagged verdict says why');
  pass(`deformed part: job ${flagged.id} flagged, reasons shown, no download`);

  await page.click('#jobs-panel summary');
  await page.click('#refresh-jobs');
  await page.waitForFunction(() => document.querySelectorAll('#jobs tr').length >= 2);
  await screenshot(page, 'job-list');
  pass('job list shows both jobs');
}
