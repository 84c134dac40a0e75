// Browser test: a remote error (seed §4.9) as the person at the browser sees it. In
// tests/web/table_slide_low.yaml the table is 10 mm lower in truth, so the guarded approach into
// the modelled table fails at the remote: the banner names the failed command and the remote's
// reason (with a sound), the station holds her and rolls the model back (the table moves to its
// sensed pose), she resumes, approaches again, slides, lifts off and the task succeeds.
//   node error.test.mjs --bin BUILD/bin --source SRC --port P --out DIR
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { launch } from './browser.mjs';
import { args, startStation, until } from './station.mjs';

const a = args();
const out = a.out || '.';
fs.mkdirSync(out, { recursive: true });
const TRUE_TABLE_OFFSET_M = -0.010;  // tests/web/table_slide_low.yaml truth

test('a remote error raises the alert, and resume continues the task to success', { timeout: 240000 }, async (t) => {
  const station = await startStation({ bin: a.bin, source: a.source, scenario: 'tests/web/table_slide_low.yaml',
    link: a.link || 'configs/links/test_short.yaml', port: Number(a.port), operator: 'human', report: path.join(out, 'error_report.json') });
  const browser = await launch();
  const page = browser.page;
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  const shot = (name) => page.screenshot({ path: path.join(out, `${name}.png`), timeout: 60000 });
  const tableZ = () => page.evaluate(() => window.teleprog.frame.bodies.find((b) => b.name === 'table').X_WO.p[2]);
  try {
    await page.goto(station.url);
    await until(page, () => window.teleprog.frame);
    await page.click('#control');
    await until(page, () => window.teleprog.controller === window.teleprog.client);
    const z0 = await tableZ();

    await t.test('the failed guarded approach raises the banner with the command and the reason', async () => {
      await page.keyboard.down('KeyF');
      await until(page, () => window.teleprog.frame.contacts.length > 0, null, 30000);
      await page.keyboard.up('KeyF');
      await until(page, () => !document.getElementById('banner').hidden, null, 30000);
      const text = await page.textContent('#banner-text');
      assert.match(text, /Remote error/);
      const e = await page.evaluate(() => window.teleprog.remoteError);
      assert.ok(e && e.seq > 0 && e.reason.length > 0, JSON.stringify(e));
      assert.ok(text.includes(String(e.seq)) && text.includes(e.op), `the banner names the failed command: ${text}`);
      assert.ok(await page.evaluate(() => window.teleprog.beeps > 0), 'no sound was played');
    });

    await t.test('the station holds the operator and rolls the model back to the sensed table', async () => {
      await until(page, () => window.teleprog.frame.phase === 'awaiting_operator', null, 30000);
      await until(page, () => !document.getElementById('resume').disabled);
      const z1 = await tableZ();
      assert.ok(Math.abs(z1 - z0 - TRUE_TABLE_OFFSET_M) < 0.002, `the table moved ${(z1 - z0).toFixed(4)} m`);
      await shot('error_banner');
    });

    await t.test('resume: the operator approaches the corrected table again, slides, lifts off and finishes', async () => {
      await page.click('#resume');
      await until(page, () => window.teleprog.frame.phase === 'running', null, 20000);
      await until(page, () => document.getElementById('banner').hidden);
      await page.keyboard.down('KeyF');
      await until(page, () => window.teleprog.frame.contacts.length > 0, null, 30000);
      await page.keyboard.up('KeyF');
      await page.keyboard.press('Digit5');
      await until(page, () => window.teleprog.frame.mode === 'slide');
      await page.keyboard.down('KeyD');
      await page.waitForTimeout(1200);
      await page.keyboard.up('KeyD');
      await page.keyboard.down('KeyR');
      await until(page, () => window.teleprog.frame.contacts.length === 0, null, 20000);
      await page.waitForTimeout(600);
      await page.keyboard.up('KeyR');
      await page.keyboard.press('End');
      const done = await until(page, () => window.teleprog.done, null, 60000);
      assert.ok(done.success, `the task failed: ${done.summary}`);
      assert.match(done.summary, /1 recoveries/);
      await shot('error_done');
      const exit = await station.exited;
      assert.equal(exit.code, 0, exit.stdout + exit.stderr);
    });
    assert.deepEqual(pageErrors, []);
  } finally {
    await browser.close();
    station.proc.kill('SIGTERM');
  }
});
