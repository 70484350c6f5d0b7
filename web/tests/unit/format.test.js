import assert from 'node:assert/strict';
import { test } from 'node:test';

import { ageText, durationText, fixed, latLonText, reasonsText, stateClass } from '../../static/js/format.js';

test('numbers, with unknowns as a dash', () => {
  assert.equal(fixed(0.22749, 3), '0.227');
  assert.equal(fixed(10, 1, 'm'), '10.0 m');
  assert.equal(fixed(null, 1), '–');
  assert.equal(fixed(NaN, 1), '–');
});

test('ages and durations', () => {
  assert.equal(ageText(null), 'never');
  assert.equal(ageText(0.3), 'just now');
  assert.equal(ageText(42.4), '42 s ago');
  assert.equal(ageText(600), '10 min ago');
  assert.equal(durationText(3725), '1 h 2 min');
  assert.equal(durationText(75), '1 min 15 s');
});

test('positions by hemisphere', () => {
  assert.equal(latLonText(52.5, -0.125), '52.5000000° N, 0.1250000° W');
  assert.equal(latLonText(-33.9, 18.4), '33.9000000° S, 18.4000000° E');
});

test('reasons largest first, states to classes', () => {
  assert.equal(reasonsText({ a: 1, b: 5, c: 0 }), 'b: 5, a: 1');
  assert.equal(reasonsText({}), 'none');
  assert.equal(stateClass('registered'), 'state-registered');
  assert.equal(stateClass('<script>'), 'state-unknown');
});
