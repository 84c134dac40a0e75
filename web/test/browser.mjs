// Launching Debian's Chromium headless for the browser tests (playwright-core, which downloads no
// browser): WebGL on SwiftShader, no background networking (the machine has no internet).
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const CHROMIUM_FLAGS = [
  '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox',
  '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update',
  '--disable-sync', '--disable-default-apps', '--disable-extensions', '--metrics-recording-only',
  '--autoplay-policy=no-user-gesture-required',
];

export async function launch(extraFlags = (process.env.TELEPROG_CHROMIUM_FLAGS || '').split(' ').filter(Boolean)) {
  const executablePath = process.env.TELEPROG_CHROMIUM || '/usr/bin/chromium';
  if (!fs.existsSync(executablePath)) throw new Error(`no Chromium at ${executablePath} (scripts/install-deps installs Debian's chromium)`);
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'teleprog-chromium-'));
  const context = await chromium.launchPersistentContext(userDataDir, {
    executablePath, headless: true, args: [...CHROMIUM_FLAGS, ...extraFlags], viewport: { width: 1400, height: 860 },
  });
  // The window's own tab, in front: a tab in the background gets no animation frames.
  const page = context.pages()[0] || await context.newPage();
  await page.bringToFront();
  return { context, page, close: async () => { await context.close(); fs.rmSync(userDataDir, { recursive: true, force: true }); } };
}
