import assert from 'node:assert/strict';
import { test } from 'node:test';

import { CONFIDENCE_95_SCALE, covarianceOfFix, ellipseAxes, ellipseRing } from '../../static/js/geometry.js';

test('an isotropic covariance is a circle of 2.45 sigma', () => {
  const a = ellipseAxes([100, 0, 100]);
  assert.ok(Math.abs(a.major - 24.477) < 1e-3);
  assert.ok(Math.abs(a.minor - 24.477) < 1e-3);
  assert.ok(Math.abs(CONFIDENCE_95_SCALE - 2.4477) < 1e-4);
});

test('a correlated covariance gives its eigen-axes and orientation', () => {
  // [[5, 3], [3, 5]]: eigenvalues 8 and 2, the major axis at 45 degrees.
  const a = ellipseAxes([5, 3, 5], 1);
  assert.ok(Math.abs(a.major - Math.sqrt(8)) < 1e-12);
  assert.ok(Math.abs(a.minor - Math.sqrt(2)) < 1e-12);
  assert.ok(Math.abs(a.angle - Math.PI / 4) < 1e-12);
  // North-elongated: the major axis points north (90 degrees from east).
  assert.ok(Math.abs(ellipseAxes([1, 0, 4], 1).angle - Math.PI / 2) < 1e-12);
});

test('bad covariances give no ellipse', () => {
  assert.equal(ellipseAxes([NaN, 0, 1]), null);
  assert.equal(ellipseAxes([-1, 0, 1]), null);
  assert.deepEqual(ellipseRing({ lat: NaN, lon: 0 }, [1, 0, 1]), []);
  assert.equal(covarianceOfFix({ sigma_m: null }), null);
});

test('the ring lies at the ellipse distance from its centre, in metres on the ground', () => {
  const center = { lat: 60.45, lon: 22.27 };
  const ring = ellipseRing(center, covarianceOfFix({ sigma_m: 10 }), { segments: 36 });
  assert.equal(ring.length, 36);
  for (const [lat, lon] of ring) {
    const north = (lat - center.lat) * 111320;
    const east = (lon - center.lon) * 111320 * Math.cos((center.lat * Math.PI) / 180);
    assert.ok(Math.abs(Math.hypot(north, east) - 10 * CONFIDENCE_95_SCALE) < 1e-6);
  }
});
