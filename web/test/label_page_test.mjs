// The label page in a real browser (Debian's Chromium, headless, driven by playwright-core):
// runs `foothold label` on a small analytic map, checks that the WebGL view rendered, orders two
// groups (buttons, then keys), checks that a server error is shown on the page, asks for a boosted
// training (refused: too few groups), finishes, and checks the label file and the CLI's JSON
// summary.
//
// node web/test/label_page_test.mjs --cli build/foothold --make-map build/.../label_make_test_map
//      --chromium /usr/bin/chromium --work DIR [--screenshot FILE] [--robot go1]
// With --robot the page is checked for that robot's legs only: the group's legs carry the URDF
// robot's capsules (their links by name) and the page draws them; then the session finishes.
import { spawn, spawnSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';

function parseArgs(argv) {
  const args = {};
  for (let k = 0; k < argv.length; k += 2) {
    if (!argv[k].startsWith('--') || k + 1 >= argv.length) throw new Error(`bad argument ${argv[k]}`);
    args[argv[k].slice(2)] = argv[k + 1];
  }
  for (const need of ['cli', 'make-map', 'chromium', 'work']) {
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

// Resolves with the URL once the CLI prints it (on stderr with --json).
function waitForUrl(child, seconds) {
  return new Promise((resolve, reject) => {
    let text = '';
    const timer = setTimeout(() => reject(new Error(`no URL after ${seconds} s: ${text}`)), seconds * 1000);
    const onData = (chunk) => {
      text += chunk;
      const m = text.match(/http:\/\/127\.0\.0\.1:[0-9]+\//);
      if (m) {
        clearTimeout(timer);
        resolve(m[0]);
      }
    };
    child.stderr.on('data', onData);
    child.on('exit', (code) => reject(new Error(`foothold label exited (${code}) before serving: ${text}`)));
  });
}

function waitForExit(child, seconds) {
  return new Promise((resolve, reject) => {
    if (child.exitCode !== null) return resolve(child.exitCode);
    const timer = setTimeout(() => reject(new Error(`foothold label still running after ${seconds} s`)), seconds * 1000);
    child.on('exit', (code) => {
      clearTimeout(timer);
      resolve(code);
    });
  });
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  fs.rmSync(args.work, { recursive: true, force: true });
  fs.mkdirSync(args.work, { recursive: true });
  const mapPath = path.join(args.work, 'terrain.map');
  const labelsPath = path.join(args.work, 'labels.jsonl');
  const weightsPath = path.join(args.work, 'weights.json');
  const made = spawnSync(args['make-map'], [mapPath], { encoding: 'utf8' });
  check(made.status === 0, `test map written (${made.stderr.trim() || mapPath})`);

  const robot = args.robot ? ['--robot', args.robot] : [];
  const cli = spawn(args.cli, ['label', mapPath, '-o', labelsPath, '--port', '0', '--seed', '3',
                               '--name', 'browser', '--weights-out', weightsPath, '--json', ...robot],
                  { stdio: ['ignore', 'pipe', 'pipe'] });
  let stdout = '';
  cli.stdout.setEncoding('utf8');
  cli.stderr.setEncoding('utf8');
  cli.stdout.on('data', (chunk) => { stdout += chunk; });
  let browser = null;
  try {
    const url = await waitForUrl(cli, 60);
    check(true, `foothold label serves ${url}`);

    browser = await chromium.launch({
      executablePath: args.chromium,
      headless: true,
      args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist'],
    });
    const page = await browser.newPage({ viewport: { width: 1400, height: 860 } });
    const pageErrors = [];
    page.on('pageerror', (e) => pageErrors.push(e.message));
    page.on('console', (m) => { if (m.type() === 'error') pageErrors.push(`${m.text()} (${m.location().url})`); });
    await page.goto(url);
    await page.waitForFunction(() => window.footholdLabel && window.footholdLabel.ready &&
                                     window.footholdLabel.renders > 10, null, { timeout: 60000 });
    check(pageErrors.length === 0, `page loaded without errors ${JSON.stringify(pageErrors)}`);

    // The WebGL view is not blank: many pixels differ from the clear colour, in many colours.
    const pixels = await page.evaluate(() => {
      const src = document.querySelector('#view canvas');
      const c = document.createElement('canvas');
      c.width = src.width;
      c.height = src.height;
      const ctx = c.getContext('2d');
      ctx.drawImage(src, 0, 0);
      const data = ctx.getImageData(0, 0, c.width, c.height).data;
      let painted = 0;
      const colors = new Set();
      for (let k = 0; k < data.length; k += 4) {
        const [r, g, b] = [data[k], data[k + 1], data[k + 2]];
        if (Math.abs(r - 0xe9) + Math.abs(g - 0xed) + Math.abs(b - 0xf2) > 12) painted++;
        colors.add((r >> 3) << 10 | (g >> 3) << 5 | (b >> 3));
      }
      return { painted: painted / (data.length / 4), colors: colors.size, width: c.width };
    });
    check(pixels.width > 0 && pixels.painted > 0.2, `canvas painted (${(100 * pixels.painted).toFixed(1)} % of pixels)`);
    check(pixels.colors > 100, `canvas shows a shaded mesh (${pixels.colors} colours)`);

    const first = await page.evaluate(() => window.footholdLabel.group);
    check(first && first.candidates.length === 4, `group ${first.group_id} (${first.leg}) on the page`);
    await refusesForeignRequests(browser, page, url, first, pageErrors);
    if (args.robot) {
      await robotLegsDrawn(page, first, args, cli);
      return;
    }
    const counter = () => page.textContent('#counter');
    check((await counter()).trim() === 'saved 0', 'counter shows saved 0');

    // Order with the buttons: 2, 0, 3, then a wrong 1 undone, then 1.
    for (const k of [2, 0, 3]) await page.click(`#cand-${k}`);
    check(await page.isDisabled('#submit'), 'submit waits for all four');
    await page.click('#cand-1');
    await page.click('#undo');
    check(await page.isDisabled('#submit'), 'undo removed the last pick');
    await page.click('#cand-1');
    check(await page.isEnabled('#submit'), 'submit enabled after four picks');
    const slots = await page.$$eval('#ranking .slot .chip', (els) => els.map((e) => e.textContent));
    check(JSON.stringify(slots) === JSON.stringify(['yellow', 'green', 'purple', 'red']), `ranking shows ${slots}`);

    // A server error is shown on the page: the first submit is sent with a stale group id.
    await page.route('**/api/order', async (route) => {
      const body = JSON.parse(route.request().postData());
      body.group_id = 9999;
      await route.continue({ postData: JSON.stringify(body) });
    }, { times: 1 });
    await page.click('#submit');
    await page.waitForSelector('#message.error:not(.hidden)', { timeout: 10000 });
    const error = await page.textContent('#message');
    check(/not the group on offer/.test(error), `400 answer shown: "${error}"`);
    check(!fs.existsSync(labelsPath), 'nothing written for the rejected order (no label file yet)');
    // The browser logs the deliberate 400; anything else is an error.
    const expected = pageErrors.filter((e) => /status of 400/.test(e) && /\/api\/order/.test(e));
    check(expected.length === 1 && pageErrors.length === 1, `only the deliberate 400 was logged ${JSON.stringify(pageErrors)}`);
    pageErrors.length = 0;

    await page.click('#submit');
    await page.waitForFunction(() => document.querySelector('#counter').textContent.trim() === 'saved 1');
    const second = await page.evaluate(() => window.footholdLabel.group);
    check(second.group_id === first.group_id + 1, `next group ${second.group_id} after saving`);

    // The second group with the keyboard: 4 3 2 1, Enter.
    for (const key of ['4', '3', '2', '1']) await page.keyboard.press(key);
    await page.keyboard.press('Enter');
    await page.waitForFunction(() => document.querySelector('#counter').textContent.trim() === 'saved 2');
    // Skip the third with S.
    const third = await page.evaluate(() => window.footholdLabel.group.group_id);
    await page.keyboard.press('s');
    await page.waitForFunction((id) => window.footholdLabel.group.group_id === id + 1, third);
    check(true, `group ${third} skipped with S`);

    // Train with the boosted model: the page sends the model it shows; two groups are too few, so
    // the server's sentence is shown and no weights file is written.
    check(await page.isVisible('#train-row'), 'the Train row is shown (--weights-out given)');
    await page.selectOption('#train-model', 'boosted');
    let trainBody = null;
    await page.route('**/api/train', async (route) => {
      trainBody = JSON.parse(route.request().postData());
      await route.continue();
    }, { times: 1 });
    await page.click('#train');
    await page.waitForSelector('#message.error:not(.hidden)', { timeout: 30000 });
    const trainError = await page.textContent('#message');
    check(trainBody && trainBody.model === 'boosted', `the Train button sent ${JSON.stringify(trainBody)}`);
    check(trainError === `label file '${labelsPath}' has 1 groups for leg LF; training needs at least 10 ` +
          '(at least 10 and at least --folds 5)', `too few groups shown: "${trainError}"`);
    check(!fs.existsSync(weightsPath), 'no weights file written for the refused training');
    const trainLogged = pageErrors.filter((e) => /status of 400/.test(e) && /\/api\/train/.test(e));
    check(trainLogged.length === 1 && pageErrors.length === 1, `only the deliberate 400 was logged ${JSON.stringify(pageErrors)}`);
    pageErrors.length = 0;

    await page.waitForFunction(() => window.footholdLabel.renders > 30);
    const shot = path.join(args.work, 'label_page.png');
    await page.screenshot({ path: shot });
    if (args.screenshot) fs.copyFileSync(shot, args.screenshot);

    await page.click('#finish');
    await page.waitForSelector('#done-overlay:not(.hidden)', { timeout: 10000 });
    check(true, 'finish shows the end of the session');
    const code = await waitForExit(cli, 30);
    check(code === 0, `foothold label exited with 0 after finish (got ${code})`);
    check(pageErrors.length === 0, `no page errors ${JSON.stringify(pageErrors)}`);

    const summary = JSON.parse(stdout);
    check(summary.saved === 2 && summary.skipped === 1 && summary.stopped_by === 'finish',
          `summary: saved ${summary.saved}, skipped ${summary.skipped}, stopped by ${summary.stopped_by}`);
    const lines = fs.readFileSync(labelsPath, 'utf8').split('\n').filter((l) => l.length > 0).map((l) => JSON.parse(l));
    check(lines.length === 2, `label file holds ${lines.length} groups`);
    check(JSON.stringify(lines[0].order) === '[2,0,3,1]' && lines[0].leg === first.leg,
          `first label: ${lines[0].leg} order ${JSON.stringify(lines[0].order)}`);
    check(JSON.stringify(lines[1].order) === '[3,2,1,0]' && lines[1].leg === second.leg,
          `second label: ${lines[1].leg} order ${JSON.stringify(lines[1].order)}`);
    for (const l of lines) {
      check(l.source === 'human:browser' && l.seed === 3 && l.map === mapPath &&
            l.feature_set === 'extended' &&
            l.features.length === 4 && l.features.every((f) => f.length === 16) &&
            l.candidates.length === 4, 'label line has the fields of docs/LEARNING.md');
    }
    for (let k = 0; k < 4; k++) {
      check(Math.abs(lines[0].candidates[k][0] - first.candidates[k].position[0]) < 1e-12 &&
            Math.abs(lines[0].candidates[k][1] - first.candidates[k].position[1]) < 1e-12,
            `candidate ${k} saved where the page drew it`);
    }
  } finally {
    if (browser) await browser.close();
    if (cli.exitCode === null) cli.kill('SIGKILL');
  }
  console.log(`label page test: ${checks} passed, 0 failed`);
}

// What another site's page could send is refused and acts on nothing: a POST without the page's
// token, one as text/plain, and a "simple" text/plain POST from a page of another origin.
async function refusesForeignRequests(browser, page, url, first, pageErrors) {
  const refused = await page.evaluate(async (id) => {
    const token = document.querySelector('meta[name="foothold-token"]').content;
    const body = JSON.stringify({ group_id: id });
    const answer = async (res) => ({ status: res.status, error: (await res.json()).error });
    return {
      token,
      noToken: await answer(await fetch('/api/skip', {
        method: 'POST', headers: { 'Content-Type': 'application/json' }, body,
      })),
      plain: await answer(await fetch('/api/skip', {
        method: 'POST', headers: { 'Content-Type': 'text/plain', 'X-Foothold-Token': token }, body,
      })),
    };
  }, first.group_id);
  check(/^[0-9a-f]{32}$/.test(refused.token), 'the page carries the session token (32 hex digits)');
  check(refused.noToken.status === 403 && /needs the header X-Foothold-Token/.test(refused.noToken.error),
        `a POST without the token: ${refused.noToken.status} "${refused.noToken.error}"`);
  check(refused.plain.status === 415 && /needs Content-Type: application\/json/.test(refused.plain.error),
        `a text/plain POST: ${refused.plain.status} "${refused.plain.error}"`);
  // The browser logs the two deliberate refusals; anything else is an error.
  const logged = pageErrors.filter((e) => /status of (403|415)/.test(e) && /\/api\/skip/.test(e));
  check(logged.length === 2 && pageErrors.length === 2, `only the two refusals were logged ${JSON.stringify(pageErrors)}`);
  pageErrors.length = 0;

  const other = await browser.newPage();
  await other.setContent('<p>another site</p>');
  await other.evaluate(async (target) => {
    try {
      await fetch(target + 'api/skip', {
        method: 'POST', mode: 'no-cors', headers: { 'Content-Type': 'text/plain' }, body: '{"group_id":0}',
      });
    } catch (e) { /* the browser may refuse it itself */ }
  }, url);
  await other.close();

  const state = await page.evaluate(async () => {
    const token = document.querySelector('meta[name="foothold-token"]').content;
    return (await fetch('/api/group', { headers: { 'X-Foothold-Token': token } })).json();
  });
  check(state.status.skipped === 0 && state.group.group_id === first.group_id,
        `the refused requests skipped nothing (group ${state.group.group_id} still on offer)`);
}

// The URDF robot's legs: every reachable leg of the group carries capsules of its own links
// (Go1: FL_thigh, FR_calf, ...), with the URDF's radii, and the page drew them.
async function robotLegsDrawn(page, group, args, cli) {
  const legs = [...group.candidates, ...group.stance].filter((l) => l.reachable);
  check(legs.length > 0, `${legs.length} reachable legs in the group`);
  const prefix = { LF: 'FL_', RF: 'FR_', LB: 'RL_', RB: 'RR_' };
  for (const l of legs) {
    const name = l.leg || group.leg;
    check(l.capsules && l.capsules.length > 0 && l.capsules.every((c) => c.link.startsWith(prefix[name])),
          `${name} leg drawn from ${l.capsules.length} capsules of ${args.robot} (${[...new Set(l.capsules.map((c) => c.link))].join(', ')})`);
    // Go1's calf box 0.213 x 0.016 x 0.016 m: a capsule of radius sqrt(2) x 0.008 m.
    const calf = l.capsules.find((c) => /_calf$/.test(c.link));
    check(calf && Math.abs(calf.radius - Math.hypot(0.008, 0.008)) < 1e-12, `calf capsule radius ${calf && calf.radius}`);
    check(l.foot_sphere && Math.abs(l.foot_sphere.radius - 0.02) < 1e-12, 'foot sphere of 2 cm');
  }
  await page.waitForFunction(() => window.footholdLabel.legParts > 0 && window.footholdLabel.renders > 20);
  const parts = await page.evaluate(() => window.footholdLabel.legParts);
  check(parts >= legs.length, `page drew ${parts} leg capsules`);
  if (args.screenshot) await page.screenshot({ path: args.screenshot });
  await page.click('#finish');
  const code = await waitForExit(cli, 30);
  check(code === 0, `foothold label exited with 0 after finish (got ${code})`);
  console.log(`label page test (${args.robot}): ${checks} passed, 0 failed`);
}

main().catch((e) => {
  console.error(e.stack || String(e));
  console.log(`label page test: ${checks} passed, 1 failed`);
  process.exit(1);
});
