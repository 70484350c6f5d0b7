import assert from 'node:assert/strict';
import { test } from 'node:test';

import { loadTrajectory, MAX_SERIES_POINTS, TrackModel } from '../../static/js/track_model.js';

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
