import assert from 'node:assert/strict';
import { test } from 'node:test';

import { loadPreviousFlights, loadTrajectory, MAX_SERIES_POINTS, TrackModel } from '../../static/js/track_model.js';

const fix = (t, state = 'registered', extra = {}) =>
  ({ t_ns: t, lat: 52.78 + t * 1e-12, lon: 12.68, state, md: 0.2, psr: 3, sigma_m: 10, level: 'coarse', ...extra });

const page = (points, nextSince) => ({
  type: 'FeatureCollection',
  next_since: nextSince,
  features: points.map((p) => ({
    type: 'Feature',
    geometry: { type: 'Point', coordinates: [p.lon, p.lat] },
    properties: { kind: p.kind ?? 'estimate', t_ns: p.t_ns, state: p.state, md: p.md, psr: p.psr, sigma_m: p.sigma_m },
  })).concat([{ type: 'Feature', geometry: { type: 'LineString', coordinates: [] }, properties: { kind: 'estimate_track' } }]),
});

test('fixes are kept once, in time order, registered and predicted counted apart', () => {
  const m = new TrackModel();
  assert.ok(m.addFix(fix(1e9)));
  assert.ok(m.addFix(fix(2e9, 'predicted')));
  assert.ok(!m.addFix(fix(2e9)), 'the same time again (stream and page overlap)');
  assert.ok(!m.addFix(fix(1.5e9)), 'older than the last');
  assert.ok(!m.addFix(fix(3e9, 'registered', { lat: NaN })), 'no position');
  assert.deepEqual(m.counts(), { fixes: 2, registered: 1, predicted: 1, gps: 0 });
  assert.equal(m.latest().t_ns, 2e9);
});

test('a trajectory document brings estimates and GPS, [lon, lat] read the right way round', () => {
  const m = new TrackModel();
  const added = m.addTrajectory(page([fix(1e9), { kind: 'gps', t_ns: 1e9, lat: 52.7, lon: 12.6 }], 1e9));
  assert.equal(added, 2);
  assert.equal(m.fixes[0].lon, 12.68);
  assert.equal(m.gps[0].lat, 52.7);
});

test('the whole trajectory is loaded page by page until nothing newer comes', async () => {
  const pages = new Map([[-1, page([fix(1e9), fix(2e9)], 2e9)], [2e9, page([fix(3e9)], 3e9)], [3e9, page([], 0)]]);
  const asked = [];
  const m = await loadTrajectory(new TrackModel(), async (since) => { asked.push(since); return pages.get(since); });
  assert.deepEqual(asked, [-1, 2e9, 3e9]);
  assert.equal(m.fixes.length, 3);
});

test('the chart series holds the last few minutes only', () => {
  const m = new TrackModel();
  for (let k = 1; k <= MAX_SERIES_POINTS + 50; ++k) m.addFix(fix(k * 1e9));
  const s = m.series();
  assert.equal(s.length, MAX_SERIES_POINTS);
  assert.equal(s[s.length - 1].t, MAX_SERIES_POINTS + 50);
});

test('earlier flights come from the flight log, the current one left out, [lon, lat] turned round', async () => {
  const docs = {
    '/api/v1/flights': { flights: [
      { id: 'flight-3', current: true, url: '/api/v1/flights/flight-3', fixes: 1 },
      { id: 'flight-2', current: false, url: '/api/v1/flights/flight-2', fixes: 2, started_utc: '2026-12-13T10:00:00Z' },
      { id: 'flight-1', current: false, url: '/api/v1/flights/flight-1', fixes: 1 },
    ] },
    '/api/v1/flights/flight-2': page([fix(1e9), fix(2e9)], 0),
    '/api/v1/flights/flight-1': page([fix(1e9)], 0),
  };
  const asked = [];
  const got = await loadPreviousFlights(async (path) => { asked.push(path); return docs[path]; }, 1);
  assert.equal(got.total, 2);
  assert.equal(got.flights.length, 1);
  assert.equal(got.flights[0].id, 'flight-2');
  assert.deepEqual(got.flights[0].latlngs[0], [fix(1e9).lat, 12.68]);
  assert.ok(!asked.includes('/api/v1/flights/flight-3'), 'the current flight is not fetched');
});
