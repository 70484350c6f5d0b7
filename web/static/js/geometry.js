// Pure geometry of the dashboard (no DOM, no Leaflet): unit-tested with
// `node --test`.

// Metres per degree of latitude on the WGS 84 ellipsoid's mean radius; over
// a covariance ellipse (metres to hundreds of metres) the local flat-earth
// approximation is far below a screen pixel.
const METRES_PER_DEGREE = 111320.0;

// The scale of the 95 % confidence ellipse of a 2-D Gaussian: sqrt of the
// chi-square quantile with 2 degrees of freedom at 0.95.
export const CONFIDENCE_95_SCALE = Math.sqrt(5.991464547107979);

// Semi-axes (metres) and orientation (radians from east, counter-clockwise)
// of the ellipse `scale` sigmas wide of an ENU covariance [ee, en, nn] (m²).
export function ellipseAxes(cov, scale = CONFIDENCE_95_SCALE) {
  const [ee, en, nn] = cov;
  if (![ee, en, nn].every(Number.isFinite) || ee < 0 || nn < 0) return null;
  const mean = (ee + nn) / 2;
  const spread = Math.hypot((ee - nn) / 2, en);
  const major = Math.max(mean + spread, 0);
  const minor = Math.max(mean - spread, 0);
  const angle = 0.5 * Math.atan2(2 * en, ee - nn);
  return { major: scale * Math.sqrt(major), minor: scale * Math.sqrt(minor), angle };
}

// The ellipse as a closed ring of [lat, lon] around `center` ({lat, lon}).
export function ellipseRing(center, cov, { scale = CONFIDENCE_95_SCALE, segments = 48 } = {}) {
  const axes = ellipseAxes(cov, scale);
  if (!axes || !Number.isFinite(center.lat) || !Number.isFinite(center.lon)) return [];
  const cosLat = Math.cos((center.lat * Math.PI) / 180);
  const ring = [];
  for (let i = 0; i < segments; ++i) {
    const t = (2 * Math.PI * i) / segments;
    const u = axes.major * Math.cos(t), v = axes.minor * Math.sin(t);
    const east = u * Math.cos(axes.angle) - v * Math.sin(axes.angle);
    const north = u * Math.sin(axes.angle) + v * Math.cos(axes.angle);
    ring.push([center.lat + north / METRES_PER_DEGREE, center.lon + east / (METRES_PER_DEGREE * cosLat)]);
  }
  return ring;
}

// The ENU covariance of a fix: hopnav reports one horizontal sigma (the
// same in east and north, uncorrelated).
export function covarianceOfFix(fix) {
  const s = fix.sigma_m;
  return Number.isFinite(s) && s >= 0 ? [s * s, 0, s * s] : null;
}
