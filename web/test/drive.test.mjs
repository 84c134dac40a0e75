// Browser test: a person drives table_slide by keyboard in headless Chromium against a real station
// (teleprog run --ui, in-process, paced): the page loads, the scene graph holds the scenario's
// objects and the robot, the canvas is not blank, keys move the tool in free mode (and the key
// press to moved-tool latency is measured), a guarded approach makes contact and the mode shows
// freeze, slide mode keeps the tool on the table, lift off, the timeline shows streams reaching
// done and the task succeeds. Screenshots go to --out.
//   node drive.test.mjs --bin BUILD/bin --source SRC --port P --out DIR [--link configs/links/test_short.yaml]
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { launch } from './browser.mjs';
import { args, startStation, until, percentile } from './station.mjs';

const a = args();
const out = a.out || '.';
fs.mkdirSync(out, { recursive: true });
const TABLE_TOP_Z = 0.07;      // scenarios/table_slide.yaml: the modelled table's top face
const FINGERTIP_BELOW_E = 0.151;  // the fingers' tips below E (the scenario's header)

test('a person drives table_slide by keyboard in the browser', { timeout: 240000 }, async (t) => {
  const station = await startStation({ bin: a.bin, source: a.source, scenario: 'scenarios/table_slide.yaml',
    link: a.link || 'configs/links/test_short.yaml', port: Number(a.port), operator: 'human', report: path.join(out, 'drive_report.json') });
  const browser = await launch();
  const page = browser.page;
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const shot = (name) => page.screenshot({ path: path.join(out, `${name}.png`), timeout: 60000 });
  try {
    await page.goto(station.url);
    await t.test('the page loads and shows the scene and the robot', async () => {
      await until(page, () => window.teleprog.hello && window.teleprog.frame);
      const names = await page.evaluate(() => window.teleprog.scene.names());
      for (const n of ['table', 'tool', 'puma', 'puma.link0', 'puma.link6', 'ghost', 'task_frame']) assert.ok(names.includes(n), `scene graph lacks ${n}`);
      await until(page, () => window.teleprog.frame.ghost !== null);
      assert.deepEqual(errors, []);
    });

    await t.test('the canvas is not blank', async () => {
      await page.waitForTimeout(500);
      // The WebGL canvas itself (preserveDrawingBuffer), drawn into a 2D canvas and counted.
      const lit = await page.evaluate(async () => {
        const img = new Image();
        img.src = document.getElementById('canvas').toDataURL('image/png');
        await img.decode();
        const c = document.createElement('canvas');
        c.width = img.width; c.height = img.height;
        const g = c.getContext('2d');
        g.drawImage(img, 0, 0);
        const d = g.getImageData(0, 0, c.width, c.height).data;
        const bg = [d[0], d[1], d[2]];
        let differ = 0;
        for (let i = 0; i < d.length; i += 4) if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) differ += 1;
        return { differ, total: d.length / 4 };
      });
      await shot('start');
      assert.ok(lit.differ > 0.05 * lit.total, `only ${lit.differ} of ${lit.total} pixels differ from the background`);
    });

    await t.test('keys move the tool in free mode; key press to moved tool on screen measured', async () => {
      await page.click('#control');
      await until(page, () => window.teleprog.controller === window.teleprog.client);
      const x0 = await page.evaluate(() => window.teleprog.frame.X_WE.p[0]);
      for (let i = 0; i < 25; ++i) {  // short taps of +x: each one a latency sample
        await page.keyboard.down('KeyD');
        await page.waitForTimeout(160);
        await page.keyboard.up('KeyD');
        await page.waitForTimeout(220);
      }
      await page.waitForTimeout(300);
      const s = await page.evaluate(() => ({ x: window.teleprog.frame.X_WE.p[0], mode: window.teleprog.frame.mode, lat: window.teleprog.keyLatencyMs,
        arrival: window.teleprog.keyArrivalMs, renderMs: window.teleprog.renderMs }));
      assert.equal(s.mode, 'free_general');
      assert.ok(s.x > x0 + 0.005, `the tool moved ${(s.x - x0).toFixed(4)} m along +x`);
      assert.ok(s.lat.length >= 10, `${s.lat.length} latency samples`);
      const median = percentile(s.lat, 0.5), p99 = percentile(s.lat, 0.99);
      // Of which: the key press to the moved tool's frame arriving (input timer, socket, station
      // cycle, frame timer), the rest the page's drawing.
      const arrivalMedian = percentile(s.arrival, 0.5), arrivalP99 = percentile(s.arrival, 0.99);
      fs.writeFileSync(path.join(out, 'key_latency.json'), JSON.stringify({ samples_ms: s.lat, median_ms: median, p99_ms: p99,
        arrival_samples_ms: s.arrival, arrival_median_ms: arrivalMedian, arrival_p99_ms: arrivalP99 }, null, 1));
      console.log(`key press to moved tool on screen: median ${median.toFixed(1)} ms, p99 ${p99.toFixed(1)} ms over ${s.lat.length} presses; ` +
        `to its frame arriving: median ${arrivalMedian.toFixed(1)} ms, p99 ${arrivalP99.toFixed(1)} ms`);
      // Back over the middle of the table.
      await page.keyboard.down('KeyA');
      await until(page, (x) => window.teleprog.frame.X_WE.p[0] < x + 0.002, x0, 20000);
      await page.keyboard.up('KeyA');
    });

    await t.test('a guarded approach makes contact and the mode shows freeze', async () => {
      await page.keyboard.down('KeyF');
      await until(page, () => window.teleprog.frame.contacts.length > 0, null, 30000);
      await page.keyboard.up('KeyF');
      await until(page, () => document.getElementById('mode').textContent === 'freeze');
      const c = await page.evaluate(() => window.teleprog.frame.contacts[0]);
      assert.equal(c.env, 'table');
      assert.ok(c.n_W[2] > 0.99, `contact normal ${c.n_W}`);
      await shot('contact');
    });

    await t.test('in slide mode the tool stays on the table', async () => {
      await page.keyboard.press('Digit5');
      await until(page, () => window.teleprog.frame.mode === 'slide');
      const z0 = await page.evaluate(() => window.teleprog.frame.X_WE.p[2]);
      const x0 = await page.evaluate(() => window.teleprog.frame.X_WE.p[0]);
      const zs = [];
      await page.keyboard.down('KeyD');
      for (let i = 0; i < 20; ++i) {
        await page.waitForTimeout(100);
        zs.push(await page.evaluate(() => [window.teleprog.frame.X_WE.p[2], window.teleprog.frame.contacts.length]));
      }
      await page.keyboard.up('KeyD');
      const x1 = await page.evaluate(() => window.teleprog.frame.X_WE.p[0]);
      assert.ok(x1 > x0 + 0.02, `slid ${(x1 - x0).toFixed(4)} m`);
      for (const [z, n] of zs) {
        assert.ok(Math.abs(z - z0) < 1e-4, `E left the surface: z ${z} vs ${z0}`);
        assert.ok(n > 0, 'the contact was lost while sliding');
      }
      assert.ok(Math.abs(z0 - FINGERTIP_BELOW_E - TABLE_TOP_Z) < 0.003, `the fingertips at ${(z0 - FINGERTIP_BELOW_E).toFixed(4)} m, the table top at ${TABLE_TOP_Z}`);
      await shot('slide');
    });

    await t.test('lift off, finish: the timeline shows the streams reaching done and the task succeeds', async () => {
      await page.keyboard.down('KeyR');
      await until(page, () => window.teleprog.frame.contacts.length === 0 && window.teleprog.frame.mode === 'free_general', null, 20000);
      await page.waitForTimeout(800);
      await page.keyboard.up('KeyR');
      await page.keyboard.press('End');
      const done = await until(page, () => window.teleprog.done, null, 60000);
      assert.ok(done.success, `the task failed: ${done.summary}`);
      const counts = await page.evaluate(() => window.teleprog.timeline.counts());
      assert.ok(counts.done > 3, `the timeline shows ${JSON.stringify(counts)}`);
      assert.equal(Object.keys(counts).filter((s) => s !== 'done').length, 0, `not all done: ${JSON.stringify(counts)}`);
      const wire = await page.evaluate(() => ({ bytes: window.teleprog.bytes, frames: window.teleprog.frames, s: (performance.now() - window.teleprog.startMs) / 1000 }));
      fs.writeFileSync(path.join(out, 'drive_traffic.json'), JSON.stringify(wire));
      await shot('done');
      const exit = await station.exited;
      assert.equal(exit.code, 0, exit.stdout + exit.stderr);
      assert.match(exit.stdout, /success|task time/);
    });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    station.proc.kill('SIGTERM');
  }
});
