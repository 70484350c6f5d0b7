// The Leaflet map: the node's own tiles as the base layer, the estimated
// track (registered fixes and predicted ones marked differently, as in the
// paper's path figure), the current position with its 95 % covariance
// ellipse, the GPS track, and other vehicles. Leaflet is the global `L`
// (web/node_modules/leaflet, served by the node under /vendor/leaflet/).
import { covarianceOfFix, ellipseRing } from './geometry.js';
import { isRegistered } from './track_model.js';

const STYLE = {
  track: { color: '#1565c0', weight: 2, opacity: 0.8 },
  registered: { radius: 3.5, color: '#1b5e20', weight: 1, fillColor: '#43a047', fillOpacity: 0.9 },
  predicted: { radius: 4, color: '#e65100', weight: 1.5, fillColor: '#fff3e0', fillOpacity: 0.9 },
  gps: { color: '#6a1b9a', weight: 2, opacity: 0.7, dashArray: '5 5' },
  ellipse: { color: '#0d47a1', weight: 1.5, fillColor: '#42a5f5', fillOpacity: 0.2 },
  current: { radius: 4, color: '#0d47a1', weight: 2, fillColor: '#ffffff', fillOpacity: 1 },
  vehicle: { radius: 6, color: '#37474f', weight: 2, fillColor: '#ffca28', fillOpacity: 1 },
  previous: { color: '#546e7a', weight: 2, opacity: 0.6, dashArray: '2 4' },
};

export class MapView {
  constructor(element) {
    // Canvas: thousands of fix markers stay cheap to draw.
    this.map = L.map(element, { preferCanvas: true, zoomSnap: 0.5 });
    this.trackLine = L.polyline([], STYLE.track).addTo(this.map);
    this.gpsLine = L.polyline([], STYLE.gps).addTo(this.map);
    this.fixLayer = L.layerGroup().addTo(this.map);
    this.ellipse = L.polygon([], STYLE.ellipse).addTo(this.map);
    this.current = null;
    this.vehicles = new Map();  // namespace -> marker
    this.vehicleLayer = L.layerGroup().addTo(this.map);
    this.previousLayer = L.layerGroup().addTo(this.map);  // earlier flights from the flight log
    this.followed = true;       // pan to new fixes until the operator moves the map
    this.map.on('dragstart', () => { this.followed = false; });
    L.control.scale({ imperial: false }).addTo(this.map);
    this.addLegend();
    L.control.layers(null, {
      'estimated track': this.trackLine, 'fixes': this.fixLayer, 'GPS track': this.gpsLine,
      'covariance (95 %)': this.ellipse, 'other vehicles': this.vehicleLayer,
      'previous flights': this.previousLayer,
    }, { collapsed: true }).addTo(this.map);
  }

  // The base layer from /api/v1/map; the view fits the map's bounds.
  setBaseMap(info) {
    const b = info.bounds;
    const bounds = L.latLngBounds([b.south, b.west], [b.north, b.east]);
    if (this.base) this.base.remove();
    this.base = L.tileLayer(info.tiles.url, {
      tileSize: info.tiles.tile_size,
      minZoom: info.tiles.min_zoom,
      maxNativeZoom: info.tiles.max_zoom,
      maxZoom: info.tiles.max_zoom + 2,  // beyond the rendered levels Leaflet scales the last one
      bounds,                              // no requests for tiles the node would answer 404
      attribution: 'reference map: ' + (info.sources ?? []).map((s) => s.split('/').pop()).join(', '),
    }).addTo(this.map);
    this.map.setMinZoom(info.tiles.min_zoom);
    this.map.setMaxZoom(info.tiles.max_zoom + 2);
    this.map.fitBounds(bounds);
    // Following the vehicle: close enough that a one-pixel covariance ellipse
    // (the map's own resolution) is ~10 px wide on the screen.
    this.followZoom = Math.min(info.tiles.native_zoom + 2, info.tiles.max_zoom + 2);
  }

  addLegend() {
    const legend = L.control({ position: 'bottomleft' });
    legend.onAdd = () => {
      const div = L.DomUtil.create('div', 'legend');
      div.innerHTML =
        '<span class="swatch registered"></span>registered' +
        '<span class="swatch predicted"></span>predicted' +
        '<span class="swatch line track"></span>estimate' +
        '<span class="swatch line gps"></span>GPS';
      return div;
    };
    legend.addTo(this.map);
  }

  // Redraws everything from the model (after a load or reconnect).
  reset(model) {
    this.fixLayer.clearLayers();
    this.trackLine.setLatLngs(model.fixes.map((f) => [f.lat, f.lon]));
    this.gpsLine.setLatLngs(model.gps.map((g) => [g.lat, g.lon]));
    for (const f of model.fixes) this.addFixMarker(f);
    if (this.followed && model.fixes.length) {
      this.map.fitBounds(this.trackLine.getBounds().pad(0.2), { maxZoom: this.followZoom, animate: false });
    }
    this.showCurrent(model.latest());
  }

  addFix(fix) {
    if (this.followed && this.trackLine.getLatLngs().length === 0) {
      this.map.setView([fix.lat, fix.lon], this.followZoom ?? this.map.getZoom(), { animate: false });
    }
    this.trackLine.addLatLng([fix.lat, fix.lon]);
    this.addFixMarker(fix);
    this.showCurrent(fix);
  }

  addGps(g) { this.gpsLine.addLatLng([g.lat, g.lon]); }

  addFixMarker(fix) {
    const marker = L.circleMarker([fix.lat, fix.lon], isRegistered(fix) ? STYLE.registered : STYLE.predicted);
    marker.bindTooltip(() => `${fix.state} at ${(fix.t_ns * 1e-9).toFixed(1)} s` +
                             `<br>MD ${fix.md?.toFixed(3) ?? '–'}, PSR ${fix.psr?.toFixed(1) ?? '–'}, σ ${fix.sigma_m.toFixed(1)} m`);
    marker.addTo(this.fixLayer);
  }

  showCurrent(fix) {
    if (!fix) {
      this.ellipse.setLatLngs([]);
      if (this.current) { this.current.remove(); this.current = null; }
      return;
    }
    const cov = covarianceOfFix(fix);
    this.ellipse.setLatLngs(cov ? ellipseRing(fix, cov) : []);
    if (!this.current) this.current = L.circleMarker([fix.lat, fix.lon], STYLE.current).addTo(this.map);
    this.current.setLatLng([fix.lat, fix.lon]);
    this.current.bringToFront();
    if (this.followed && !this.map.getBounds().pad(-0.2).contains([fix.lat, fix.lon])) {
      this.map.panTo([fix.lat, fix.lon], { animate: false });
    }
  }

  // Earlier flights ({id, started_utc, fixes, latlngs}), drawn under the live one.
  setPreviousFlights(flights) {
    this.previousLayer.clearLayers();
    for (const f of flights) {
      if (f.latlngs.length < 2) continue;
      L.polyline(f.latlngs, STYLE.previous)
        .bindTooltip(`earlier flight ${f.started_utc || f.id}: ${f.fixes} fixes`)
        .addTo(this.previousLayer);
    }
    this.previousLayer.eachLayer((l) => l.bringToBack());
  }

  // Other vehicles heard on the domain (the own vehicle is the track).
  setVehicles(list) {
    const seen = new Set();
    for (const v of list.filter((v) => !v.own && Number.isFinite(v.lat) && Number.isFinite(v.lon))) {
      seen.add(v.namespace);
      let m = this.vehicles.get(v.namespace);
      if (!m) {
        m = L.circleMarker([v.lat, v.lon], STYLE.vehicle).addTo(this.vehicleLayer);
        m.bindTooltip(v.namespace, { permanent: true, direction: 'right', className: 'vehicle-label' });
        this.vehicles.set(v.namespace, m);
      }
      m.setLatLng([v.lat, v.lon]);
    }
    for (const [ns, m] of this.vehicles) {
      if (!seen.has(ns)) { m.remove(); this.vehicles.delete(ns); }
    }
  }
}
