// The dashboard in a real browser: Debian's Chromium, driven by
// playwright-core, loads the page of a running node while a replay flies,
// and checks what an operator would look at. Exits 0 when every check holds,
// 1 with the failed check otherwise.
//
//   node web/tests/dashboard_check.mjs --url http://127.0.0.1:PORT/ --screenshot OUT.png
//        [--min-fixes N] [--viewport 1366x768] [--timeout-s 60]
//        [--restart-signal FILE]   (see "reconnect" below)
//
// Reconnect: with --restart-signal, after the first checks the script writes
// FILE ("ready-for-restart"), waits for the page to lose the node and, once the
// test restarted the node on the same port, to show it live again with a new
// flight record.
import { chromium } from 'playwright-core';
import { existsSync, writeFileSync } from 'node:fs';

const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, a, i, all) => (a.startsWith('--') ? [...pairs, [a.slice(2), all[i + 1]]] : pairs), []));
const url = args.url;
const minFixes = Number(args['min-fixes'] ?? 10);
const timeoutMs = 1000 * Number(args['timeout-s'] ?? 60);
const [width, height] = (args.viewport ?? '1366x768').split('x').map(Number);
const executablePath = process.env.CHROMIUM ?? '/usr/bin/chromium';

function check(condition, what) {
  if (!condition) throw new Error('check failed: ' + what);
  console.log('ok: ' + what);
}

async function waitFor(page, fn, arg, what) {
  try {
    return await page.waitForFunction(fn, arg, { timeout: timeoutMs, polling: 200 });
  } catch (err) {
    throw new Error(`timed out waiting for ${what}: ${err.message.split('\n')[0]}`);
  }
}

async function main() {
  if (!url) throw new Error('--url is required');
  if (!existsSync(executablePath)) throw new Error(`no browser at ${executablePath}: scripts/setup.sh installs chromium`);
  const browser = await chromium.launch({ executablePath, args: ['--no-sandbox'] });
  try {
    const page = await browser.newPage({ viewport: { width, height } });
    const problems = [];
    page.on('pageerror', (e) => problems.push('page error: ' + e.message));
    page.on('console', (m) => { if (m.type() === 'error') problems.push('console error: ' + m.text()); });
    const tileResponses = [];
    page.on('response', (r) => { if (r.url().includes('/tiles/')) tileResponses.push(r.status()); });

    await page.goto(url, { waitUntil: 'load' });
    check(await page.title() === 'hopnav — live flight', 'the page is the dashboard');
    check(await page.evaluate(() => typeof window.L === 'object'), 'Leaflet loaded from the node (no CDN)');

    // The live track grows from the event stream.
    await waitFor(page, (n) => (window.hopnav?.model.fixes.length ?? 0) >= n, minFixes, `${minFixes} track points`);
    const before = await page.evaluate(() => window.hopnav.model.fixes.length);
    await waitFor(page, (n) => window.hopnav.model.fixes.length > n, before, 'the track to grow while the replay runs');
    const counts = await page.evaluate(() => window.hopnav.model.counts());
    check(counts.fixes > before, `track grows live: ${before} -> ${counts.fixes} points`);
    check(counts.registered > 0, `${counts.registered} registered fixes on the map`);
    const drawn = await page.evaluate(() => ({
      markers: window.hopnav.view.fixLayer.getLayers().length,
      line: window.hopnav.view.trackLine.getLatLngs().length,
      ellipse: window.hopnav.view.ellipse.getLatLngs().flat().length,
      gps: window.hopnav.view.gpsLine.getLatLngs().length,
    }));
    check(drawn.markers >= counts.fixes - 1 && drawn.line >= counts.fixes - 1, `${drawn.markers} fix markers drawn`);
    check(drawn.ellipse >= 24, 'the covariance ellipse is drawn around the current position');
    check(drawn.gps > 0, `GPS track drawn (${drawn.gps} points)`);

    // Base layer: the node's own tiles, decoded by the browser at 256 px,
    // checked once the view follows the vehicle and every tile has loaded.
    await waitFor(page, () => {
      const imgs = [...document.querySelectorAll('.leaflet-tile-container img')];
      return imgs.length > 0 && imgs.every((i) => i.classList.contains('leaflet-tile-loaded'));
    }, null, 'every map tile in view to load');
    const tiles = await page.$$eval('.leaflet-tile-container img.leaflet-tile-loaded',
                                    (imgs) => imgs.map((i) => ({ src: i.src, w: i.naturalWidth, h: i.naturalHeight })));
    check(tiles.length > 0 && tiles.every((t) => new URL(t.src).pathname.startsWith('/tiles/')),
          `${tiles.length} tiles from /tiles/`);
    check(tiles.every((t) => t.w === 256 && t.h === 256), 'every tile decoded at 256 x 256');
    check(tileResponses.length > 0 && tileResponses.every((s) => s === 200),
          `every tile request answered 200 (${tileResponses.length})`);

    // Other vehicles the node hears (the test flies uav1 in the middle of the map).
    await waitFor(page, () => window.hopnav.view.vehicles.size > 0, null, 'another vehicle on the map');
    const others = await page.evaluate(() => [...window.hopnav.view.vehicles.keys()]);
    check(others.includes('uav1'), `other vehicle uav1 on the map (${others.join(', ')})`);

    // The status panel shows the tracking state and live figures.
    await waitFor(page, () => ['registered', 'predicted'].includes(document.getElementById('status').dataset.state),
                  null, 'a tracking state in the status panel');
    const panel = await page.evaluate(() => {
      const f = (name) => document.querySelector(`[data-field="${name}"]`).textContent;
      return { state: f('state'), connection: f('connection'), md: f('md'), rate: f('rate'), frames: f('frames'),
               globalSearch: f('global_search') };
    });
    check(['registered', 'predicted'].includes(panel.state), `status panel state: ${panel.state}`);
    check(panel.connection === 'live', 'connection badge: live');
    check(/^[0-9.]+$/.test(panel.md), `MD shown: ${panel.md}`);
    check(/[0-9]+ received/.test(panel.frames), `frames: ${panel.frames}`);
    check(['running', 'none'].includes(panel.globalSearch), `global search: ${panel.globalSearch}`);

    // Layout on a laptop and on a tablet: nothing wider than the screen,
    // map, panel and chart visible; a screenshot of each.
    for (const [name, size] of [['laptop', { width, height }], ['tablet', { width: 768, height: 1024 }]]) {
      await page.setViewportSize(size);
      await page.waitForTimeout(300);  // Leaflet and the chart redraw on resize
      const layout = await page.evaluate(() => ({
        overflow: document.documentElement.scrollWidth - window.innerWidth,
        map: document.getElementById('map').getBoundingClientRect().toJSON(),
        panel: document.getElementById('status').getBoundingClientRect().toJSON(),
        chart: document.getElementById('chart').getBoundingClientRect().toJSON(),
      }));
      check(layout.overflow <= 0, `${name}: no horizontal scrolling`);
      check(layout.map.width >= size.width * 0.5 && layout.map.height >= 300,
            `${name}: map ${Math.round(layout.map.width)} x ${Math.round(layout.map.height)} px`);
      check(layout.panel.width >= 300 && layout.chart.height > 50, `${name}: status panel and chart visible`);
      const file = args.screenshot.replace(/\.png$/, '') + (name === 'laptop' ? '' : '-' + name) + '.png';
      await page.screenshot({ path: file, fullPage: true });
      console.log(`screenshot: ${file}`);
    }
    await page.setViewportSize({ width, height });
    check(problems.length === 0, 'no page errors' + (problems.length ? ': ' + problems.join('; ') : ''));

    if (args['restart-signal']) {
      // While the node is away the browser logs failed requests: expected.
      page.removeAllListeners('console');
      writeFileSync(args['restart-signal'], 'ready-for-restart\n');
      await waitFor(page, () => document.getElementById('status').dataset.connection !== 'live', null,
                    'the page to notice the node went away');
      console.log('ok: the page noticed the node went away');
      const oldFixes = await page.evaluate(() => window.hopnav.model.fixes.length);
      await waitFor(page, () => document.getElementById('status').dataset.connection === 'live', null,
                    'the page to reconnect by itself');
      await waitFor(page, () => window.hopnav.model.fixes.length >= 2, null, 'fixes of the restarted node');
      // The page holds the new node's flight, not the old one plus the new.
      const now = await page.evaluate(async () => {
        const s = await (await fetch('/api/v1/status')).json();
        return { uptime: s.uptime_s, nodeFixes: s.counts.fixes, pageFixes: window.hopnav.model.fixes.length };
      });
      check(now.pageFixes <= now.nodeFixes + 2,
            `reconnected by itself to the restarted node (up ${now.uptime.toFixed(1)} s): ` +
            `${now.pageFixes} fixes shown of its ${now.nodeFixes}, the old flight's ${oldFixes} dropped`);
      // The flight before the restart is on disk: the page shows it as an earlier flight.
      await waitFor(page, () => Number(document.getElementById('status').dataset.previousFlights ?? 0) >= 1, null,
                    'the flight before the restart among the earlier flights');
      const previous = await page.evaluate(() => {
        let points = 0;
        window.hopnav.view.previousLayer.eachLayer((l) => { points += l.getLatLngs().length; });
        return points;
      });
      check(previous >= oldFixes - 2, `the earlier flight drawn from the flight log: ${previous} points`);
      check(problems.filter((p) => p.startsWith('page error')).length === 0, 'no page errors across the restart');
    }
  } finally {
    await browser.close();
  }
}

main().then(() => process.exit(0), (err) => { console.error(err.message); process.exit(1); });
