// The hopnav dashboard: wires the live feed to the model, the map, the
// status panel and the MD/PSR chart.
import { MdPsrChart } from './chart.js';
import { getJson, LiveFeed } from './live_feed.js';
import { MapView } from './map_view.js';
import { StatusPanel } from './status_panel.js';
import { loadPreviousFlights, loadTrajectory, TrackModel } from './track_model.js';

const CHART_EVERY_MS = 1000;

function fail(message) {
  const el = document.getElementById('fatal');
  el.textContent = message;
  el.hidden = false;
}

async function main() {
  if (typeof L === 'undefined') {
    fail('Leaflet did not load (/vendor/leaflet/leaflet.js): run scripts/setup.sh, which installs web/node_modules.');
    return;
  }
  const model = new TrackModel();
  const view = new MapView(document.getElementById('map'));
  const panel = new StatusPanel(document.getElementById('status'));
  const chart = new MdPsrChart(document.getElementById('chart'));
  // Tests and curious operators can look at what the page holds.
  window.hopnav = { model, view, panel };

  let mapLoaded = false;
  const loadMap = async () => {
    const info = await getJson('/api/v1/map');
    view.setBaseMap(info);
    mapLoaded = true;
  };

  // After every (re)connect: the flight record may be another one (the node
  // restarted), so the track is reloaded from scratch. Events that arrive
  // meanwhile are kept by the model's time order.
  let reloading = null;
  const reload = async () => {
    if (!mapLoaded) await loadMap();
    const fresh = new TrackModel();
    await loadTrajectory(fresh, (since) => getJson(`/api/v1/trajectory?since=${since}`));
    for (const f of model.fixes) if (f.t_ns > fresh.lastFixT) fresh.addFix(f);
    for (const g of model.gps) if (g.t_ns > fresh.lastGpsT) fresh.addGps(g);
    Object.assign(model, fresh);
    view.reset(model);
    panel.setTrackCounts(model.counts());
  };
  // Earlier flights come after the live track is drawn again: fixes that
  // arrive meanwhile are drawn as they come.
  const showPreviousFlights = async () => {
    const previous = await loadPreviousFlights(getJson);
    view.setPreviousFlights(previous.flights);
    panel.setPreviousFlights(previous);
  };

  const resync = () => {
    model.clear();
    reloading = reload()
      .catch((err) => console.warn('hopnav: reload failed', err))
      .finally(() => { reloading = null; })
      .then(showPreviousFlights)
      .catch((err) => console.warn('hopnav: earlier flights failed', err));
  };
  let lastUptime = null;
  const feed = new LiveFeed({
    onOpen: resync,
    onFix: (p) => {
      if (model.addFix(p) && !reloading) {
        view.addFix(model.latest());
        panel.setTrackCounts(model.counts());
      }
    },
    onGps: (p) => { if (model.addGps(p) && !reloading) view.addGps(p); },
    onStatus: (s) => {
      panel.setStatus(s);
      // The node's uptime going back means it restarted under an open page
      // faster than the stream noticed.
      if (lastUptime !== null && s.uptime_s + 1 < lastUptime) resync();
      lastUptime = s.uptime_s;
    },
    onVehicles: (v) => view.setVehicles(v.vehicles ?? []),
    onConnection: (state) => panel.setConnection(state),
  });
  getJson('/api/v1/status')
    .then((s) => chart.setThreshold(s.configuration?.md_threshold))
    .catch(() => {});
  setInterval(() => chart.draw(model.series()), CHART_EVERY_MS);
  window.addEventListener('resize', () => chart.draw(model.series()));
  feed.start();
}

main().catch((err) => fail('dashboard failed to start: ' + err.message));
