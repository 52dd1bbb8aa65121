#!/usr/bin/env node
// The browser console (docs/console.md) in a real browser: a node, `pdrnav console --http`,
// two replayed walkers and Debian's Chromium through puppeteer-core; every check is made
// on what the page shows or through its controls, as an operator would.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { CHROMIUM, launchChromium } from './chromium.mjs';

const HELP = `usage: node tests/browser/console_test.mjs [--secure] [--speed S] [--timeout S]

Starts pdrnav live (node), pdrnav console --http 127.0.0.1:0, two replays (red: walk 32,
green: walk 33) and /usr/bin/chromium, and checks the console page: tracks appear and grow,
a context chosen in the page takes effect (and "auto" gives it back), a reload redraws whole
tracks, Follow, Mark here + a map click moves the walker, walkers go grey when their replay
ends, and the export buttons (a KML file, or the server's 409 message without an origin).
--secure: DDS Security for every process (a test PKI), fewer checks (tracks, a context).

  --speed S     replay speed (default 1.5: walk 32 lasts 49 s, room for every check)
  --timeout S   overall limit, every process killed after it (default 240)

env: PDRNAV_CLI (build/bin/pdrnav), PDRNAV_SOURCE_DIR (the repository), PDRNAV_TEST_OUTPUT
(screenshots, logs, config copies; default a new temp folder), PDRNAV_DOMAIN (default 160,
161 with --secure). Exit 0 when every check passed.
`;

const argv = process.argv.slice(2);
if (argv.includes('--help') || argv.includes('-h')) {
  process.stdout.write(HELP);
  process.exit(0);
}
function option(name, fallback) {
  const i = argv.indexOf(name);
  if (i < 0) return fallback;
  const v = Number(argv[i + 1]);
  if (!(v > 0)) usage(`${name} needs a positive number`);
  return v;
}
function usage(message) {
  process.stderr.write(`console_test: ${message}\n${HELP}`);
  process.exit(2);
}
for (let i = 0; i < argv.length; i++) {
  if (argv[i] === '--speed' || argv[i] === '--timeout') i++;
  else if (argv[i] !== '--secure') usage(`unknown argument ${argv[i]}`);
}
const SECURE = argv.includes('--secure');
const SPEED = option('--speed', 1.5);
const TIMEOUT_S = option('--timeout', 240);
const SILENT_AFTER_S = 3;

const HERE = path.dirname(fileURLToPath(import.meta.url));
const SRC = path.resolve(process.env.PDRNAV_SOURCE_DIR || path.join(HERE, '..', '..'));
const CLI = path.resolve(process.env.PDRNAV_CLI || path.join(SRC, 'build', 'bin', 'pdrnav'));
const OUT = path.resolve(process.env.PDRNAV_TEST_OUTPUT || fs.mkdtempSync(path.join(os.tmpdir(), 'pdrnav-browser-')));
const DOMAIN = String(process.env.PDRNAV_DOMAIN || (SECURE ? 161 : 160));
const SUFFIX = SECURE ? '-secure' : '';
const DATA = path.join(SRC, 'tests', 'data', 'lord-3dm-gx5-25');
const WALKS = { red: path.join(DATA, 'SensorConnectData_32.csv.gz'), green: path.join(DATA, 'SensorConnectData_33.csv.gz') };

// ---- results ----------------------------------------------------------------------------------

let passed = 0;
const failures = [];
const t0 = Date.now();
const stamp = () => ((Date.now() - t0) / 1000).toFixed(1).padStart(6) + ' s';
function log(line) { process.stdout.write(`${stamp()}  ${line}\n`); }
function ok(what) { passed++; log(`ok    ${what}`); }
function fail(reason) { failures.push(reason); log(`FAIL  ${reason}`); }
function check(cond, what, reason) { if (cond) ok(what); else fail(reason || what); return !!cond; }
const sleep = ms => new Promise(r => setTimeout(r, ms));

// ---- child processes: each in a process group of its own, all killed on every way out -----------

const children = [];
function start(name, args, { pipeStdout = false } = {}) {
  const out = path.join(OUT, `${name}${SUFFIX}.out`), err = path.join(OUT, `${name}${SUFFIX}.err`);
  const errFd = fs.openSync(err, 'w');
  const outFd = pipeStdout ? 'pipe' : fs.openSync(out, 'w');
  const child = spawn(CLI, args, { stdio: ['ignore', outFd, errFd], detached: true });
  if (!pipeStdout) fs.closeSync(outFd);
  fs.closeSync(errFd);
  const c = { name, child, out, err, startAt: Date.now(), exitAt: null, code: null, signal: null, stopping: false, killed: false };
  c.exited = new Promise(resolve => child.on('exit', (code, signal) => {
    c.exitAt = Date.now();
    c.code = code;
    c.signal = signal;
    resolve();
  }));
  child.on('error', e => fail(`${name}: cannot start ${CLI}: ${e.message}`));
  fs.writeFileSync(out + '.cmd', [CLI, ...args].join(' ') + '\n');
  children.push(c);
  return c;
}
function alive(c) { return c.exitAt === null && c.child.pid !== undefined; }
function signalGroup(c, sig) { try { process.kill(-c.child.pid, sig); } catch { /* gone */ } }
async function stop(c, graceMs = 10000) {
  if (!alive(c)) return;
  c.stopping = true;
  signalGroup(c, 'SIGINT');
  await Promise.race([c.exited, sleep(graceMs)]);
  if (alive(c)) {
    c.killed = true;
    signalGroup(c, 'SIGKILL');
    await Promise.race([c.exited, sleep(2000)]);
  }
}
function tail(file, n = 3) {
  try { return fs.readFileSync(file, 'utf8').trim().split('\n').slice(-n).join(' | '); } catch { return ''; }
}

let browser = null, userDataDir = null;
process.on('exit', () => {
  // The last resort (an exception, the overall timeout): nothing outlives the test.
  for (const c of children) if (alive(c)) signalGroup(c, 'SIGKILL');
  const bp = browser && browser.process();
  if (bp && bp.exitCode === null) { try { bp.kill('SIGKILL'); } catch { /* gone */ } }
  if (userDataDir) fs.rmSync(userDataDir, { recursive: true, force: true });
});

let finishing = false;
async function finish(reason) {
  if (finishing) return;
  finishing = true;
  if (reason) fail(reason);
  if (browser) {
    await Promise.race([browser.close().catch(() => {}), sleep(5000)]);
    const bp = browser.process();
    if (bp && bp.exitCode === null) bp.kill('SIGKILL');
  }
  await Promise.all(children.map(c => stop(c)));
  // The node and the console must stop cleanly at SIGINT (under ASan: no leak, no error).
  for (const c of children.filter(c => c.name === 'node' || c.name === 'console')) {
    if (c.killed) fail(`the ${c.name} did not stop within 10 s of SIGINT (killed)`);
    else if (c.code !== null && c.code !== 0) fail(`the ${c.name} exited ${c.code}${c.stopping ? ' at SIGINT' : ' early'}: ${tail(c.err)}`);
  }
  console.log(`${passed} passed, ${failures.length} failed`);
  if (failures.length) {
    console.log('failures:');
    for (const f of failures) console.log(`  - ${f}`);
    console.log(`logs and screenshots: ${OUT}`);
  }
  process.exit(failures.length ? 1 : 0);
}
const overall = setTimeout(() => finish(`overall timeout: the test took more than ${TIMEOUT_S} s`), TIMEOUT_S * 1000);
process.on('uncaughtException', e => finish(`exception: ${e && e.stack ? e.stack.split('\n').slice(0, 3).join(' ') : e}`));
process.on('unhandledRejection', e => finish(`unhandled rejection: ${e && e.message ? e.message : e}`));
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => finish(`stopped by ${sig}`));

// ---- the page ---------------------------------------------------------------------------------

let page = null;
const pageErrors = [];
async function hook(fn, arg) {
  try { return await page.evaluate(fn, arg); } catch { return null; }  // e.g. during a reload
}
const walkers = () => hook(() => window.pdrnavConsole ? window.pdrnavConsole.walkers() : null);
async function until(timeoutMs, fn, everyMs = 100) {
  const end = Date.now() + timeoutMs;
  for (;;) {
    const v = await fn();
    if (v) return v;
    if (Date.now() >= end) return null;
    await sleep(everyMs);
  }
}
const row = name => `li.walker[data-walker="${name}"]`;
async function screenshot(name) {
  const file = path.join(OUT, name);
  await page.screenshot({ path: file });
  log(`screenshot ${file}`);
}
async function fitAll() {
  await page.click('#fit-all');
  await sleep(400);
}

// ---- the run ----------------------------------------------------------------------------------

async function main() {
  fs.mkdirSync(OUT, { recursive: true });
  log(`pdrnav ${CLI}, domain ${DOMAIN}${SECURE ? ', secure' : ''}, replay speed ${SPEED}, output ${OUT}`);
  let puppeteer;
  try {
    puppeteer = (await import('puppeteer-core')).default;
  } catch (e) {
    return finish(`puppeteer-core is not installed: run (cd tests/browser && npm ci) (${e.message})`);
  }
  for (const [what, file] of [['pdrnav', CLI], ['chromium', CHROMIUM], ['walk 32', WALKS.red], ['walk 33', WALKS.green]]) {
    if (!fs.existsSync(file)) return finish(`${what} not found: ${file}`);
  }
  const help = spawnSync(CLI, ['console', '--help'], { encoding: 'utf8', timeout: 20000 });
  if (!/--http\b/.test(help.stdout || '')) return finish('pdrnav console has no --http option (is the browser console built?)');

  // A deployment copy of its own (the magnetometer writes its calibration next to it). With
  // an origin, the exports place the tracks on the Earth; the secure run keeps none, for the 409.
  const cfgDir = path.join(OUT, 'node' + SUFFIX);
  fs.mkdirSync(cfgDir, { recursive: true });
  const config = path.join(cfgDir, 'auto.yaml');
  let yaml = fs.readFileSync(path.join(SRC, 'config', 'auto.yaml'), 'utf8');
  const withOrigin = !SECURE;
  if (withOrigin) {
    yaml += '\norigin: {lat_deg: 46.5191, lon_deg: 6.5668, alt_m: 380}\n';
    {
      // A site plan under the tracks: 100 m x 80 m around the start.
      fs.writeFileSync(path.join(cfgDir, 'site-plan.svg'),
        '<svg xmlns="http://www.w3.org/2000/svg" width="500" height="400"><rect width="500" height="400" fill="#e8eef8"/>' +
        '<rect x="100" y="100" width="300" height="200" fill="none" stroke="#7080a0" stroke-width="6"/></svg>\n');
      yaml += 'live:\n  map_overlay:\n    image: site-plan.svg\n' +
        '    south_west: [46.518741, 6.566145]\n    north_east: [46.519460, 6.567455]\n';
    }
  }
  fs.writeFileSync(config, yaml);
  const hasOverlay = /map_overlay/.test(yaml);

  const dds = ['--domain', DOMAIN, '--loopback'];
  if (SECURE) {
    const pki = path.join(OUT, 'pki');
    const made = spawnSync('bash', [path.join(SRC, 'tools', 'make-test-pki.sh'), pki], { encoding: 'utf8', timeout: 60000 });
    if (made.status !== 0) return finish(`make-test-pki.sh failed: ${(made.stderr || made.stdout || '').trim().split('\n').pop()}`);
    dds.push('--secure', '--pki', pki);
  }
  const node = start('node', ['live', '--config', config, '--sensor', 'lord-3dm-gx5-25', '--duration', String(TIMEOUT_S + 60), ...dds]);
  const consoleArgs = ['console', '--http', '127.0.0.1:0', '--silent-after', String(SILENT_AFTER_S), ...dds];
  // The plain run gives the console the deployment (origin, site plan) and a token, which the
  // page must then carry on every request (a console off loopback always has one).
  const givenToken = SECURE ? '' : Math.random().toString(36).slice(2, 14);
  if (!SECURE) consoleArgs.push('--config', config, '--http-token', givenToken);
  const con = start('console', consoleArgs, { pipeStdout: true });

  // Its first stdout line: "pdrnav console: http://127.0.0.1:PORT/?token=...".
  const conOut = fs.createWriteStream(con.out);
  const url = await new Promise(resolve => {
    let buf = '', found = false;
    const timer = setTimeout(() => resolve(null), 20000);
    con.child.stdout.on('data', d => {
      conOut.write(d);
      if (found) return;
      buf += d;
      const nl = buf.indexOf('\n');
      if (nl < 0) return;
      found = true;
      clearTimeout(timer);
      const m = /^pdrnav console: (http:\/\/\S+)/.exec(buf.slice(0, nl));
      resolve(m ? m[1] : null);
    });
    con.exited.then(() => resolve(null));
  });
  if (!url) return finish(`the console printed no "pdrnav console: URL" first line: ${tail(con.err) || tail(con.out)}`);
  const token = new URL(url).searchParams.get('token') || '';
  if (!check(token === givenToken, `console at ${url}`, `the console's address ${url} does not carry the token given (${givenToken || 'none'})`)) return finish();

  const downloads = path.join(OUT, 'downloads' + SUFFIX);
  fs.rmSync(downloads, { recursive: true, force: true });
  fs.mkdirSync(downloads, { recursive: true });
  ({ browser, userDataDir } = await launchChromium(puppeteer, {
    downloadBehavior: { policy: 'allow', downloadPath: downloads },
    protocolTimeout: 30000,
  }));
  page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  const pageLog = fs.createWriteStream(path.join(OUT, `page${SUFFIX}.log`));
  page.on('console', m => pageLog.write(`${stamp()} ${m.type()}: ${m.text()}\n`));
  page.on('pageerror', e => { pageErrors.push(e.message); pageLog.write(`${stamp()} pageerror: ${e.message}\n`); });
  await page.goto(url, { waitUntil: 'load', timeout: 20000 });
  const up = await until(15000, () => hook(() => window.pdrnavConsole && window.pdrnavConsole.connected && window.pdrnavConsole.snapshots >= 1));
  if (!check(up, 'the page loaded and got its first snapshot', 'the page never connected to /api/events (no snapshot in 15 s)')) return finish();
  if (hasOverlay) {
    const img = await until(5000, () => hook(() => {
      const o = window.pdrnavConsole.overlay;
      const el = o && o.getElement();
      return el && el.complete && el.naturalWidth > 0 ? el.naturalWidth : null;
    }));
    check(img, 'the site plan is drawn under the tracks', 'the deployment has a map_overlay but the page shows no loaded overlay image');
  }

  // The walkers start after the page is up: their tracks must appear and grow.
  const replays = {};
  for (const [name, walk] of Object.entries(WALKS)) {
    replays[name] = start(`replay-${name}`, ['replay', '--input', walk, '--sensor', 'lord-3dm-gx5-25', '--walker', name,
      '--speed', String(SPEED), '--wait', '60', '--no-progress', ...dds]);
  }
  // Silence is watched from now on: first time each walker is grey, and whether it went grey while walking.
  const greyAt = {}, greyEarly = {};
  let watching = true;
  const watcher = (async () => {
    while (watching) {
      const w = await walkers();
      for (const name of Object.keys(WALKS)) {
        if (!w || !w[name]) continue;
        if (w[name].grey && alive(replays[name]) && !greyEarly[name]) greyEarly[name] = { at: Date.now(), label: w[name].label };
        if (!w[name].grey) delete greyAt[name];
        else if (!greyAt[name] && !alive(replays[name])) greyAt[name] = { at: Date.now(), w: w[name] };
      }
      await sleep(150);
    }
  })();

  const appear = await until(SECURE ? 90000 : 45000, async () => {
    const w = await walkers();
    return w && w.red && w.green && w.red.points > 0 && w.green.points > 0 ? w : null;
  }, 200);
  if (!check(appear, 'a polyline per walker appears (red, green)', `no track on the page: ${JSON.stringify(await walkers())}; replay: ${tail(replays.red.err)}`)) return finish();
  for (const name of ['red', 'green']) {
    const w = appear[name];
    check(/^#[0-9a-f]{6}$/i.test(w.color) && w.drawnColor === w.color, `${name}'s track is drawn in its colour ${w.color}`,
      `${name}: drawn in ${w.drawnColor}, its colour is ${w.color}`);
  }
  check(appear.red.color !== appear.green.color, 'red and green have different colours', `red and green share the colour ${appear.red.color}`);
  const grown = await until(15000, async () => {
    const w = await walkers();
    return w && w.red.points >= appear.red.points + 3 && w.green.points >= appear.green.points + 3 ? w : null;
  }, 250);
  check(grown, 'both tracks grow as footfalls arrive', `the tracks did not grow in 15 s (red ${appear.red.points}, green ${appear.green.points} points)`);

  // The context, chosen in red's select as an operator would.
  await page.select(`${row('red')} select.context`, 'indoor');
  const indoor = await until(8000, async () => {
    const w = await walkers();
    return w && /\bindoor\b/.test(w.red.label) && /\bset\b/.test(w.red.label) && w.red.context === 'indoor' && w.red.context_automatic === false ? w.red : null;
  }, 200);
  check(indoor, `"indoor" from the page: red's label says indoor and set ("${indoor && indoor.label}")`,
    `red's label does not show "indoor" and "set" 8 s after choosing indoor: "${((await walkers()) || {}).red?.label}"`);
  await page.select(`${row('red')} select.context`, 'auto');
  const auto = await until(8000, async () => {
    const w = await walkers();
    return w && /\bauto\b/.test(w.red.label) && w.red.context_automatic === true ? w.red : null;
  }, 200);
  check(auto, `"auto" from the page gives red back to the classifier ("${auto && auto.label}")`,
    `red's label does not show "auto" 8 s after choosing auto: "${((await walkers()) || {}).red?.label}"`);
  if (SECURE) {
    await fitAll();
    await screenshot('console-secure.png');
    await exports(token, url, withOrigin);
    watching = false;
    await watcher;
    return finish();
  }

  // A reload: the first snapshot redraws whole tracks at once.
  const before = await walkers();
  await page.reload({ waitUntil: 'load', timeout: 20000 });
  const snap = await until(10000, () => hook(() => window.pdrnavConsole && window.pdrnavConsole.snapshots >= 1 ? window.pdrnavConsole.lastSnapshot : null), 50);
  check(snap && snap.red >= before.red.points && snap.green >= before.green.points,
    `a reload redraws whole tracks from its first snapshot (red ${snap && snap.red} >= ${before.red.points}, green ${snap && snap.green} >= ${before.green.points})`,
    `after the reload the first snapshot gave red ${snap && snap.red} points (before: ${before.red.points}), green ${snap && snap.green} (before: ${before.green.points})`);

  // Follow: the map keeps red in view as it walks (two more steps, the map still on it).
  if (alive(replays.red)) {
    const step0 = (await walkers()).red.last[0];
    await page.click(`${row('red')} button.follow`);
    const followed = await until(10000, async () => {
      const r = await hook(() => {
        const c = window.pdrnavConsole, w = c.walkers().red, m = c.map.getCenter();
        return { d: Math.hypot(m.lng - w.x, m.lat - w.y), step: w.last[0] };
      });
      return r && r.step >= step0 + 2 && r.d < 2 ? r : null;
    }, 100);
    check(followed, `Follow keeps the map on red as it walks (centre ${followed && followed.d.toFixed(2)} m from it)`,
      'the map did not follow red (its centre was never within 2 m of red two steps later, in 10 s)');
    await page.click(`${row('red')} button.follow`);
  }

  // Mark here, then a click on the map 15 m from where red is: its next point starts there.
  if (alive(replays.red)) {
    const target = await hook(() => {
      const c = window.pdrnavConsole, w = c.walkers().red;
      const t = { x: w.x + 12, y: w.y - 9 };
      c.map.setView([(t.y + w.y) / 2, (t.x + w.x) / 2], 3, { animate: false });
      return t;
    });
    await sleep(300);
    await page.click(`${row('red')} button.mark`);
    const hint = await hook(() => !document.getElementById('mark-hint').hidden);
    check(hint, '"Mark here" asks for a click on the map', '"Mark here" showed no hint to click the map');
    const px = await hook(t => {
      const c = window.pdrnavConsole, p = c.map.latLngToContainerPoint([t.y, t.x]);
      const r = document.getElementById('map').getBoundingClientRect();
      return { x: r.left + p.x, y: r.top + p.y, n: c.walkers().red.points };
    }, target);
    await page.mouse.click(px.x, px.y);
    const moved = await until(10000, async () => {
      const t = await hook(() => window.pdrnavConsole.track('red'));
      return t && t.length >= px.n + 2 ? t : null;
    }, 200);
    if (!moved) {
      fail(`no new red footfall within 10 s of the mark (replay ${alive(replays.red) ? 'still walking' : 'ended'})`);
    } else {
      const d = moved.slice(px.n, px.n + 2).map(p => Math.hypot(p[0] - target.x, p[1] - target.y));
      const away = Math.hypot(moved[px.n - 1][0] - target.x, moved[px.n - 1][1] - target.y);
      // The first new point may have been on its way before the command arrived: then the next.
      check(away > 8 && (d[0] < 2.5 || d[1] < 2.5),
        `Mark here + a map click: red's next point is ${Math.min(...d).toFixed(2)} m from the mark (the previous ${away.toFixed(1)} m)`,
        `after the mark at (${target.x.toFixed(1)}, ${target.y.toFixed(1)}) red's next points are ${d.map(v => v.toFixed(1)).join(', ')} m from it (previous ${away.toFixed(1)} m)`);
    }
  } else {
    fail('red\'s replay ended before the Follow and Mark checks: use a lower --speed');
  }

  // Mid-walk, both walkers in view.
  const midwayMs = 0.6 * 73 / SPEED * 1000;  // walk 32 lasts 73 s
  await until(Math.max(0, replays.red.startAt + midwayMs - Date.now()), () => !alive(replays.red), 200);
  await fitAll();
  await screenshot('console.png');

  // The replays end: both walkers grey within silent_after + 2 s.
  const walkS = 75 / SPEED + 60;
  await Promise.race([Promise.all(Object.values(replays).map(r => r.exited)), sleep(walkS * 1000)]);
  for (const [name, r] of Object.entries(replays)) {
    if (alive(r)) fail(`the ${name} replay did not end in ${walkS.toFixed(0)} s`);
    else if (r.code !== 0) fail(`the ${name} replay exited ${r.code}: ${tail(r.err)}`);
  }
  const lastExit = Math.max(...Object.values(replays).map(r => r.exitAt || Date.now()));
  await until(lastExit + (SILENT_AFTER_S + 2) * 1000 + 500 - Date.now(), () => greyAt.red && greyAt.green, 100);
  watching = false;
  await watcher;
  for (const name of Object.keys(WALKS)) {
    const g = greyAt[name], s = g && (g.at - replays[name].exitAt) / 1000;
    if (greyEarly[name]) fail(`${name} went grey while still walking: "${greyEarly[name].label}"`);
    check(g && s <= SILENT_AFTER_S + 2 && g.w.drawnColor !== g.w.color && /SILENT/.test(g.w.label),
      `${name} turns grey ${s && s.toFixed(1)} s after its replay ended ("${g && g.w.label}")`,
      g ? `${name} turned grey ${s.toFixed(1)} s after its replay ended (limit ${SILENT_AFTER_S + 2} s; drawn ${g.w.drawnColor}, label "${g.w.label}")`
        : `${name} is not grey ${SILENT_AFTER_S + 2} s after its replay ended: ${JSON.stringify(((await walkers()) || {})[name])}`);
  }
  await fitAll();
  await screenshot('console-silent.png');

  await exports(token, url, withOrigin);
  return finish();
}

// The export buttons: a KML of the visible walkers, or the server's 409 message shown.
async function exports(token, url, withOrigin) {
  if (withOrigin) {
    await page.click(`${row('green')} input.visible`);
    const hidden = await until(2000, async () => ((await walkers()) || {}).green?.visible === false);
    check(hidden, 'the visibility box hides green', 'green\'s visibility box did not hide it');
    const dir = path.join(OUT, 'downloads' + SUFFIX);
    const formats = {
      kml: t => /<kml[\s>]/.test(t) && /<name>[^<]*red/.test(t) && !/<name>[^<]*green/.test(t),
      geojson: t => { try { const j = JSON.parse(t); return j.type === 'FeatureCollection' && t.includes('"red"') && !t.includes('"green"'); } catch { return false; } },
      gpx: t => /<gpx[\s>]/.test(t) && /<name>[^<]*red/.test(t) && !/<name>[^<]*green/.test(t),
    };
    for (const [ext, good] of Object.entries(formats)) {
      const EXT = { kml: 'KML', geojson: 'GeoJSON', gpx: 'GPX' }[ext];
      const before = new Set(fs.readdirSync(dir));
      await page.click(`button.export[data-ext="${ext}"]`);
      const file = await until(10000, () => fs.readdirSync(dir).find(n => !before.has(n) && !n.endsWith('.crdownload') && n.endsWith('.' + ext)), 200);
      if (!file) {
        const msg = await hook(() => document.getElementById('export-msg').textContent);
        fail(`the ${EXT} button gave no file in 10 s (the page says: "${msg}")`);
        continue;
      }
      await sleep(200);  // the download's last write
      const text = fs.readFileSync(path.join(dir, file), 'utf8');
      check(good(text), `the ${EXT} button saves ${file} with red and not the hidden green (${text.length} bytes)`,
        `the ${EXT} download ${file} is not a ${ext} of red alone (${text.length} bytes: ${text.slice(0, 120).replace(/\s+/g, ' ')})`);
    }
    await page.click(`${row('green')} input.visible`);
  } else {
    // What the server says, asked directly, must be what the operator reads.
    const u = new URL('/api/export.kml', url);
    const r = await fetch(u, { headers: { Authorization: `Bearer ${token}` } });
    let error = '';
    try { error = (await r.json()).error || ''; } catch { /* not JSON */ }
    await page.click('button.export[data-ext="kml"]');
    const msg = await until(8000, () => hook(() => {
      const m = document.getElementById('export-msg');
      return m.classList.contains('error') ? m.textContent : null;
    }), 200);
    check(r.status === 409 && error && msg && msg.includes('409') && msg.includes(error),
      `without an origin the KML button shows the server's 409: "${msg}"`,
      `without an origin: GET /api/export.kml gave ${r.status} "${error}", the page says "${msg}"`);
    const files = fs.readdirSync(path.join(OUT, 'downloads' + SUFFIX));
    check(files.length === 0, 'and downloads nothing', `a failed export downloaded ${files.join(', ')}`);
  }
  check(pageErrors.length === 0, 'no script error on the page', `script errors on the page: ${pageErrors.slice(0, 3).join(' | ')}`);
}

main().catch(e => finish(`exception: ${e && e.stack ? e.stack.split('\n').slice(0, 3).join(' ') : e}`)).finally(() => clearTimeout(overall));
