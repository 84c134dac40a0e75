// Starting a real station for the browser tests: `teleprog run --ui` in-process (paced at
// wall-clock time), on the test's own port, inside the loopback namespace CTest runs in.
import { spawn } from 'node:child_process';
import path from 'node:path';

export function args(argv = process.argv.slice(2)) {
  const out = {};
  for (let i = 0; i < argv.length; i += 2) out[argv[i].replace(/^--/, '')] = argv[i + 1];
  return out;
}

// Starts the station; resolves with {url, proc, exited (a promise of {code, stdout})} once it
// prints its display's URL.
export function startStation({ bin, source, scenario, link, port, operator = 'auto', report, extra = [] }) {
  const cmd = path.join(bin, 'teleprog');
  const argv = ['run', '--ui', '--ui-port', String(port), '--operator', operator, '--scenario', path.resolve(source, scenario),
    '--link', path.resolve(source, link), '--report', report, ...extra];
  const proc = spawn(cmd, argv, { stdio: ['ignore', 'pipe', 'pipe'], cwd: source });
  let stdout = '';
  let stderr = '';
  const exited = new Promise((resolve) => proc.on('exit', (code) => resolve({ code, stdout, stderr })));
  const ready = new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no URL from the station within 30 s:\n${stdout}\n${stderr}`)), 30000);
    proc.stdout.on('data', (d) => {
      stdout += d;
      const m = stdout.match(/open (http:\/\/\S+) in a browser/);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    proc.stderr.on('data', (d) => { stderr += d; });
    proc.on('exit', (code) => { clearTimeout(timer); reject(new Error(`the station exited (${code}) before serving:\n${stdout}\n${stderr}`)); });
  });
  return ready.then((url) => ({ url, proc, exited }));
}

// Waits for fn(window.teleprog) in the page to be true; returns its value.
export async function until(page, fn, arg, timeoutMs = 20000) {
  const h = await page.waitForFunction(fn, arg, { timeout: timeoutMs, polling: 50 });
  return h.jsonValue();
}

export function percentile(xs, p) {
  const s = [...xs].sort((a, b) => a - b);
  return s[Math.min(s.length - 1, Math.floor(p * (s.length - 1) + 0.5))];
}
