// The viewer page in a real browser (Debian's Chromium, driven by playwright-core; no browser
// download): records a trial with `explora run`, writes its page with `explora view`, then plays,
// drags, toggles and clicks it and checks what it drew against the database (sqlite3).
// Usage: node viewer_browser_test.mjs --explora BIN --workdir DIR [--chromium PATH]
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 ? process.argv[i + 1] : fallback;
};
const explora = arg('--explora');
const work = path.resolve(arg('--workdir', 'viewer-browser-test'));
const chromiumPath = arg('--chromium', '/usr/bin/chromium');
const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
const { chromium } = createRequire(path.join(root, 'tools/viewer-test/package.json'))('playwright-core');
const run = (cmd, args) => execFileSync(cmd, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
const sql = (db, q) => JSON.parse(run('sqlite3', ['-json', db, q]) || '[]');

// one trial for every check: market exploration sends messages (links), EKF gives covariances,
// estimated landmarks and NEES
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const db = path.join(work, 'v.db');
const trial = JSON.parse(run(explora, ['run', 'small', '--planner', 'market', '--robots', '3', '--slam', 'ekf', '--seed', '3', '--db', db, '--json']));
const trialId = trial.trial_id;
assert.match(trialId, /^[0-9a-f]{16}$/);
const pageDir = path.join(work, 'page');
run(explora, ['view', db, '--trial', trialId, '-o', pageDir]);
const pageUrl = pathToFileURL(path.join(pageDir, 'index.html')).href;

let browser, page;
const problems = [];  // console errors and uncaught exceptions, over the whole run
test.before(async () => {
  browser = await chromium.launch({ executablePath: chromiumPath, headless: true });
  page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  // generous: ctest runs this beside the rest of the suite on two cores
  page.setDefaultTimeout(120000);
  page.on('console', (m) => { if (m.type() === 'error') problems.push('console: ' + m.text()); });
  page.on('pageerror', (e) => problems.push('exception: ' + e.message));
  page.on('request', (r) => { if (!r.url().startsWith('file:') && !r.url().startsWith('data:')) problems.push('network: ' + r.url()); });
  await page.goto(pageUrl);
  await page.waitForFunction(() => window.explora && (window.explora.ready || window.explora.error));
});
test.after(async () => { if (browser) await browser.close(); });

const drawn = () => page.evaluate(() => window.explora.drawn);
// a digest of the map canvas's pixels (FNV-1a over its RGBA words): cheaper than a screenshot
const mapPixels = () => page.evaluate(() => {
  const c = document.getElementById('map'), px = new Uint32Array(c.getContext('2d').getImageData(0, 0, c.width, c.height).data.buffer);
  let h = 0x811c9dc5;
  for (let i = 0; i < px.length; ++i) h = Math.imul(h ^ px[i], 0x01000193);
  return h >>> 0;
});

test('the page opens offline and shows the trial identity', async () => {
  assert.equal(await page.evaluate(() => window.explora.error), null);
  const identity = await page.textContent('#identity');
  assert.ok(identity.includes(trialId), identity);
  assert.ok(identity.includes('seed 3'), identity);
  assert.match(await page.textContent('#title'), /small · market · SLAM ekf · 3 robots/);
  const steps = sql(db, `select count(*) as n from team_steps where trial_id='${trialId}'`)[0].n;
  assert.equal(await page.evaluate(() => window.explora.data.steps.kept), steps);
  assert.match(await page.textContent('#decimation'), new RegExp(`All ${steps} recorded steps`));
  assert.ok((await page.$$('#metrics tr')).length > 10);
});

test('play advances the cursor, pause stops it', async () => {
  // the slowest speed, so that a busy machine cannot reach the end before the pause
  await page.selectOption('#speed', '5');
  await page.click('#play');
  await page.waitForFunction(() => window.explora.drawn.index >= 2, null, { timeout: 30000 });
  await page.click('#play');
  assert.equal(await page.evaluate(() => window.explora.playing()), false);
  const a = (await drawn()).index;
  await page.waitForTimeout(300);
  assert.equal((await drawn()).index, a);
  await page.selectOption('#speed', '20');
});

test('dragging the slider to step k draws the database pose at k', async () => {
  const maxIndex = await page.evaluate(() => window.explora.data.steps.kept - 1);
  const k = Math.round(0.6 * maxIndex);
  const box = await page.locator('#slider').boundingBox();
  const current = (await drawn()).index;
  // the thumb's centre runs from half a thumb in from each end; 16 px is Chromium's thumb
  const xOf = (i) => box.x + 8 + (box.width - 16) * (i / maxIndex);
  await page.mouse.move(xOf(current), box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(xOf(k), box.y + box.height / 2, { steps: 12 });
  await page.mouse.up();
  let at = (await drawn()).index;
  assert.ok(Math.abs(at - k) <= Math.max(3, 0.02 * maxIndex), `the drag landed at ${at}, aimed at ${k}`);
  // the arrow keys take it the last few steps
  await page.locator('#slider').focus();
  while (at !== k) {
    await page.keyboard.press(at < k ? 'ArrowRight' : 'ArrowLeft');
    at = (await drawn()).index;
  }
  const d = await drawn();
  assert.equal(await page.locator('#slider').inputValue(), String(k));
  const rows = sql(db, `select robot, true_x, true_y, true_theta, est_x, est_y, est_theta from robot_steps
                        where trial_id='${trialId}' and step=${d.step} order by robot`);
  assert.equal(rows.length, 3);
  assert.equal(d.poses.length, 3);
  const quantum = 0.5e-4 + 1e-9;  // the page holds lengths and angles to 1e-4
  for (const r of rows) {
    const p = d.poses[r.robot];
    for (const [got, want] of [[p.true[0], r.true_x], [p.true[1], r.true_y], [p.true[2], r.true_theta],
                               [p.estimated[0], r.est_x], [p.estimated[1], r.est_y], [p.estimated[2], r.est_theta]])
      assert.ok(Math.abs(got - want) <= quantum, `robot ${r.robot} at step ${d.step}: drew ${got}, the database holds ${want}`);
  }
  // the readout says the same
  assert.ok((await page.textContent("#readout")).includes(`robot 0: true (${d.poses[0].true[0].toFixed(3)}, ${d.poses[0].true[1].toFixed(3)}`));
});

test('each layer switches off and on', async () => {
  // a step with messages in flight, so that the links have something to draw
  const linkStep = await page.evaluate(() => {
    const e = window.explora.data.events.find((x) => x[2] === 'MESSAGE' && x[0] > 20);
    return e ? e[0] : -1;
  });
  assert.ok(linkStep > 0, 'the market trial sends messages');
  await page.evaluate((s) => window.explora.setStep(s), linkStep);
  const names = await page.evaluate(() => window.explora.layerNames);
  const mustDraw = ['grid', 'frontiers', 'walls', 'true_landmarks', 'estimated_landmarks', 'true_paths', 'estimated_paths',
    'true_poses', 'estimated_poses', 'covariance', 'goals', 'camera', 'comms'];
  const box = (name) => `input[data-layer="${name}"]`;
  const on = (await drawn()).layers;
  for (const name of mustDraw) assert.ok(on[name] > 0, `layer ${name} draws nothing at step ${linkStep}`);
  // each switched off in turn draws nothing
  for (const name of names) {
    await page.click(box(name));
    assert.equal(await page.isChecked(box(name)), false);
    assert.equal((await drawn()).layers[name], 0, `layer ${name} still drawn when switched off`);
  }
  const blank = await mapPixels();
  // each alone: what it draws shows (nothing else covers it), and goes again when switched off
  for (const name of names) {
    await page.click(box(name));
    assert.equal((await drawn()).layers[name], on[name], `layer ${name} switched on again`);
    if (on[name] > 0) assert.ok(blank !== await mapPixels(), `layer ${name} on its own changed no pixel`);
    await page.click(box(name));
    assert.ok(blank === await mapPixels(), `layer ${name} left pixels behind when switched off`);
  }
  // back on (through the page's own switch, to spare fifteen more clicks on a busy machine)
  await page.evaluate((all) => all.forEach((name) => window.explora.setLayer(name, true)), names);
  assert.deepEqual((await drawn()).layers, on);
  for (const name of names) assert.equal(await page.isChecked(box(name)), true);
});

test('clicking an event moves the cursor to its step', async () => {
  await page.selectOption('#event-window', '250');
  const now = (await drawn()).step;
  const items = page.locator('#events li[data-step]');
  assert.ok(await items.count() > 1);
  let target = null;
  for (let i = 0; i < await items.count(); ++i) {
    const s = +(await items.nth(i).getAttribute('data-step'));
    if (s !== now) { target = i; break; }
  }
  assert.notEqual(target, null, 'an event at another step');
  const step = +(await items.nth(target).getAttribute('data-step'));
  await items.nth(target).click();
  const d = await drawn();
  const kept = await page.evaluate(() => window.explora.data.steps.step);
  assert.equal(d.step, kept.find((s) => s >= step));
  assert.ok(d.step !== now);
});

test('clicking a curve jumps there; arrows step one', async () => {
  const box = await page.locator('#curves').boundingBox();
  const n = await page.evaluate(() => window.explora.data.steps.kept);
  await page.mouse.click(box.x + box.width * 0.3, box.y + box.height * 0.5);
  const i = (await drawn()).index;
  const expected = ((box.width * 0.3 * (await page.evaluate(() => window.devicePixelRatio))) - 50) /
    ((await page.evaluate(() => document.getElementById('curves').width)) - 60) * (n - 1);
  assert.ok(Math.abs(i - expected) <= 2, `curve click went to ${i}, expected about ${expected}`);
  await page.keyboard.press('ArrowRight');
  assert.equal((await drawn()).index, i + 1);
  await page.keyboard.press('ArrowLeft');
  assert.equal((await drawn()).index, i);
});

test('follow one robot, then the team', async () => {
  const team = await mapPixels();
  await page.selectOption('#follow', '1');
  assert.equal((await drawn()).follow, 1);
  assert.ok(team !== await mapPixels());
  await page.selectOption('#follow', '-1');
  assert.equal((await drawn()).follow, -1);
});

test('the screenshot is not blank', async () => {
  await page.evaluate(() => window.explora.setIndex(window.explora.data.steps.kept - 1));
  await page.screenshot({ path: path.join(work, 'viewer.png') });
  const stats = await page.evaluate(() => {
    const c = document.getElementById('map'), ctx = c.getContext('2d');
    const px = ctx.getImageData(0, 0, c.width, c.height).data, colours = new Set();
    let notWhite = 0;
    for (let i = 0; i < px.length; i += 4) {
      colours.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
      if (px[i] < 250 || px[i + 1] < 250 || px[i + 2] < 250) ++notWhite;
    }
    return { colours: colours.size, inked: notWhite / (px.length / 4) };
  });
  assert.ok(stats.colours > 20, `only ${stats.colours} colours drawn`);
  assert.ok(stats.inked > 0.2, `only ${(100 * stats.inked).toFixed(1)} % of the map drawn`);
  assert.ok(fs.statSync(path.join(work, 'viewer.png')).size > 20000);
});

test('no console errors, no network', () => {
  assert.deepEqual(problems, []);
});

test('a page of another format version is refused with a message', async () => {
  const html = fs.readFileSync(path.join(pageDir, 'index.html'), 'utf8');
  const changed = html.replace(/"version":1([,}])/, '"version":99$1');
  assert.notEqual(changed, html);
  const other = path.join(work, 'v99.html');
  fs.writeFileSync(other, changed);
  const p = await browser.newPage();
  p.setDefaultTimeout(120000);
  const errors = [];
  p.on('pageerror', (e) => errors.push(e.message));
  await p.goto(pathToFileURL(other).href);
  await p.waitForFunction(() => window.explora && window.explora.error);
  assert.match(await p.textContent('#error'), /format version 99; this viewer reads version 1/);
  assert.equal(await p.isVisible('#viewer'), false);
  assert.deepEqual(errors, []);
  await p.close();
});
