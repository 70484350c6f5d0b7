// The dashboard's connection to the node: the event stream (/api/v1/events)
// for fixes, state changes and GPS, plus polls of /api/v1/status and
// /api/v1/vehicles. Reconnects by itself: the browser retries a broken
// stream, and when it gives up (the node answered with an error, or was gone
// for long) a new stream is opened with a growing delay. Every (re)opened
// stream starts with `onOpen`, where the caller reloads the trajectory: a
// restarted node has a new flight record.

const RETRY_MIN_MS = 1000;
const RETRY_MAX_MS = 15000;
const STATUS_EVERY_MS = 1000;
const VEHICLES_EVERY_MS = 2000;
const REQUEST_TIMEOUT_MS = 5000;

export async function getJson(path) {
  const controller = new AbortController();
  const timer = setTimeout(() => controller.abort(), REQUEST_TIMEOUT_MS);
  try {
    const r = await fetch(path, { cache: 'no-store', signal: controller.signal });
    const body = await r.json();
    if (!r.ok && r.status !== 503) throw new Error(`${path}: HTTP ${r.status} ${body.error ?? ''}`);
    return body;
  } finally {
    clearTimeout(timer);
  }
}

export class LiveFeed {
  // handlers: onOpen(), onFix(p), onState(change) (optional), onGps(p), onStatus(s),
  // onVehicles(v), onConnection(state) with state 'live' | 'connecting' | 'offline'.
  constructor(handlers) {
    this.h = handlers;
    this.retryMs = RETRY_MIN_MS;
    this.source = null;
    this.timers = [];
  }

  start() {
    this.connect();
    this.poll('/api/v1/status', STATUS_EVERY_MS, (s) => this.h.onStatus(s));
    this.poll('/api/v1/vehicles', VEHICLES_EVERY_MS, (v) => this.h.onVehicles(v));
  }

  connect() {
    this.h.onConnection('connecting');
    const source = new EventSource('/api/v1/events');
    this.source = source;
    source.addEventListener('open', () => {
      this.retryMs = RETRY_MIN_MS;
      this.h.onConnection('live');
      this.h.onOpen();
    });
    const parsed = (handler) => (e) => {
      try {
        handler(JSON.parse(e.data));
      } catch (err) {
        console.warn('hopnav: bad event', e.type, err);  // one bad event must not stop the stream
      }
    };
    source.addEventListener('fix', parsed((p) => this.h.onFix(p)));
    source.addEventListener('state', parsed((c) => this.h.onState?.(c)));
    source.addEventListener('gps', parsed((p) => this.h.onGps(p)));
    source.addEventListener('error', () => {
      if (source.readyState === EventSource.CLOSED) {
        // The browser gave up on this stream: open a new one later.
        this.h.onConnection('offline');
        const delay = this.retryMs;
        this.retryMs = Math.min(this.retryMs * 2, RETRY_MAX_MS);
        setTimeout(() => { if (this.source === source) this.connect(); }, delay);
      } else {
        this.h.onConnection('connecting');  // the browser is retrying by itself
      }
    });
  }

  poll(path, everyMs, handler) {
    const tick = async () => {
      try {
        handler(await getJson(path));
      } catch (err) {
        if (this.h.onPollError) this.h.onPollError(path, err);
      }
      this.timers.push(setTimeout(tick, everyMs));
    };
    tick();
  }
}
