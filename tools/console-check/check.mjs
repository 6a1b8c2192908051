// Drives the instructor's console in a real browser (Debian's chromium, headless, through
// puppeteer-core) as an instructor would, and prints what it saw as one JSON object.
// Usage: node check.mjs live URL OUT_DIR      a live session's console: the PASS steps fill
//                                            in, Escalate raises the fire, the session ends
//        node check.mjs records URL OUT_DIR   the records page: its sessions as text
//        node check.mjs debrief URL OUT_DIR SECONDS   the debrief scrubbed to SECONDS
//        node check.mjs open-debrief URL OUT_DIR   the records page of a debrief's console:
//                                            the first session's debrief link followed
//        node check.mjs no-token URL OUT_DIR  the page without its token
//        node check.mjs watch - OUT_DIR       the console open until the session ends (a
//                                            browser connected, for `cave bench console`):
//                                            the browser starts, writes OUT_DIR/ready, reads
//                                            the console's URL from stdin and opens it
// Screenshots go to OUT_DIR. Exits 1 with {"error"} when the page could not be driven.
import puppeteer from 'puppeteer-core';
import { mkdirSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { setPriority } from 'node:os';

const [mode, url, out, arg] = process.argv.slice(2);
mkdirSync(out, { recursive: true });
const result = { mode, dialogs: [], console_errors: [] };

const browser = await puppeteer.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  headless: true,
  // Chromium's own housekeeping off (updates, sync, background networking, crash reports):
  // what is measured is the console's page, not the browser's chores.
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--disable-breakpad', '--disable-extensions', '--mute-audio', '--no-default-browser-check'],
});
// CONSOLE_CHECK_NICE=N: the browser and every process it started at that niceness --
// their scheduler autogroups too, since Chromium puts its processes in sessions of their
// own, where a process's niceness alone counts for nothing against other sessions.
function lowerPriority() {
  const nice = Number(process.env.CONSOLE_CHECK_NICE || 0);
  if (!nice) return;
  const parent = {};
  for (const pid of readdirSync('/proc').filter((n) => /^[0-9]+$/.test(n))) {
    try {
      const stat = readFileSync('/proc/' + pid + '/stat', 'utf8');
      parent[pid] = stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1];
    } catch { /* gone */ }
  }
  const root = String(browser.process().pid);
  for (const pid of Object.keys(parent)) {
    let p = pid;
    while (p && p !== root && p !== '1' && p !== '0') p = parent[p];
    if (p !== root) continue;
    try { setPriority(Number(pid), nice); } catch { /* gone */ }
    try { writeFileSync('/proc/' + pid + '/autogroup', String(nice)); } catch { /* no autogroups */ }
  }
}

try {
  lowerPriority();
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 1000 });
  page.on('dialog', async (d) => { result.dialogs.push(d.message()); await d.dismiss(); });
  page.on('console', (m) => { if (m.type() === 'error') result.console_errors.push(m.text()); });
  page.on('pageerror', (e) => result.console_errors.push(String(e)));
  const text = (selector) => page.$eval(selector, (e) => e.textContent);

  if (mode === 'live') {
    await page.goto(url);
    await page.waitForFunction(() => document.getElementById('scenario').textContent !== 'connecting\u2026', { timeout: 20000 });
    result.scenario = await text('#scenario');
    // The fire before and after the instructor escalates it (the POST answers with the new state).
    await page.waitForFunction(() => document.getElementById('fire-now').textContent.includes('intensity'), { timeout: 20000 });
    const intensity = async () => Number((await text('#fire-now')).match(/intensity ([0-9.]+)/)[1]);
    result.intensity_before = await intensity();
    await page.click('button[data-action="escalate"]');
    await page.waitForFunction(() => [...document.querySelectorAll('#events li')].some((li) => li.textContent.includes('instructor_escalate')), { timeout: 10000 });
    result.intensity_after = await intensity();
    result.problem = await page.$eval('#problem', (e) => (e.hidden ? '' : e.textContent));
    // The PASS steps as they happen: each one's time, and whether the session was still on.
    result.pass = {};
    for (const step of ['pull', 'aim', 'squeeze', 'sweep']) {
      await page.waitForSelector('#pass-' + step + '.done', { timeout: 90000 });
      result.pass[step] = { shown: await text('#pass-' + step + ' span'), while_running: (await page.$eval('body', (b) => b.dataset.ended)) !== 'true' };
      if (step === 'squeeze') await page.screenshot({ path: out + '/console-live.png', fullPage: true });
    }
    await page.waitForFunction(() => document.body.dataset.ended === 'true', { timeout: 90000 });
    result.outcome = await text('#outcome');
    result.events = await page.$$eval('#events li', (l) => l.map((li) => li.textContent));
    await page.screenshot({ path: out + '/console-end.png', fullPage: true });
  } else if (mode === 'records') {
    await page.goto(url);
    await page.waitForFunction(() => document.body.dataset.loaded === 'true', { timeout: 20000 });
    result.rows = await page.$$eval('#sessions tbody tr', (rows) => rows.map((r) => [...r.querySelectorAll('td')].map((td) => td.textContent)));
    result.scripts = await page.$$eval('script', (s) => s.length);
    result.problem = await page.$eval('#problem', (e) => (e.hidden ? '' : e.textContent));
    result.points = await page.$$eval('#history circle', (c) => c.length);
    await page.screenshot({ path: out + '/records.png', fullPage: true });
  } else if (mode === 'debrief') {
    const t = Number(arg);
    // Each blob the page makes an image of, kept by its URL: the bytes each <img> shows.
    await page.evaluateOnNewDocument(() => {
      const make = URL.createObjectURL.bind(URL);
      window.__blobs = {};
      URL.createObjectURL = (blob) => { const u = make(blob); window.__blobs[u] = blob; return u; };
    });
    await page.goto(url + '&t=' + t);
    await page.waitForFunction((want) => document.body.dataset.shown === want.toFixed(3), { timeout: 60000 }, t);
    await page.waitForFunction(() => [...document.querySelectorAll('#walls img')].every((i) => i.complete && i.naturalWidth > 0), { timeout: 30000 });
    result.time = await text('#clock');
    result.walls = await page.$$eval('#walls img', (imgs) => imgs.map((i) => ({ wall: i.dataset.wall, width: i.naturalWidth, height: i.naturalHeight })));
    // The images the page shows, byte for byte (its CSP keeps fetch() off blob: URLs), to
    // compare with the files `cave run --wall-images` writes.
    result.frames = await page.$$eval('#walls img', async (imgs) => Promise.all(imgs.map(async (i) => {
      const bytes = new Uint8Array(await window.__blobs[i.src].arrayBuffer());
      let s = '';
      for (const b of bytes) s += String.fromCharCode(b);
      return { wall: i.dataset.wall, png_base64: btoa(s) };
    })));
    result.events_on_timeline = await page.$$eval('#timeline line', (l) => l.length);
    await page.screenshot({ path: out + '/debrief.png', fullPage: true });
  } else if (mode === 'open-debrief') {
    await page.goto(url);
    await page.waitForFunction(() => document.body.dataset.loaded === 'true', { timeout: 20000 });
    result.links = await page.$$eval('#sessions a.debrief-link', (a) => a.map((l) => l.getAttribute('href')));
    if (result.links.length === 0) throw new Error('the records page links no session to its debrief');
    await Promise.all([page.waitForNavigation(), page.click('#sessions a.debrief-link')]);
    await page.waitForFunction(() => document.body.dataset.shown === '0.000', { timeout: 60000 });
    await page.waitForFunction(() => [...document.querySelectorAll('#walls img')].every((i) => i.complete && i.naturalWidth > 0), { timeout: 30000 });
    result.page_mode = await page.evaluate(() => document.body.dataset.mode);
    result.scenario = await text('#scenario');
    result.walls = await page.$$eval('#walls img', (imgs) => imgs.length);
    result.events_on_timeline = await page.$$eval('#timeline line', (l) => l.length);
    await page.screenshot({ path: out + '/opened-debrief.png', fullPage: true });
  } else if (mode === 'watch') {
    // Started and idle before the session: what is measured is a connected browser, not its launch.
    writeFileSync(out + '/ready', 'ready\n');
    const target = url !== '-' ? url : await new Promise((resolve) => {
      let input = '';
      process.stdin.on('data', (d) => {
        input += d;
        if (input.includes('\n')) resolve(input.trim());
      });
    });
    await page.goto(target);
    lowerPriority();  // the page's renderer process is new
    // Counted in the page and read once at the end: the harness adds no traffic of its own
    // while the session runs (but one check a second whether it has ended).
    await page.evaluate(() => {
      window.__updates = 0;
      new MutationObserver(() => { window.__updates++; }).observe(document.body, { attributes: true, attributeFilter: ['data-time'] });
    });
    await page.waitForFunction(() => document.body.dataset.ended === 'true', { timeout: 600000, polling: 1000 });
    result.updates = await page.evaluate(() => window.__updates);
    result.time = await text('#clock');
  } else if (mode === 'no-token') {
    await page.goto(url);
    await page.waitForFunction(() => !document.getElementById('problem').hidden, { timeout: 20000 });
    result.problem = await text('#problem');
  } else {
    throw new Error('unknown mode ' + mode);
  }
} catch (e) {
  result.error = String(e && e.stack ? e.stack : e);
} finally {
  await browser.close();
}
// Ends once the line is out: process.exit() would cut a write to a pipe short (the
// debrief's frames make the line long).
process.stdout.write(JSON.stringify(result) + '\n', () => process.exit(result.error ? 1 : 0));
