// The viewer page's size, opening time and scrubbing frame rate in headless Chromium
// (docs/benchmarks.md). Records one 5-robot trial on `blocks` (EKF), writes its page, opens it
// five times, then scrubs: on every animation frame for 4 s the slider jumps 7 kept steps on (an
// `input` event, as a drag sends), which redraws the map, the curves' cursor and the event log.
// Usage: node bench/viewer_bench.mjs --explora build/cli/explora [--workdir DIR] [--planner NAME]
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const explora = arg('--explora', 'build/cli/explora');
const work = path.resolve(arg('--workdir', 'out/viewer-bench'));
const planner = arg('--planner', 'nearest-frontier');
const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '..');
const { chromium } = createRequire(path.join(root, 'tools/viewer-test/package.json'))('playwright-core');
const run = (args) => execFileSync(explora, args, { encoding: 'utf8' });

fs.mkdirSync(work, { recursive: true });
const db = path.join(work, 'blocks5.db');
const trial = JSON.parse(run(['run', 'blocks', '--robots', '5', '--planner', planner, '--slam', 'ekf', '--db', db, '--json']));
const t0 = process.hrtime.bigint();
const line = run(['view', db, '--trial', trial.trial_id, '-o', path.join(work, 'page')]).trim();
const writeS = Number(process.hrtime.bigint() - t0) / 1e9;
const file = path.join(work, 'page', 'index.html');
const bytes = fs.statSync(file).size;

const browser = await chromium.launch({ executablePath: arg('--chromium', '/usr/bin/chromium'), headless: true });
const opens = [];
for (let i = 0; i < 5; ++i) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  page.setDefaultTimeout(300000);  // a busy machine: measure, do not give up
  const start = Date.now();
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => window.explora && window.explora.ready);
  // navigation start to the first frame drawn, as the page saw it, and as this script did
  const inPage = await page.evaluate(() => performance.now());
  opens.push({ wall_ms: Date.now() - start, page_ms: inPage });
  if (i < 4) await page.close();
}
const page = browser.contexts()[0].pages().at(-1);
const scrub = await page.evaluate(() => new Promise((done) => {
  const slider = document.getElementById('slider'), n = +slider.max + 1, draws = [];
  let frames = 0, i = 0;
  const start = performance.now();
  function frame(now) {
    i = (i + 7) % n;
    slider.value = i;
    const a = performance.now();
    slider.dispatchEvent(new Event('input'));
    draws.push(performance.now() - a);
    ++frames;
    if (now - start < 4000) return requestAnimationFrame(frame);
    draws.sort((x, y) => x - y);
    done({ frames, seconds: (performance.now() - start) / 1000, kept: n, mean_draw_ms: draws.reduce((s, x) => s + x, 0) / draws.length,
           p95_draw_ms: draws[Math.floor(0.95 * (draws.length - 1))], max_draw_ms: draws.at(-1) });
  }
  requestAnimationFrame(frame);
}));
await browser.close();
const median = (xs) => xs.slice().sort((a, b) => a - b)[xs.length >> 1];
const result = {
  trial: trial.trial_id, planner, steps: scrub.kept, page: line, bytes, mb: +(bytes / 1e6).toFixed(2), write_s: +writeS.toFixed(2),
  open_wall_ms: opens.map((o) => o.wall_ms), open_page_ms: opens.map((o) => Math.round(o.page_ms)),
  open_wall_median_ms: median(opens.map((o) => o.wall_ms)),
  scrub_fps: +(scrub.frames / scrub.seconds).toFixed(1), mean_draw_ms: +scrub.mean_draw_ms.toFixed(2),
  p95_draw_ms: +scrub.p95_draw_ms.toFixed(2), max_draw_ms: +scrub.max_draw_ms.toFixed(2),
};
console.log(JSON.stringify(result, null, 1));
