// Makes the README's picture of the display (docs/ui_display.png): a person drives table_slide over
// the earth-moon link by keyboard, and the picture is taken while she slides along the table with
// the remote robot's ghost a round trip behind.
//   node web/test/screenshot.mjs --bin build/bin --source . --port 18790 --out docs/ui_display.png
import path from 'node:path';
import { launch } from './browser.mjs';
import { args, startStation, until } from './station.mjs';

const a = args();
const station = await startStation({ bin: a.bin, source: a.source, scenario: 'scenarios/table_slide.yaml',
  link: 'configs/links/earth_moon.yaml', port: Number(a.port || 18790), operator: 'human', report: '/tmp/teleprog_screenshot_report.json' });
const browser = await launch();
const page = browser.page;
try {
  await page.goto(station.url);
  await until(page, () => window.teleprog.frame && window.teleprog.frame.ghost);
  await page.click('#control');
  await until(page, () => window.teleprog.controller === window.teleprog.client);
  await page.keyboard.down('KeyF');
  await until(page, () => window.teleprog.frame.contacts.length > 0, null, 60000);
  await page.keyboard.up('KeyF');
  await page.keyboard.press('Digit5');
  await until(page, () => window.teleprog.frame.mode === 'slide');
  await page.keyboard.down('KeyD');
  await page.keyboard.down('KeyF');  // pressing on the table while sliding: the rendered force shows
  await page.waitForTimeout(2200);
  await page.evaluate(() => window.teleprog.scene.controls.dispatchEvent({ type: 'change' }));
  await page.screenshot({ path: path.resolve(a.out || 'ui_display.png') });
  await page.keyboard.up('KeyF');
  await page.keyboard.up('KeyD');
  console.log(`wrote ${a.out}`);
} finally {
  await browser.close();
  station.proc.kill('SIGTERM');
}
