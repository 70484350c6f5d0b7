// What the dashboard knows of the flight, independent of how it is drawn:
// the estimated track, the GPS track and the recent MD/PSR series, fed by
// the trajectory document (at load and after every reconnect) and by the
// live events in between. Pure: unit-tested with `node --test`.

export const MAX_TRACK_POINTS = 20000;  // the node keeps 10 000 per request by default
export const MAX_SERIES_POINTS = 300;   // the chart shows the last few minutes at 1-2 Hz

// A fix is registered when the map registration accepted it; predicted and
// lost fixes are the optical-flow prediction kept after a rejected match
// (the paper's "outliers").
export function isRegistered(fix) { return fix.state === 'registered'; }

export class TrackModel {
  constructor() { this.clear(); }

  clear() {
    this.fixes = [];       // {t_ns, lat, lon, state, md, psr, sigma_m, level, gps_distance_m}
    this.gps = [];         // {t_ns, lat, lon}
    this.lastFixT = -Infinity;
    this.lastGpsT = -Infinity;
  }

  // A fix from an event or the trajectory; older or repeated ones are
  // ignored (the stream and a trajectory page may overlap). Returns whether
  // it was new.
  addFix(p) {
    const t = Number(p.t_ns);
    if (!(t > this.lastFixT) || !Number.isFinite(p.lat) || !Number.isFinite(p.lon)) return false;
    this.lastFixT = t;
    this.fixes.push({ t_ns: t, lat: p.lat, lon: p.lon, state: p.state, md: p.md ?? null, psr: p.psr ?? null,
                      sigma_m: p.sigma_m, level: p.level, gps_distance_m: p.gps_distance_m ?? null });
    if (this.fixes.length > MAX_TRACK_POINTS) this.fixes.shift();
    return true;
  }

  addGps(p) {
    const t = Number(p.t_ns);
    if (!(t > this.lastGpsT) || !Number.isFinite(p.lat) || !Number.isFinite(p.lon)) return false;
    this.lastGpsT = t;
    this.gps.push({ t_ns: t, lat: p.lat, lon: p.lon });
    if (this.gps.length > MAX_TRACK_POINTS) this.gps.shift();
    return true;
  }

  // One page of /api/v1/trajectory (GeoJSON, [lon, lat]). Returns how many
  // points were new.
  addTrajectory(geojson) {
    let added = 0;
    for (const f of geojson.features ?? []) {
      if (f.geometry?.type !== 'Point') continue;
      const [lon, lat] = f.geometry.coordinates;
      const p = { ...f.properties, lat, lon };
      if (p.kind === 'estimate' && this.addFix(p)) ++added;
      if (p.kind === 'gps' && this.addGps(p)) ++added;
    }
    return added;
  }

  latest() { return this.fixes.length ? this.fixes[this.fixes.length - 1] : null; }

  counts() {
    let registered = 0;
    for (const f of this.fixes) if (isRegistered(f)) ++registered;
    return { fixes: this.fixes.length, registered, predicted: this.fixes.length - registered, gps: this.gps.length };
  }

  // The last MAX_SERIES_POINTS fixes' time (s), MD and PSR, for the chart.
  series() {
    return this.fixes.slice(-MAX_SERIES_POINTS).map((f) => ({ t: f.t_ns * 1e-9, md: f.md, psr: f.psr, state: f.state }));
  }
}

// Fetches the whole trajectory page by page (`fetchPage(since)` resolves to
// a GeoJSON document with `next_since`), into `model`. Stops when a page
// brings nothing newer.
export async function loadTrajectory(model, fetchPage, maxPages = 100) {
  let since = -1;
  for (let page = 0; page < maxPages; ++page) {
    const doc = await fetchPage(since);
    model.addTrajectory(doc);
    const next = Number(doc.next_since ?? 0);
    if (!(next > since)) break;
    since = next;
  }
  return model;
}

// The earlier flights of /api/v1/flights (the current one left out), each
// read from /api/v1/flights/{id} as GeoJSON: at most `max` of them.
export async function loadPreviousFlights(getJson, max = 5) {
  const list = (await getJson('/api/v1/flights')).flights ?? [];
  const earlier = list.filter((f) => !f.current).slice(0, max);
  const flights = [];
  for (const f of earlier) {
    const doc = await getJson(f.url);
    const latlngs = (doc.features ?? [])
      .filter((x) => x.geometry?.type === 'Point' && x.properties?.kind === 'estimate')
      .map((x) => [x.geometry.coordinates[1], x.geometry.coordinates[0]]);
    flights.push({ id: f.id, started_utc: f.started_utc, fixes: f.fixes, latlngs });
  }
  return { flights, total: list.filter((f) => !f.current).length };
}
