// Formatting of the status panel's figures. Pure: unit-tested with `node --test`.

export function fixed(value, digits, unit = '') {
  if (value === null || value === undefined || !Number.isFinite(Number(value))) return '–';
  return Number(value).toFixed(digits) + (unit ? ' ' + unit : '');
}

export function ageText(seconds) {
  if (seconds === null || seconds === undefined || !Number.isFinite(seconds)) return 'never';
  if (seconds < 1) return 'just now';
  if (seconds < 120) return `${Math.round(seconds)} s ago`;
  return `${Math.round(seconds / 60)} min ago`;
}

export function durationText(seconds) {
  if (!Number.isFinite(seconds)) return '–';
  const s = Math.floor(seconds);
  const h = Math.floor(s / 3600), m = Math.floor((s % 3600) / 60), r = s % 60;
  return h ? `${h} h ${m} min` : m ? `${m} min ${r} s` : `${r} s`;
}

// "5.0000000° N, 12.0000000° E": 7 decimals are 1 cm, below any fix's sigma.
export function latLonText(lat, lon) {
  if (!Number.isFinite(lat) || !Number.isFinite(lon)) return '–';
  return `${Math.abs(lat).toFixed(7)}° ${lat >= 0 ? 'N' : 'S'}, ${Math.abs(lon).toFixed(7)}° ${lon >= 0 ? 'E' : 'W'}`;
}

// The sum of a {reason: count} object, and its entries largest first.
export function reasonsText(counts) {
  const entries = Object.entries(counts ?? {}).filter(([, n]) => n > 0).sort((a, b) => b[1] - a[1]);
  return entries.length ? entries.map(([reason, n]) => `${reason}: ${n}`).join(', ') : 'none';
}

// The CSS class of a tracking state.
export function stateClass(state) {
  return ['registered', 'predicted', 'lost', 'initialising', 'rejected'].includes(state) ? `state-${state}` : 'state-unknown';
}
