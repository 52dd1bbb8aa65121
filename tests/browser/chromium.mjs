// Debian's Chromium, headless, for the console's test and benchmark: never a downloaded
// browser. The flags keep it off this machine's closed network (background requests, QUIC,
// component updates and sync would each be refused, many at a time) and it runs as root.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const CHROMIUM = '/usr/bin/chromium';

// A fresh profile folder (the caller removes it) and the browser; `extra` adds launch options.
export async function launchChromium(puppeteer, extra = {}) {
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), 'pdrnav-chromium-'));
  const browser = await puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    userDataDir,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
    ...extra,
  });
  return { browser, userDataDir };
}
