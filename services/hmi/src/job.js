// A welding job (DESIGN.md §5): the request from what the operator set up, its steps followed
// live, and the outcome in words a welder reads at a glance.
import { api } from './api.js';

const FINAL = new Set(['succeeded', 'flagged', 'failed', 'cancelled']);
export const isFinal = (state) => FINAL.has(state);

const STEP_NAMES = {
  load_mesh: 'Load the CAD model', path: 'Tool frames of the weld path', visible: 'Visible CAD surface',
  merge: 'Merge the scans', verify: 'Match CAD to scan, check RMSE', export: 'Write the robot programs',
  load_scan_mesh: 'Scanned surface',
};
export function stepName(name) {
  const scan = name.match(/^scan_(\d+)$/);
  return scan ? `Read scan ${Number(scan[1]) + 1}` : STEP_NAMES[name] ?? name;
}

// The job request of DESIGN.md §5 from the HMI's state; throws an Error with a plain message.
export function buildJobRequest({ cad, rays, scans, thresholds, formats, label, view }) {
  if (!cad) throw new Error('Load a CAD model first.');
  if (!rays.length) throw new Error('Click at least one control point on the part.');
  if (!scans.length) throw new Error('Attach a scan (a stripe image with its calibration, or a point cloud).');
  if (!formats.length) throw new Error('Choose at least one robot program format.');
  for (const [name, v] of Object.entries(thresholds)) {
    if (!(v > 0)) throw new Error(`The ${name.replace(/_/g, ' ')} limit must be a positive number of millimetres.`);
  }
  const job = {
    cad: { artifact: cad.artifact, units: cad.units, ...(cad.format && { format: cad.format }), ...(cad.pose && { pose: cad.pose }) },
    path: { rays },
    scans: scans.map((s) => s.entry),
    thresholds,
    export: { formats },
  };
  if (label) job.label = label;
  // Clouds carry no camera: the visible CAD surface is then seen from the operator's view.
  if (scans.every((s) => s.kind === 'cloud')) job.view = view;
  return job;
}

export function newIdempotencyKey() {
  const bytes = crypto.getRandomValues(new Uint8Array(16));  // works outside secure contexts too
  return Array.from(bytes, (b) => b.toString(16).padStart(2, '0')).join('');
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// Follows a job until it ends: the server-sent events (long-poll form, with the Bearer header)
// say when something changed, then the job is read again. Without an events route, it polls
// GET /v1/jobs/{id} every 500 ms. onJob gets every fresh job document.
export async function follow(id, onJob, signal) {
  let job = await api.job(id);
  onJob(job);
  let after = 0, useEvents = true;
  while (!isFinal(job.state) && !signal?.aborted) {
    if (useEvents) {
      try {
        const { done, events } = await api.events(id, after, signal);
        for (const e of events) after = Math.max(after, Number(e.id) || after);
        if (!done && !events.length) await sleep(500);  // the server answered at once with nothing
      } catch (e) {
        if (e.name === 'AbortError') return job;
        if (e.status === 404 || e.status === 405) useEvents = false;
        else await sleep(1000);
      }
    } else {
      await sleep(500);
    }
    job = await api.job(id);
    onJob(job);
  }
  return job;
}

export function progress(job) {
  if (isFinal(job.state)) return 1;
  const steps = job.steps ?? [];
  if (!steps.length) return 0;
  const done = steps.filter((s) => ['succeeded', 'skipped', 'failed', 'cancelled'].includes(s.state)).length;
  const running = steps.some((s) => s.state === 'running') ? 0.5 : 0;
  return (done + running) / steps.length;
}

// What to do about a failed step, by the step that failed.
function advice(error) {
  if (!error) return '';
  if (error.retryable || /unreachable|not reachable|timed out/i.test(error.message)) {
    return `The ${error.service} service is not answering; tell the cell's engineer.`;
  }
  if (/^scan_|merge|load_scan_mesh/.test(error.step)) return 'Re-scan the part; check the scan image and its calibration.';
  if (error.step === 'visible') return 'Re-estimate visibility: check the scanner pose, or set the view the part is seen from.';
  if (error.step === 'load_mesh' || error.step === 'path') return 'Check the CAD file, its units and placement, and the control points.';
  if (error.step === 'verify') return 'Check that the scan shows the part where the CAD places it, then re-scan.';
  if (error.step === 'export') return 'Check the program settings; tell the cell\'s engineer.';
  return '';
}

// One line per reason of a flagged verdict, with what to do.
export function reasonLines(result) {
  return (result.reasons ?? []).map((r) => {
    const what = r.message ?? r.kind;
    const pts = r.control_points?.length ? ` (control points ${r.control_points.map((i) => i + 1).join(', ')})` :
      Number.isInteger(r.control_point) ? ` (control point ${r.control_point + 1})` : '';
    const todo = {
      global_rmse: 'Check the part is clamped where the CAD places it and not deformed, then re-scan.',
      local_rmse: 'The seam is off at these points: adjust the workpiece or re-pick the points.',
      correction_cap: 'The seam moved too far from the CAD: adjust the workpiece.',
      missed: 'The scan does not show the seam there: re-scan from a better angle, or re-estimate visibility.',
      not_registered: 'The scan does not overlap the CAD: check the part placement and re-scan.',
      no_control_points: 'Click control points on the part.',
      unconstrained: 'Nothing in the scan fixes the part in that direction: add a scan from another side.',
      uncertain: 'The scan is too noisy there to place the weld: re-scan closer, with less ambient light or more exposure.',
      face_offset: 'A plate of the part is not where the CAD has it: check the part against its drawing.',
    }[r.kind] ?? '';
    return `${what}${pts}. ${todo}`.replace(/\.\./g, '.');
  });
}

// Headline and colour class of a job's outcome.
export function verdictOf(job) {
  switch (job.state) {
    case 'succeeded': return { cls: 'proceed', text: 'OK to weld — the part matches the CAD within the limits.' };
    case 'flagged': return { cls: 'flagged', text: 'Do not weld — the part does not match the CAD (flagged).' };
    case 'failed': {
      const e = job.error ?? job.steps?.find((s) => s.error)?.error;
      const where = e ? ` at "${stepName(e.step)}" (${e.service} service): ${e.message}` : '';
      return { cls: 'failed', text: `The job failed${where}. ${advice(e)}` };
    }
    case 'cancelled': return { cls: 'failed', text: 'The job was cancelled.' };
    case 'queued': return { cls: '', text: 'Waiting to start…' };
    default: return { cls: '', text: 'Running…' };
  }
}

const PROGRAM_FILES = {
  rapid: ['ABB RAPID', 'mod'], krl_src: ['KUKA KRL .src', 'src'], krl_dat: ['KUKA KRL .dat', 'dat'],
  xml: ['RobotStudio XML', 'xml'], json: ['JSON', 'json'], csv: ['CSV', 'csv'], ls: ['FANUC LS', 'ls'],
};

// Download links for the job's programs: fetched with the token, offered as blob: links.
export async function programLinks(job) {
  const programs = job.result?.programs ?? {};
  const base = (job.label || `seampath-${job.id.slice(0, 8)}`).replace(/[^A-Za-z0-9_-]+/g, '_');
  const links = [];
  for (const [kind, id] of Object.entries(programs)) {
    const [title, ext] = PROGRAM_FILES[kind] ?? [kind, 'txt'];
    const blob = await api.artifactBlob(id);
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = `${base}.${ext}`;
    a.textContent = `⬇ ${title}`;
    a.dataset.program = kind;
    links.push(a);
  }
  return links;
}

// Artifacts of the job's steps worth drawing: the scanned surface and the residuals.
export function resultArtifacts(job) {
  const steps = job.steps ?? [];
  const scanStep = steps.find((s) => s.name === 'merge' && s.state === 'succeeded') ?? steps.find((s) => s.name === 'scan_0');
  const a = scanStep?.artifacts ?? {};
  let residuals = null;
  for (const s of steps) {
    for (const [k, id] of Object.entries(s.artifacts ?? {})) if (/residual/.test(k)) residuals = id;
  }
  return { scanMesh: a.mesh ?? null, scanCloud: a.cloud ?? null, residuals };
}
