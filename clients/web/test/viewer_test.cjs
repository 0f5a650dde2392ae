// The web viewer in a real browser: Debian's Chromium driven by
// playwright-core, against a real hyselamd on 127.0.0.1:0 filled through
// the CLI (gRPC).
//
//   node viewer_test.cjs HYSELAMD HYSELAM WEB_ROOT OUT_DIR [--bench]
//
// Checks: a map of 20 places loads and shows every name; a pose reported
// over gRPC moves the robot's marker within 500 ms; a rename changes the
// label without a reload; the screenshot goes to OUT_DIR/viewer.png.
// --bench also times the first paint of a 150-place map (the event
// stream's lag under load is bench/http_events, without a browser).

'use strict';
const { chromium } = require('playwright-core');
const { spawn, execFile } = require('child_process');
const fs = require('fs');
const os = require('os');
const path = require('path');
const { promisify } = require('util');

const run = promisify(execFile);
const [hyselamd, cli, webRoot, outDir] = process.argv.slice(2, 6);
const bench = process.argv.includes('--bench');
const ROOMS = 20;

function fail(message) {
  console.error(`FAIL: ${message}`);
  process.exitCode = 1;
  throw new Error(message);
}
function check(condition, message) {
  if (!condition) fail(message);
  console.log(`ok: ${message}`);
}

async function startServer(work) {
  const portFile = path.join(work, 'port');
  const server = spawn(hyselamd, [
    '--listen', '127.0.0.1:0', '--http', '127.0.0.1:0', '--http-root', webRoot,
    '--db', path.join(work, 'h.db'), '--port-file', portFile, '--log-level', 'warning',
  ], { stdio: ['ignore', 'inherit', 'inherit'] });
  for (let i = 0; i < 300; ++i) {
    if (fs.existsSync(portFile)) {
      const [grpc, http] = fs.readFileSync(portFile, 'utf8').trim().split('\n').map(Number);
      if (grpc > 0 && http > 0) return { server, grpc: `127.0.0.1:${grpc}`, http: `http://127.0.0.1:${http}` };
    }
    await new Promise((r) => setTimeout(r, 20));
  }
  server.kill();
  fail('hyselamd did not start');
}

const hyselam = (server, ...args) => run(cli, ['--server', server.grpc, ...args]);

// A row of rooms of 4 m, "room 0"... as a person would draw them.
async function makeFloor(server, name, rooms) {
  await hyselam(server, 'map', 'create', name);
  for (let k = 0; k < rooms; ++k) {
    const x = 4 * (k % 25), y = 4 * Math.floor(k / 25);
    await hyselam(server, 'place', 'add', name, '--name', `room ${k}`,
      '--polygon', `${x},${y};${x + 4},${y};${x + 4},${y + 4};${x},${y + 4}`);
  }
}

async function openViewer(browser, server, map) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const errors = [];
  page.on('pageerror', (error) => errors.push(String(error)));
  await page.goto(`${server.http}/?map=${map}`);
  await page.waitForSelector('body[data-ready="true"]', { timeout: 10000 });
  return { page, errors };
}

async function markerTransform(page, robotName) {
  return page.evaluate((name) => {
    for (const g of document.querySelectorAll('g.robot')) {
      if (g.querySelector('text').textContent === name) return g.getAttribute('transform');
    }
    return null;
  }, robotName);
}

async function main() {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'hyselam-viewer-'));
  const server = await startServer(work);
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--disable-dev-shm-usage'] });
  try {
    await makeFloor(server, 'floor', ROOMS);
    await hyselam(server, 'robot', 'pose', 'floor', 'r1', '2', '2', '0');
    const { page, errors } = await openViewer(browser, server, 'floor');

    const labels = await page.$$eval('text.label', (nodes) => nodes.map((n) => n.textContent));
    for (let k = 0; k < ROOMS; ++k) check(labels.includes(`room ${k}`), `the label "room ${k}" is shown`);
    check((await page.$$('polygon.place')).length === ROOMS, `${ROOMS} places drawn`);
    check(await page.$('#live.on') !== null || await page.waitForSelector('#live.on', { timeout: 3000 }),
      'the event stream is live');

    // A pose over gRPC moves the marker.
    const before = await markerTransform(page, 'r1');
    check(before === 'translate(2 -2)', `the robot is drawn where it reported (${before})`);
    await hyselam(server, 'robot', 'pose', 'floor', 'r1', '10', '2', '0');
    const sent = Date.now();
    await page.waitForFunction(() => {
      for (const g of document.querySelectorAll('g.robot')) {
        if (g.getAttribute('transform') === 'translate(10 -2)') return true;
      }
      return false;
    }, null, { timeout: 2000, polling: 'raf' });
    const lag = Date.now() - sent;
    check(lag <= 500, `the marker moved ${lag} ms after the pose was acknowledged (<= 500)`);

    // A rename over gRPC changes the label, no reload.
    const places = JSON.parse((await hyselam(server, 'place', 'list', 'floor', '--json')).stdout);
    const room3 = (places.places || []).find((p) => p.words.some((w) => w.text === 'room 3'));
    check(room3 !== undefined, 'the CLI lists room 3');
    await hyselam(server, 'place', 'rename', 'floor', room3.id, 'the fishbowl');
    await page.waitForFunction((id) => {
      const label = document.querySelector(`text.label[data-label="${id}"]`);
      return label && label.textContent.startsWith('the fishbowl');
    }, room3.id, { timeout: 2000 });
    check(true, 'the renamed place shows its new name');
    const version = await page.textContent('#map-version');
    check(version === `version ${ROOMS + 2}`, `the map's version followed without a reload (${version})`);

    // An object told in English appears in its room, live.
    await hyselam(server, 'tell', 'floor', 'There is a red mug on the table in room 5.');
    await page.waitForFunction(() => document.querySelectorAll('rect.object').length >= 2, null,
      { timeout: 2000 });
    const mugX = await page.$$eval('rect.object', (nodes) =>
      Math.max(...nodes.map((n) => Number(n.getAttribute('x')))));
    check(mugX > 20 && mugX < 24, `the mug and its table are drawn in room 5 (x ${mugX.toFixed(1)})`);

    // A click shows the place's words and where they came from.
    await page.click(`polygon[data-place="${room3.id}"]`);
    await page.waitForSelector('#details .word');
    const details = await page.textContent('#details');
    check(details.includes('the fishbowl') && details.includes('from edit'),
      'the details show the name and its source');

    fs.mkdirSync(outDir, { recursive: true });
    await page.screenshot({ path: path.join(outDir, 'viewer.png') });
    check(errors.length === 0, `no script errors (${errors.join('; ')})`);
    await page.close();

    if (bench) await benchmark(browser, server);
  } finally {
    await browser.close();
    server.server.kill('SIGTERM');
  }
}

// The first paint of a 150-place map: from the map's request to its
// places and names drawn.
async function benchmark(browser, server) {
  await makeFloor(server, 'big', 150);
  const paints = [];
  for (let i = 0; i < 5; ++i) {
    const { page } = await openViewer(browser, server, 'big');
    paints.push(await page.evaluate(() => window.hyselamViewer.firstPaintMs));
    await page.close();
  }
  paints.sort((a, b) => a - b);
  console.log(`bench: first paint of a 150-place map: median ${paints[2].toFixed(0)} ms (5 loads: ${paints.map((p) => p.toFixed(0)).join(', ')})`);

}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
