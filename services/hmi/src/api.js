// The orchestrator's public /v1 API, and nothing else (issue 8): artifacts, the HMI's cad proxy
// routes (/v1/hmi/meshes…), jobs. Every call carries the signed-in token as a Bearer header;
// failures become ApiError with a message a welder can act on.

const TOKEN_KEY = 'seampath.token';

export const session = {
  get token() { return sessionStorage.getItem(TOKEN_KEY) ?? ''; },
  get signedIn() { return sessionStorage.getItem(TOKEN_KEY) !== null; },
  signIn(value) { sessionStorage.setItem(TOKEN_KEY, value); },
  signOut() { sessionStorage.removeItem(TOKEN_KEY); },
};

export class ApiError extends Error {
  constructor(status, problem, message) {
    super(message);
    this.status = status;
    this.problem = problem;
  }
}

// What went wrong and what to do, from the status and the RFC 9457 problem.
export function plainMessage(status, problem) {
  const detail = problem?.detail ?? '';
  const field = problem?.errors?.[0];
  const where = field ? ` (${field.pointer || 'request'}: ${field.message})` : '';
  switch (status) {
    case 0: return 'The server cannot be reached. Check the network and that the orchestrator is running.';
    case 401: return 'Your token was not accepted. Sign in again with a valid API token.';
    case 403: return 'Your token may only look. Ask for an operator token to upload files and run jobs.';
    case 404: return detail || 'Not found on the server.';
    case 413: return 'The file is too large for the server.';
    case 415: return `The server cannot use this kind of file. ${detail}`;
    case 422: return `The server refused the input: ${detail}${where}`;
    case 429: case 503: return 'The server is busy. Try again in a few seconds.';
    case 502: case 504: return detail || 'A service behind the orchestrator is not answering.';
    default:
      if (status >= 500) return `The server failed. ${detail} Tell the cell's engineer.`;
      return detail || `The request failed (HTTP ${status}).`;
  }
}

async function request(method, path, { json, body, type, headers = {}, signal } = {}) {
  const h = { ...headers };
  if (session.token) h.Authorization = `Bearer ${session.token}`;
  if (json !== undefined) {
    h['Content-Type'] = 'application/json';
    body = JSON.stringify(json);
  } else if (type) {
    h['Content-Type'] = type;
  }
  let res;
  try {
    res = await fetch(path, { method, headers: h, body, signal });
  } catch (e) {
    if (e.name === 'AbortError') throw e;
    throw new ApiError(0, null, plainMessage(0, null));
  }
  if (!res.ok) {
    let problem = null;
    try { problem = await res.json(); } catch { /* not JSON */ }
    throw new ApiError(res.status, problem, plainMessage(res.status, problem));
  }
  return res;
}

const MEDIA_TYPES = {
  stl: 'model/stl', ply: 'application/ply', obj: 'model/obj', glb: 'model/gltf-binary', gltf: 'model/gltf+json',
  off: 'model/off', '3mf': 'model/3mf', png: 'image/png', tif: 'image/tiff', tiff: 'image/tiff',
  pcd: 'application/pcd', xyz: 'text/plain', json: 'application/json',
};
export const extensionOf = (name) => (name.match(/\.([^.]+)$/)?.[1] ?? '').toLowerCase();

export const api = {
  // Checks the token: 200 (or 404 from an orchestrator without the jobs API) means accepted.
  async checkToken() {
    try { await request('GET', '/v1/jobs?limit=1'); } catch (e) { if (e.status !== 404) throw e; }
  },
  async upload(file) {
    const type = MEDIA_TYPES[extensionOf(file.name)] || file.type || 'application/octet-stream';
    return (await request('POST', '/v1/artifacts', { body: file, type })).json();
  },
  async artifactBytes(id) { return (await request('GET', `/v1/artifacts/${id}`)).arrayBuffer(); },
  async artifactBlob(id) { return (await request('GET', `/v1/artifacts/${id}`)).blob(); },
  async loadMesh(spec) { return (await request('POST', '/v1/hmi/meshes', { json: spec })).json(); },
  async pick(meshId, rays) { return (await request('POST', `/v1/hmi/meshes/${meshId}/pick`, { json: { rays } })).json(); },
  async path(meshId, rays) { return (await request('POST', `/v1/hmi/meshes/${meshId}/path`, { json: { rays } })).json(); },
  async submitJob(job, idempotencyKey) {
    return (await request('POST', '/v1/jobs', { json: job, headers: { 'Idempotency-Key': idempotencyKey } })).json();
  },
  async job(id) { return (await request('GET', `/v1/jobs/${id}`)).json(); },
  async jobs() { return (await request('GET', '/v1/jobs?limit=20')).json(); },
  async cancel(id) { return (await request('POST', `/v1/jobs/${id}/cancel`)).json(); },
  // One long-poll of the server-sent events after `after` (the last SSE id seen): the
  // orchestrator answers with the events so far or waits for the next; 204 = all delivered.
  // fetch instead of EventSource, because EventSource cannot send the Authorization header.
  async events(id, after, signal) {
    const res = await request('GET', `/v1/jobs/${id}/events?after=${after}`, { signal, headers: { Accept: 'text/event-stream' } });
    if (res.status === 204) return { done: true, events: [] };
    return { done: false, events: parseEventStream(await res.text()) };
  },
};

// text/event-stream → [{id, event, data}] (data parsed as JSON where it is).
export function parseEventStream(text) {
  const out = [];
  for (const block of text.split(/\r?\n\r?\n/)) {
    const ev = { id: null, event: 'message', data: '' };
    let any = false;
    for (const line of block.split(/\r?\n/)) {
      const m = line.match(/^(id|event|data):\s?(.*)$/);
      if (!m) continue;
      any = true;
      if (m[1] === 'data') ev.data += (ev.data ? '\n' : '') + m[2];
      else ev[m[1]] = m[2];
    }
    if (!any || ev.id === null && !ev.data) continue;
    try { ev.data = JSON.parse(ev.data); } catch { /* keep text */ }
    out.push(ev);
  }
  return out;
}
