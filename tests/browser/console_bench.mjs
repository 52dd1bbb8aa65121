#!/usr/bin/env node
// The browser console's acceptance benchmark (issue 15): 50 walkers at 10x speed into one
// page. pdrnav_live_bench runs its own node and publishes walk 32 for every walker; the
// console (--http, same domain) serves the page in Debian's Chromium; after a warm-up the
// page's own hooks give its frame times and footfall-to-pixel latency (node publication to
// the frame after the track was drawn, one clock: the same host).
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

import { CHROMIUM, launchChromium } from './chromium.mjs';

const HELP = `usage: node tests/browser/console_bench.mjs [--walkers 50] [--rate 2000] [--seconds 60] [--warmup 10] [--json] [--check]

  --walkers N   walkers (default 50)
  --rate R      samples/s per walker (default 2000: walk 32 is 200 Hz, so 10x)
  --seconds S   pdrnav_live_bench's timed run (default 60)
  --warmup W    seconds after every walker's track is on the page before measuring (default 10)
  --json        one JSON object on stdout (after the human line on stderr)
  --check       exit 3 unless the latency p99 is under 500 ms (the goal)
  --timeout S   overall limit, every process killed after it (default S + 180)

Prints the page's frame time (rAF intervals) and footfall-to-pixel latency, p50/p99/max, over
the measured window (from the warm-up's end to the last footfall drawn), and the bench's own
node-side latency. env: PDRNAV_CLI (build/bin/pdrnav), PDRNAV_LIVE_BENCH (default: beside
PDRNAV_CLI), PDRNAV_SOURCE_DIR, PDRNAV_DOMAIN (default 170), PDRNAV_TEST_OUTPUT (logs; default a
temp folder). Exit 0 when measured, 1 when the run failed.
`;

const argv = process.argv.slice(2);
if (argv.includes('--help') || argv.includes('-h')) {
  process.stdout.write(HELP);
  process.exit(0);
}
const flags = new Set(['--json', '--check']);
const numbers = { '--walkers': 50, '--rate': 2000, '--seconds': 60, '--warmup': 10, '--timeout': 0 };
for (let i = 0; i < argv.length; i++) {
  const a = argv[i];
  if (flags.has(a)) continue;
  if (!(a in numbers)) usage(`unknown argument ${a}`);
  const v = Number(argv[++i]);
  if (!(v >= 0) || (a !== '--warmup' && !(v > 0))) usage(`${a} needs a positive number`);
  numbers[a] = v;
}
function usage(message) {
  process.stderr.write(`console_bench: ${message}\n${HELP}`);
  process.exit(2);
}
const JSON_OUT = argv.includes('--json');
const WALKERS = numbers['--walkers'], RATE = numbers['--rate'], SECONDS = numbers['--seconds'], WARMUP = numbers['--warmup'];
const TIMEOUT_S = numbers['--timeout'] || SECONDS + 180;
const GOAL_P99_MS = 500;

const HERE = path.dirname(fileURLToPath(import.meta.url));
const SRC = path.resolve(process.env.PDRNAV_SOURCE_DIR || path.join(HERE, '..', '..'));
const CLI = path.resolve(process.env.PDRNAV_CLI || path.join(SRC, 'build', 'bin', 'pdrnav'));
const BENCH = path.resolve(process.env.PDRNAV_LIVE_BENCH || path.join(path.dirname(CLI), 'pdrnav_live_bench'));
const OUT = path.resolve(process.env.PDRNAV_TEST_OUTPUT || fs.mkdtempSync(path.join(os.tmpdir(), 'pdrnav-console-bench-')));
const DOMAIN = String(process.env.PDRNAV_DOMAIN || 170);

const t0 = Date.now();
const sleep = ms => new Promise(r => setTimeout(r, ms));
function note(line) { process.stderr.write(`${((Date.now() - t0) / 1000).toFixed(1).padStart(6)} s  ${line}\n`); }

// ---- child processes (as in console_test.mjs) -------------------------------------------------

const children = [];
function start(name, file, args) {
  const errFd = fs.openSync(path.join(OUT, `${name}.err`), 'w');
  const child = spawn(file, args, { stdio: ['ignore', 'pipe', errFd], detached: true });
  fs.closeSync(errFd);
  const c = { name, child, exitAt: null, code: null, stdout: '' };
  const log = fs.createWriteStream(path.join(OUT, `${name}.out`));
  child.stdout.on('data', d => { c.stdout += d; log.write(d); });
  c.exited = new Promise(resolve => child.on('exit', code => { c.exitAt = Date.now(); c.code = code; resolve(); }));
  child.on('error', e => finish(`cannot start ${file}: ${e.message}`));
  children.push(c);
  return c;
}
const alive = c => c.exitAt === null && c.child.pid !== undefined;
function signalGroup(c, sig) { try { process.kill(-c.child.pid, sig); } catch { /* gone */ } }
async function stop(c) {
  if (!alive(c)) return;
  signalGroup(c, 'SIGINT');
  await Promise.race([c.exited, sleep(5000)]);
  if (alive(c)) { signalGroup(c, 'SIGKILL'); await Promise.race([c.exited, sleep(2000)]); }
}
const tail = (text, n = 2) => String(text || '').trim().split('\n').slice(-n).join(' | ');
const readErr = name => { try { return fs.readFileSync(path.join(OUT, `${name}.err`), 'utf8'); } catch { return ''; } };

let browser = null, userDataDir = null, finishing = false;
process.on('exit', () => {
  for (const c of children) if (alive(c)) signalGroup(c, 'SIGKILL');
  const bp = browser && browser.process();
  if (bp && bp.exitCode === null) { try { bp.kill('SIGKILL'); } catch { /* gone */ } }
  if (userDataDir) fs.rmSync(userDataDir, { recursive: true, force: true });
});
async function finish(error, code) {
  if (finishing) return;
  finishing = true;
  if (browser) {
    await Promise.race([browser.close().catch(() => {}), sleep(5000)]);
    const bp = browser.process();
    if (bp && bp.exitCode === null) bp.kill('SIGKILL');
  }
  await Promise.all(children.map(stop));
  if (error) {
    process.stderr.write(`console_bench: ${error} (logs: ${OUT})\n`);
    if (JSON_OUT) process.stdout.write(JSON.stringify({ format_version: 1, mode: 'console', ok: false, problem: error }) + '\n');
  }
  process.exit(error ? 1 : code || 0);
}
setTimeout(() => finish(`overall timeout of ${TIMEOUT_S} s`), TIMEOUT_S * 1000);
process.on('uncaughtException', e => finish(`exception: ${e && e.message ? e.message : e}`));
process.on('unhandledRejection', e => finish(`unhandled rejection: ${e && e.message ? e.message : e}`));
for (const sig of ['SIGINT', 'SIGTERM']) process.on(sig, () => finish(`stopped by ${sig}`));

// CPU seconds (user + system) of a process so far, from /proc/PID/stat.
function cpuSeconds(pid) {
  try {
    const stat = fs.readFileSync(`/proc/${pid}/stat`, 'utf8');
    const f = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
    return (Number(f[11]) + Number(f[12])) / 100;  // utime, stime (fields 14, 15) in clock ticks (100 Hz)
  } catch { return NaN; }
}
// Chromium's whole process tree (browser, renderer, GPU, utility).
function treeCpuSeconds(root) {
  const kids = new Map();
  for (const d of fs.readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const stat = fs.readFileSync(`/proc/${d}/stat`, 'utf8');
      const ppid = Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]);
      if (!kids.has(ppid)) kids.set(ppid, []);
      kids.get(ppid).push(Number(d));
    } catch { /* gone */ }
  }
  let sum = 0;
  const todo = [root];
  while (todo.length) {
    const p = todo.pop();
    const s = cpuSeconds(p);
    if (s === s) sum += s;
    for (const k of kids.get(p) || []) todo.push(k);
  }
  return sum;
}

// ---- the run ----------------------------------------------------------------------------------

async function main() {
  fs.mkdirSync(OUT, { recursive: true });
  let puppeteer;
  try {
    puppeteer = (await import('puppeteer-core')).default;
  } catch (e) {
    return finish(`puppeteer-core is not installed: run (cd tests/browser && npm ci) (${e.message})`);
  }
  for (const [what, file] of [['pdrnav', CLI], ['pdrnav_live_bench', BENCH], ['chromium', CHROMIUM]]) {
    if (!fs.existsSync(file)) return finish(`${what} not found: ${file}`);
  }
  if (!/--http\b/.test(spawnSync(CLI, ['console', '--help'], { encoding: 'utf8', timeout: 20000 }).stdout || '')) {
    return finish('pdrnav console has no --http option');
  }
  note(`${WALKERS} walkers at ${RATE} samples/s for ${SECONDS} s, domain ${DOMAIN}, logs in ${OUT}`);
  const con = start('console', CLI, ['console', '--http', '127.0.0.1:0', '--silent-after', '3', '--domain', DOMAIN, '--loopback']);
  const url = await new Promise(resolve => {
    const timer = setInterval(() => {
      const nl = con.stdout.indexOf('\n');
      if (nl >= 0 || !alive(con)) {
        clearInterval(timer);
        const m = /^pdrnav console: (http:\/\/\S+)/.exec(con.stdout.slice(0, Math.max(nl, 0)));
        resolve(m ? m[1] : null);
      }
    }, 50);
    setTimeout(() => { clearInterval(timer); resolve(null); }, 20000);
  });
  if (!url) return finish(`the console printed no "pdrnav console: URL" line: ${tail(readErr('console'))}`);

  ({ browser, userDataDir } = await launchChromium(puppeteer, {
    protocolTimeout: 60000,
  }));
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 800 });
  const pageErrors = [];
  page.on('pageerror', e => pageErrors.push(e.message));
  await page.goto(url, { waitUntil: 'load', timeout: 20000 });
  const hook = async fn => { try { return await page.evaluate(fn); } catch { return null; } };
  for (let i = 0; i < 150 && !(await hook(() => window.pdrnavConsole && window.pdrnavConsole.snapshots >= 1)); i++) await sleep(100);
  if (!(await hook(() => window.pdrnavConsole.snapshots >= 1))) return finish('the page got no snapshot in 15 s');

  const bench = start('live_bench', BENCH, ['throughput', '--walkers', String(WALKERS), '--rate', String(RATE),
    '--seconds', String(SECONDS), '--domain', DOMAIN, '--json']);
  const total = () => hook(() => {
    const w = window.pdrnavConsole.walkers();
    let points = 0, drawn = 0;
    for (const k in w) { points += w[k].points; if (w[k].points > 0) drawn++; }
    return { points, drawn, walkers: Object.keys(w).length };
  });
  let seen = null;
  for (const end = Date.now() + 90000; Date.now() < end && alive(bench); await sleep(500)) {
    seen = await total();
    if (seen && seen.drawn >= WALKERS) break;
  }
  if (!seen || seen.drawn < WALKERS) {
    return finish(`only ${seen ? seen.drawn : 0} of ${WALKERS} walkers on the page (bench: ${tail(readErr('live_bench'))})`);
  }
  note(`every walker on the page; warm-up ${WARMUP} s`);
  const warm = Date.now();
  await sleep(Math.min(WARMUP, 5) * 1000);
  try {  // mid-walk, in the warm-up: a screenshot stalls the page a moment
    await page.click('#fit-all');
    await sleep(500);
    const shot = path.join(OUT, 'console-bench.png');
    await page.screenshot({ path: shot });
    note(`screenshot ${shot}`);
  } catch (e) {
    note(`no screenshot: ${e.message}`);
  }
  await sleep(Math.max(0, warm + WARMUP * 1000 - Date.now()));
  await hook(() => window.pdrnavConsole.resetStats());
  const startAt = Date.now(), startPoints = (await total()).points;
  const cpu0 = { console: cpuSeconds(con.child.pid), chromium: treeCpuSeconds(browser.process().pid) };

  // The window ends with the last footfall drawn: keep the stats of the last poll that saw growth.
  let last = { points: startPoints, stats: null, at: startAt, cpu: cpu0 };
  let quiet = 0;
  while (quiet < 3) {
    await sleep(1000);
    const t = await total();
    if (t && t.points > last.points) {
      last = { points: t.points, stats: await hook(() => window.pdrnavConsole.stats()), at: Date.now(),
        cpu: { console: cpuSeconds(con.child.pid), chromium: treeCpuSeconds(browser.process().pid) } };
      quiet = 0;
    } else {
      quiet++;
    }
    if (Date.now() - startAt > (SECONDS + 60) * 1000) break;
  }
  await Promise.race([bench.exited, sleep(90000)]);
  let node = null;
  try { node = JSON.parse(bench.stdout.trim().split('\n').pop()).result; } catch { /* reported below */ }
  if (bench.code !== 0) note(`pdrnav_live_bench exited ${bench.code}: ${tail(readErr('live_bench'))}`);
  const s = last.stats;
  if (!s || !s.latency_ms.count) return finish('no footfall was measured on the page after the warm-up');
  const measured = (last.at - startAt) / 1000;
  const r = {
    format_version: 1,
    mode: 'console',
    walkers: WALKERS,
    rate: RATE,
    speed: RATE / 200,
    measured_s: Number(measured.toFixed(1)),
    points_drawn: last.points,
    points_measured: last.points - startPoints,
    frames: s.frames,
    frame_ms: s.frame_ms,
    latency_ms: s.latency_ms,
    console_cpu_fraction: Number(((last.cpu.console - cpu0.console) / measured).toFixed(3)),
    chromium_cpu_fraction: Number(((last.cpu.chromium - cpu0.chromium) / measured).toFixed(3)),
    page_errors: pageErrors.length,
    goal_latency_p99_ms: GOAL_P99_MS,
    goal_met: s.latency_ms.p99 < GOAL_P99_MS,
    node: node && { footfalls_received: node.footfalls_received, latency_p99_ms: node.latency_p99_ms,
      node_cpu_fraction: node.node_cpu_fraction, keeps_up: node.keeps_up },
    ok: true,
  };
  const f = v => (v == null ? '-' : Number(v).toFixed(1));
  const line = `console bench: ${WALKERS} walkers at ${r.speed}x, ${measured.toFixed(0)} s measured, ${r.points_measured} footfalls drawn: ` +
    `frame p50 ${f(s.frame_ms.p50)} p99 ${f(s.frame_ms.p99)} max ${f(s.frame_ms.max)} ms (${s.frames} frames); ` +
    `footfall-to-pixel p50 ${f(s.latency_ms.p50)} p99 ${f(s.latency_ms.p99)} max ${f(s.latency_ms.max)} ms (${s.latency_ms.count}); ` +
    `CPU console ${r.console_cpu_fraction}, chromium ${r.chromium_cpu_fraction} of a core; ` +
    `goal p99 < ${GOAL_P99_MS} ms: ${r.goal_met ? 'met' : 'NOT met'}` +
    (node ? `; node latency p99 ${f(node.latency_p99_ms)} ms` : '') + (pageErrors.length ? `; PAGE ERRORS: ${pageErrors[0]}` : '');
  if (JSON_OUT) {
    process.stderr.write(line + '\n');
    process.stdout.write(JSON.stringify(r) + '\n');
  } else {
    process.stdout.write(line + '\n');
  }
  return finish(null, argv.includes('--check') && !r.goal_met ? 3 : 0);
}

main().catch(e => finish(`exception: ${e && e.stack ? e.stack.split('\n').slice(0, 3).join(' ') : e}`));
