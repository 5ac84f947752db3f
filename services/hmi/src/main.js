// The HMI's wiring: sign-in, CAD loading, picking, scans, job submission, results, job list.
import './style.css';
import { api, ApiError, extensionOf, session } from './api.js';
import { parseGeometry, placementMatrix, Viewer } from './viewer.js';
import { onSurfaceClick, WeldPath } from './picking.js';
import {
  buildJobRequest, follow, isFinal, newIdempotencyKey, programLinks, progress, reasonLines, resultArtifacts, stepName,
  verdictOf,
} from './job.js';

const $ = (id) => document.getElementById(id);
const MESH_FORMATS = ['stl', 'obj', 'ply', 'gltf', 'glb', 'off', '3mf'];
const state = { cad: null, scans: [], job: null, busy: 0, follower: null };

const viewer = new Viewer($('view'));
const path = new WeldPath($('points'), (points) => viewer.setControlPoints(points));
path.onError = (e) => say(e.message, 'error');

function say(text, kind = '') {
  const m = $('message');
  m.textContent = text;
  m.className = kind;
}

// Runs an action with a busy count (tests wait for it) and plain-language errors.
async function act(action) {
  state.busy++;
  try {
    return await action();
  } catch (e) {
    say(e instanceof ApiError || e instanceof Error ? e.message : String(e), 'error');
    if (e instanceof ApiError && e.status === 401) showSignIn(e.message);
    return undefined;
  } finally {
    state.busy--;
  }
}

// --- sign-in -------------------------------------------------------------------------------
function showSignIn(error = '') {
  $('sign-in-error').textContent = error;
  if (!$('sign-in').open) $('sign-in').showModal();
}
function signedIn() {
  $('who').textContent = session.token ? 'signed in with a token' : 'open server (no token needed)';
  $('sign-out').hidden = !session.token;
  refreshJobs();
}
$('sign-in-form').addEventListener('submit', async (e) => {
  e.preventDefault();
  session.signIn($('token').value.trim());
  try {
    await api.checkToken();
    $('sign-in').close();
    signedIn();
  } catch (err) {
    session.signOut();
    $('sign-in-error').textContent = err.message;
  }
});
$('sign-out').addEventListener('click', () => {
  session.signOut();
  $('who').textContent = '';
  $('sign-out').hidden = true;
  showSignIn();
});

async function start() {
  if (!session.signedIn) session.signIn('');  // try the open API first
  try {
    await api.checkToken();
    signedIn();
  } catch (e) {
    session.signOut();
    showSignIn(e.status === 401 ? '' : e.message);
  }
}

// --- CAD -----------------------------------------------------------------------------------
function readPose() {
  const text = $('cad-pose').value.trim();
  if (!text) return null;
  let pose;
  try { pose = JSON.parse(text); } catch { throw new Error('The placement is not valid JSON.'); }
  if (!Array.isArray(pose.position) || !Array.isArray(pose.quaternion)) {
    throw new Error('The placement needs "position": [x, y, z] and "quaternion": [w, x, y, z].');
  }
  return pose;
}

async function loadCad(file) {
  const format = extensionOf(file.name);
  if (!MESH_FORMATS.includes(format)) throw new Error(`${file.name}: use an STL, PLY, OBJ, glTF/GLB, OFF or 3MF file.`);
  const units = $('cad-units').value, pose = readPose();
  say(`Uploading ${file.name}…`);
  const artifact = await api.upload(file);
  const mesh = await api.loadMesh({ artifact: artifact.id, units, format, ...(pose && { pose }) });
  // The bytes come back from the store, so the drawing is of exactly what the job will use.
  const geometry = await parseGeometry(await api.artifactBytes(artifact.id), format);
  state.cad = { name: file.name, artifact: artifact.id, units, format, pose, meshId: mesh.mesh_id, bbox: mesh.bbox,
    triangles: mesh.triangles };
  state.cadGeometryFormat = geometry ? 'drawn' : 'not drawn';
  let note = '';
  if (geometry) {
    const box = viewer.showCad(geometry, placementMatrix(units, pose));
    const off = Math.max(...[0, 1, 2].map((i) => Math.max(Math.abs(box.min.getComponent(i) - mesh.bbox.min[i]),
      Math.abs(box.max.getComponent(i) - mesh.bbox.max[i]))));
    if (off > 1e-3 * box.getSize(box.min.clone()).length() + 1e-6) note = ' The drawing and the CAD service disagree on the size: check the units.';
  } else {
    note = ' This format is used as it is but not drawn here.';
  }
  $('drop-hint').hidden = true;
  const [lo, hi] = [mesh.bbox.min, mesh.bbox.max].map((p) => p.map((v) => v.toFixed(1)).join(', '));
  $('cad-info').textContent = `${file.name}: ${mesh.triangles} triangles, box [${lo}] – [${hi}] mm.`;
  path.reset(mesh.mesh_id);
  clearJobView();
  say(`${file.name} loaded. Click on the part to add control points.${note}`, note ? 'error' : 'ok');
}

// The picker is emptied after each choice, so choosing the same file again (after an error, or
// with another placement) loads it again; a change of units reloads the last file.
function chooseCad(f) {
  state.cadFile = f;
  act(() => loadCad(f));
}
$('cad-file').addEventListener('change', (e) => {
  const f = e.target.files[0];
  e.target.value = '';
  if (f) chooseCad(f);
});
$('cad-units').addEventListener('change', () => { if (state.cadFile) chooseCad(state.cadFile); });
const view = $('view');
view.addEventListener('dragover', (e) => { e.preventDefault(); view.classList.add('drag'); });
view.addEventListener('dragleave', () => view.classList.remove('drag'));
view.addEventListener('drop', (e) => {
  e.preventDefault();
  view.classList.remove('drag');
  const f = e.dataTransfer.files[0];
  if (f) chooseCad(f);
});
document.querySelectorAll('#view-buttons button').forEach((b) => b.addEventListener('click', () => {
  if (b.dataset.view !== 'scanner') return viewer.view(b.dataset.view);
  const scan = state.scans.find((s) => s.kind === 'image');
  if (!scan) return say('Attach a stripe scan first: the view is that of its scanner.', 'error');
  viewer.lookFromScanner(scan.entry);
  return say('Seen from the scanner: points picked here approach the seam as the scanner sees it.', 'ok');
}));

// --- picking -------------------------------------------------------------------------------
onSurfaceClick(viewer.renderer.domElement, (x, y) => act(async () => {
  if (!state.cad) throw new Error('Load a CAD model first.');
  const hit = await path.add(viewer.rayAt(x, y));
  if (!hit) say('That click missed the part; click on its surface.', 'error');
  else say(`Control point ${path.points.length} added at ${hit.p2.map((v) => v.toFixed(1)).join(', ')} mm.`, 'ok');
}));
$('clear-points').addEventListener('click', () => act(() => path.update([])));

// --- scans ---------------------------------------------------------------------------------
const IDENTITY = { position: [0, 0, 0], quaternion: [1, 0, 0, 0] };
async function readScanSettings(file) {
  let doc;
  try { doc = JSON.parse(await file.text()); } catch { throw new Error(`${file.name} is not valid JSON.`); }
  if (doc.calibration) {
    if (!doc.robot_pose || !doc.hand_eye) throw new Error(`${file.name} needs robot_pose and hand_eye next to the calibration.`);
    return { calibration: doc.calibration, robot_pose: doc.robot_pose, hand_eye: doc.hand_eye, note: '' };
  }
  if ('Ds' in doc) return { calibration: doc, robot_pose: IDENTITY, hand_eye: IDENTITY, note: ' (no robot pose in the file: scanner frame = base frame)' };
  throw new Error(`${file.name} holds no scanner calibration (Ds, Dp, W, P, …).`);
}

function renderScans() {
  $('scans').replaceChildren(...state.scans.map((s, i) => {
    const li = document.createElement('li');
    const label = document.createElement('span');
    label.textContent = `${s.kind === 'cloud' ? 'cloud' : 'stripe scan'}: ${s.name}${s.note}`;
    const rm = document.createElement('button');
    rm.textContent = '✕';
    rm.title = 'remove';
    rm.addEventListener('click', () => { state.scans.splice(i, 1); renderScans(); });
    li.append(label, rm);
    return li;
  }));
}

$('add-scan').addEventListener('click', () => act(async () => {
  const image = $('scan-image').files[0], settings = $('scan-settings').files[0];
  if (!image || !settings) throw new Error('Choose the stripe image and its calibration JSON.');
  const s = await readScanSettings(settings);
  const art = await api.upload(image);
  state.scans.push({ kind: 'image', name: image.name, note: s.note,
    entry: { image: art.id, calibration: s.calibration, robot_pose: s.robot_pose, hand_eye: s.hand_eye } });
  renderScans();
  say(`Scan ${image.name} attached.`, 'ok');
}));
$('add-cloud').addEventListener('click', () => act(async () => {
  const file = $('cloud-file').files[0];
  if (!file) throw new Error('Choose a point cloud file (PLY, PCD or XYZ).');
  const format = extensionOf(file.name);
  const art = await api.upload(file);
  state.scans.push({ kind: 'cloud', name: file.name, note: '',
    entry: { cloud: art.id, units: $('cloud-units').value, ...(['ply', 'pcd', 'xyz'].includes(format) && { format }) } });
  renderScans();
  say(`Point cloud ${file.name} attached.`, 'ok');
}));

// --- jobs ----------------------------------------------------------------------------------
function clearJobView() {
  state.follower?.abort();
  state.job = null;
  for (const id of ['steps', 'reasons', 'downloads']) $(id).replaceChildren();
  $('verdict').textContent = '';
  $('verdict').className = '';
  $('rmse').hidden = true;
  $('legend').hidden = true;
  $('show-nominal-label').hidden = true;
  $('progress-bar').style.width = '0';
  viewer.clearResult();
}

function renderJob(job) {
  state.job = job;
  $('progress-bar').style.width = `${Math.round(progress(job) * 100)}%`;
  $('steps').replaceChildren(...(job.steps ?? []).map((s) => {
    const li = document.createElement('li');
    li.className = s.state;
    li.dataset.step = s.name;
    li.textContent = `${stepName(s.name)} — ${s.state}${s.attempt > 1 ? ` (attempt ${s.attempt})` : ''}`;
    return li;
  }));
  const v = verdictOf(job);
  $('verdict').textContent = v.text;
  $('verdict').className = v.cls;
  $('verdict').dataset.state = job.state;
}

function rmseRow(name, value, limit) {
  const tr = document.createElement('tr');
  const ok = value !== null && value !== undefined && value <= limit;
  const cells = [name, value ?? '—', `≤ ${limit} mm`, value === null || value === undefined ? '' : ok ? 'within' : 'OVER'];
  cells.forEach((text, i) => {
    const td = document.createElement('td');
    td.textContent = i === 1 && typeof value === 'number' ? `${value.toFixed(3)} mm` : String(text);
    if (i === 1 && typeof value === 'number') td.dataset.value = String(value);
    if (i === 3) td.className = ok ? 'good' : 'bad';
    tr.append(td);
  });
  tr.dataset.rmse = name.startsWith('Global') ? 'global' : 'local';
  return tr;
}

async function showOutcome(job) {
  const r = job.result;
  if (!r) return;
  const limits = { global_rmse_mm: 0.5, local_rmse_mm: 0.5, ...(job.request?.thresholds ?? {}) };
  $('rmse').replaceChildren(rmseRow('Global RMSE', r.global_rmse_mm, limits.global_rmse_mm),
    rmseRow('Local RMSE', r.local_rmse_mm, limits.local_rmse_mm));
  $('rmse').hidden = false;
  $('reasons').replaceChildren(...reasonLines(r).map((t) => Object.assign(document.createElement('li'), { textContent: t })));
  $('downloads').replaceChildren(...(job.state === 'succeeded' ? await programLinks(job) : []));
  const arts = resultArtifacts(job);
  const scanId = arts.scanMesh ?? arts.scanCloud;
  const scan = scanId ? await parseGeometry(await api.artifactBytes(scanId), 'ply') : null;
  let residuals = null;
  if (arts.residuals) {
    const geometry = await parseGeometry(await api.artifactBytes(arts.residuals), 'ply');
    if (geometry?.getAttribute('residual')) {
      const max = Math.max(limits.global_rmse_mm * 3, 1e-3);
      residuals = { geometry, max };
      $('legend').innerHTML = '';
      $('legend').append(Object.assign(document.createElement('div'), { textContent: 'distance to scan (mm)' }),
        Object.assign(document.createElement('div'), { className: 'bar' }));
      const ticks = Object.assign(document.createElement('div'), { className: 'ticks' });
      [0, max / 3, 2 * max / 3, max].forEach((t) => ticks.append(Object.assign(document.createElement('span'), { textContent: t.toFixed(2) })));
      $('legend').append(ticks);
      $('legend').hidden = false;
    }
  }
  viewer.showResult({ scan, transform: r.transform, controlPoints: r.control_points, residuals, showNominal: $('show-nominal').checked });
  $('show-nominal-label').hidden = false;
}
$('show-nominal').addEventListener('change', (e) => viewer.setNominalVisible(e.target.checked));

async function watch(id) {
  clearJobView();
  const controller = new AbortController();
  state.follower = controller;
  const job = await follow(id, renderJob, controller.signal);
  if (controller.signal.aborted) return;
  renderJob(job);
  if (isFinal(job.state)) await showOutcome(job);
  refreshJobs();
}

let submitKey = null;  // one key per set-up: a retried click after a lost answer is the same job
$('submit-job').addEventListener('click', () => act(async () => {
  const formats = [...document.querySelectorAll('#formats input:checked')].map((i) => i.value);
  const request = buildJobRequest({
    cad: state.cad, rays: path.rays, scans: state.scans, formats, label: $('job-label').value.trim(),
    thresholds: { global_rmse_mm: Number($('global-limit').value), local_rmse_mm: Number($('local-limit').value) },
    view: { eye: viewer.camera.position.toArray(), target: viewer.controls.target.toArray() },
  });
  const text = JSON.stringify(request);
  if (!submitKey || submitKey.text !== text) submitKey = { text, key: newIdempotencyKey() };
  $('submit-job').disabled = true;
  try {
    const accepted = await api.submitJob(request, submitKey.key);
    say(`Job ${accepted.id.slice(0, 8)} submitted.`, 'ok');
    submitKey = null;
    await watch(accepted.id);
  } finally {
    $('submit-job').disabled = false;
  }
}));

async function refreshJobs() {
  let list;
  try { list = await api.jobs(); } catch { return; }  // no jobs API yet, or signed out
  $('jobs').replaceChildren(...list.jobs.map((j) => {
    const tr = document.createElement('tr');
    tr.dataset.job = j.id;
    for (const text of [j.created_at.slice(11, 19), j.label ?? j.id.slice(0, 8), j.state, j.verdict ?? '']) {
      tr.append(Object.assign(document.createElement('td'), { textContent: text }));
    }
    tr.addEventListener('click', () => act(() => openJob(j.id)));
    return tr;
  }));
}
$('refresh-jobs').addEventListener('click', () => refreshJobs());

// An earlier job: its CAD is drawn from the job's own request when it is not the one loaded.
async function openJob(id) {
  const job = await api.job(id);
  const cad = job.request?.cad;
  if (cad && cad.artifact !== state.cad?.artifact) {
    const format = cad.format ?? 'stl';
    const geometry = await parseGeometry(await api.artifactBytes(cad.artifact), format);
    if (geometry) viewer.showCad(geometry, placementMatrix(cad.units ?? 'mm', cad.pose));
    state.cad = null;  // picking needs a fresh load of a file
    path.reset(null);
  }
  await watch(id);
}

// Read-only view of the state for the browser tests (and for debugging in the console).
const copy = (v) => (v === undefined ? undefined : structuredClone(v));
window.seampathState = Object.freeze({
  get cad() { return copy(state.cad); },
  get controlPoints() { return copy(path.points); },
  get rays() { return copy(path.rays); },
  get markers() { return viewer.drawnMarkers(); },
  get result() { return viewer.resultGroup.children.map((o) => o.userData.kind); },
  get scans() { return copy(state.scans.map((s) => s.entry)); },
  get job() { return copy(state.job); },
  get busy() { return state.busy; },
  toScreen: (p) => viewer.toScreen(p),
});

start();
