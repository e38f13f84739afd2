// The page of `foothold reproduce` in a real browser (Debian's Chromium, headless, driven by
// playwright-core): a short run's index.html loaded from file:// shows every image (naturalWidth
// > 0) and every inline SVG figure (laid out, every <use> resolved in the page), and every table
// has rows whose cells are all filled, with no request leaving the folder.
//
// node web/test/reproduce_page_test.mjs --cli build/foothold --chromium /usr/bin/chromium --work DIR
import { spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

function parseArgs(argv) {
  const args = {};
  for (let k = 0; k < argv.length; k += 2) {
    if (!argv[k].startsWith('--') || k + 1 >= argv.length) throw new Error(`bad argument ${argv[k]}`);
    args[argv[k].slice(2)] = argv[k + 1];
  }
  for (const need of ['cli', 'chromium', 'work']) {
    if (!args[need]) throw new Error(`missing --${need}`);
  }
  return args;
}

let checks = 0;
function check(condition, what) {
  if (!condition) throw new Error(`check failed: ${what}`);
  checks++;
  console.log(`ok ${checks} - ${what}`);
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  fs.rmSync(args.work, { recursive: true, force: true });
  fs.mkdirSync(args.work, { recursive: true });
  const out = path.join(args.work, 'page');
  const run = spawnSync(args.cli, ['reproduce', '--out', out, '--trials', '2', '--groups', '10', '--quiet'],
                        { encoding: 'utf8' });
  check(run.status === 0, `foothold reproduce wrote ${out} (${run.stderr.trim()})`);

  const browser = await chromium.launch({ executablePath: args.chromium, headless: true, args: ['--no-sandbox'] });
  try {
    const page = await browser.newPage();
    const outside = [];
    page.on('request', (r) => { if (!r.url().startsWith('file://')) outside.push(r.url()); });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(pathToFileURL(path.join(out, 'index.html')).href, { waitUntil: 'load' });
    const images = await page.evaluate(() => [...document.images].map((i) => ({
      src: i.getAttribute('src'), complete: i.complete, width: i.naturalWidth, height: i.naturalHeight })));
    for (const i of images) check(i.complete && i.width > 0 && i.height > 0, `${i.src} loaded (${i.width} x ${i.height})`);
    // The figures are inline SVG: laid out, every glyph and raster they use found in the page
    // (ids unique per figure), their text in the page's text, each linking its PNG.
    const figures = await page.evaluate(() => [...document.querySelectorAll('figure svg')].map((s) => {
      const r = s.getBoundingClientRect();
      const refs = [...s.querySelectorAll('use')].map(
        (u) => u.getAttributeNS('http://www.w3.org/1999/xlink', 'href') || u.getAttribute('href'));
      const link = s.parentElement.querySelector('figcaption a');
      return { label: (s.getAttribute('aria-label') || '').slice(0, 40), width: r.width, height: r.height,
               uses: refs.length, missing: refs.filter((h) => !h || !document.querySelector(h)).length,
               texts: s.querySelectorAll('text').length, png: link ? link.getAttribute('href') : '' };
    }));
    check(figures.length === 11, `${figures.length} figures on the page`);
    for (const f of figures) {
      check(f.width > 200 && f.height > 150 && f.uses > 0 && f.missing === 0 && f.texts > 3 &&
            f.png.endsWith('.png') && fs.existsSync(path.join(out, f.png)),
            `figure "${f.label}": ${Math.round(f.width)} x ${Math.round(f.height)} px, ${f.uses} uses, ` +
            `${f.missing} missing, ${f.texts} texts, ${f.png}`);
    }
    const tables = await page.evaluate(() => [...document.querySelectorAll('table')].map((t) => ({
      rows: t.tBodies[0] ? t.tBodies[0].rows.length : 0,
      empty: [...t.querySelectorAll('td, th')].filter((c) => c.textContent.trim() === '').length,
      first: t.rows[0] ? t.rows[0].textContent : '' })));
    check(tables.length === 6, `${tables.length} tables on the page`);
    for (const t of tables) check(t.rows > 0 && t.empty === 0, `table "${t.first.slice(0, 40)}": ${t.rows} rows, no empty cell`);
    check(outside.length === 0, `no request outside file:// ${JSON.stringify(outside)}`);
    check(errors.length === 0, `no page errors ${JSON.stringify(errors)}`);
  } finally {
    await browser.close();
  }
  console.log(`reproduce page test: ${checks} passed, 0 failed`);
}

main().catch((e) => {
  console.error(e.stack || String(e));
  console.log(`reproduce page test: ${checks} passed, 1 failed`);
  process.exit(1);
});
