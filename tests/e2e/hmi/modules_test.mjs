// The HMI's pure functions without a browser (node --test): the SSE parser the job follower
// relies on, the job request built from the operator's set-up, and the words shown for
// outcomes and errors. Run by ctest as hmi_modules (label unit).
import assert from 'node:assert/strict';
import test from 'node:test';

import { parseEventStream, plainMessage } from '../../../services/hmi/src/api.js';
import { buildJobRequest, progress, reasonLines, stepName, verdictOf } from '../../../services/hmi/src/job.js';

test('parses the orchestrator event stream: retry line, ids, event names, JSON data', () => {
  const text = 'retry: 1000\n\nid: 3\nevent: step\ndata: {"id":"j","state":"running","step":"scan_0"}\n\n' +
    'id: 4\nevent: job\ndata: {"id":"j","state":"succeeded","verdict":"proceed"}\n\n';
  const events = parseEventStream(text);
  assert.equal(events.length, 2);
  assert.deepEqual(events[0], { id: '3', event: 'step', data: { id: 'j', state: 'running', step: 'scan_0' } });
  assert.equal(events[1].data.verdict, 'proceed');
  assert.deepEqual(parseEventStream('retry: 1000\n\n'), []);  // an answer with no news
  assert.deepEqual(parseEventStream('id: 1\r\ndata: a\r\ndata: b\r\n\r\n'), [{ id: '1', event: 'message', data: 'a\nb' }]);
});

const cad = { artifact: 'sha256:' + 'a'.repeat(64), units: 'm', format: 'stl', pose: { position: [1, 2, 3], quaternion: [1, 0, 0, 0] } };
const rays = [{ origin: [0, 0, 300], direction: [0, 0, -1] }];
const image = { kind: 'image', entry: { image: 'sha256:' + 'b'.repeat(64), calibration: {}, robot_pose: {}, hand_eye: {} } };
const cloud = { kind: 'cloud', entry: { cloud: 'sha256:' + 'c'.repeat(64), units: 'mm' } };
const view = { eye: [0, 0, 500], target: [0, 0, 0] };
const setup = { cad, rays, scans: [image], thresholds: { global_rmse_mm: 0.5, local_rmse_mm: 0.4 }, formats: ['rapid'], label: '', view };

test('builds the job request of DESIGN.md §5', () => {
  const job = buildJobRequest(setup);
  assert.deepEqual(job, {
    cad: { artifact: cad.artifact, units: 'm', format: 'stl', pose: cad.pose }, path: { rays }, scans: [image.entry],
    thresholds: { global_rmse_mm: 0.5, local_rmse_mm: 0.4 }, export: { formats: ['rapid'] },
  });
  // Clouds carry no camera: then (and only then) the view is sent.
  assert.deepEqual(buildJobRequest({ ...setup, scans: [cloud], label: 'x' }).view, view);
  assert.equal(buildJobRequest({ ...setup, scans: [cloud, image] }).view, undefined);
});

test('refuses an incomplete set-up in words', () => {
  assert.throws(() => buildJobRequest({ ...setup, cad: null }), /Load a CAD model/);
  assert.throws(() => buildJobRequest({ ...setup, rays: [] }), /control point/);
  assert.throws(() => buildJobRequest({ ...setup, scans: [] }), /Attach a scan/);
  assert.throws(() => buildJobRequest({ ...setup, thresholds: { global_rmse_mm: 0, local_rmse_mm: 1 } }), /positive/);
});

test('says outcomes and failures in plain words with what to do', () => {
  assert.match(verdictOf({ state: 'succeeded' }).text, /OK to weld/);
  assert.match(verdictOf({ state: 'flagged' }).text, /Do not weld/);
  const failed = verdictOf({ state: 'failed', error: { step: 'scan_0', service: 'scan', message: 'no stripes found' } });
  assert.match(failed.text, /Read scan 1.*no stripes found.*Re-scan/);
  const down = verdictOf({ state: 'failed', error: { step: 'verify', service: 'registration', message: 'x unreachable', retryable: true } });
  assert.match(down.text, /registration service is not answering/);
  const lines = reasonLines({ reasons: [{ kind: 'missed', control_point: 1, message: 'control point 1: no surface' },
    { kind: 'local_rmse', control_points: [0, 2], message: 'local RMSE 0.9 mm exceeds 0.5 mm' }] });
  assert.match(lines[0], /\(control point 2\).*re-scan/);
  assert.match(lines[1], /control points 1, 3.*adjust the workpiece/);
  const more = reasonLines({ reasons: [{ kind: 'uncertain', control_point: 0, message: 'control point 0: uncertain by 0.1 mm' },
    { kind: 'face_offset', message: 'the face lies 0.9 mm off' }, { kind: 'unconstrained', control_point: 3, message: 'not fixed' }] });
  assert.match(more[0], /\(control point 1\).*too noisy.*re-scan/);
  assert.match(more[1], /0\.9 mm off\. A plate of the part is not where the CAD has it/);
  assert.match(more[2], /\(control point 4\).*another side/);
  assert.match(plainMessage(401, null), /Sign in again/);
  assert.match(plainMessage(403, null), /operator token/);
  assert.match(plainMessage(422, { detail: 'bad', errors: [{ pointer: '/rays/0', message: 'no origin' }] }), /bad \(\/rays\/0: no origin\)/);
  assert.equal(stepName('scan_2'), 'Read scan 3');
});

test('progress counts finished steps and half of the running one', () => {
  const steps = [{ state: 'succeeded' }, { state: 'running' }, { state: 'pending' }, { state: 'pending' }];
  assert.equal(progress({ state: 'running', steps }), 1.5 / 4);
  assert.equal(progress({ state: 'flagged', steps }), 1);
});
