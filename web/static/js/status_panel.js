// The status panel: state, last fix, rates, latency, drops; figures from
// /api/v1/status, the connection from the live feed.
import { ageText, durationText, fixed, latLonText, reasonsText, stateClass } from './format.js';

export class StatusPanel {
  constructor(root) {
    this.root = root;
    this.fields = {};
    for (const el of root.querySelectorAll('[data-field]')) this.fields[el.dataset.field] = el;
  }

  set(name, text, className) {
    const el = this.fields[name];
    if (!el) return;
    el.textContent = text;
    if (className !== undefined) el.className = className;
  }

  setConnection(state) {
    const text = { live: 'live', connecting: 'connecting…', offline: 'node unreachable, retrying' }[state] ?? state;
    this.set('connection', text, `badge connection-${state}`);
    this.root.dataset.connection = state;
  }

  setTrackCounts(c) {
    this.set('track_points', `${c.fixes} (${c.registered} registered, ${c.predicted} predicted)`);
    this.set('gps_points', String(c.gps));
  }

  setPreviousFlights({ flights, total }) {
    const newest = flights[0];
    this.set('previous_flights', total ? `${total}${newest ? `, last started ${newest.started_utc}` : ''}` : 'none');
    this.root.dataset.previousFlights = String(flights.filter((f) => f.latlngs.length > 1).length);
  }

  setStatus(s) {
    this.set('state', s.state, `badge ${stateClass(s.state)}`);
    this.root.dataset.state = s.state;
    const fix = s.last_fix;
    this.set('position', fix ? latLonText(fix.lat, fix.lon) : '–');
    this.set('sigma', fix ? fixed(fix.sigma_m, 1, 'm') : '–');
    this.set('md', fix ? fixed(fix.md, 3) : '–');
    this.set('psr', fix ? fixed(fix.psr, 1) : '–');
    this.set('level', fix ? String(fix.level) : '–');
    // The first fix or a re-initialisation being searched beside the tracking.
    this.set('global_search', s.last_frame?.global_search_running ? 'running' : 'none');
    this.set('gps_distance', fix ? fixed(fix.gps_distance_m, 1, 'm') : '–');
    this.set('last_fix', ageText(s.seconds_since_fix));
    this.set('last_frame', ageText(s.seconds_since_frame));
    this.set('rate', fixed(s.rates?.frames_localised_per_s, 2, 'Hz'));
    const l = s.latency_ms ?? {};
    this.set('latency', `${fixed(l.p50, 1)} / ${fixed(l.p99, 1)} ms`);
    const c = s.counts ?? {};
    this.set('frames', `${c.frames_received ?? 0} received, ${c.frames_localised ?? 0} localised`);
    this.set('dropped', `${c.frames_dropped_queue ?? 0} frames, ${c.sensor_samples_dropped_queue ?? 0} sensor samples`);
    this.set('rejected', reasonsText(s.rejected));
    this.set('bad_input', reasonsText(s.input_dropped));
    const cfg = s.configuration ?? {};
    this.set('vehicle', `${cfg.namespace ?? '?'} (domain ${cfg.domain_id ?? '?'})`);
    this.set('config', `${cfg.preset ?? '?'}, ${cfg.matcher ?? '?'}, ${cfg.window_px ?? '?'} px window`);
    this.set('uptime', durationText(s.uptime_s));
    this.set('version', s.version ?? '?');
  }
}
