// The browser checks of issue 18 ("classroom-ready"), run by run.mjs with its helpers; every
// check's name contains "classroom" (HILLSIM_E2E_ONLY=classroom runs only these).

import fs from 'node:fs';
import path from 'node:path';

export async function classroomChecks(t) {
  const { check, assert, openPage, closePage, readResults, expectMatches, cliRun, origin, HOME } = t;
  const part1A = cliRun('assignment-part1', ['k_se=500']).summary;
  const disabled = (p, sel) => p.$eval(sel, (e) => e.disabled);

  await check('classroom: embed.html?preset=assignment-part1&hide=answer,numerics&lock=tau shows Part 1 with τ fixed and no answer', async () => {
    const p = await openPage(`${origin}/embed.html?preset=assignment-part1&hide=answer,numerics&lock=tau`, { width: 900, height: 900 });
    expectMatches(await readResults(p), 'A', part1A);
    assert(await p.$eval('[data-panel=answer]', (e) => e.hidden), 'the answer panel is shown');
    assert((await p.textContent('[data-panel=answer] .hs-section-body')).trim() === '', 'a hidden answer was written into the page');
    assert(!(await p.isVisible('[data-panel=numerics]')), 'numerics shown');
    const tau = '[data-param=tau]';
    assert(await p.isVisible(tau), 'τ not shown');
    assert(await disabled(p, `${tau} input.hs-range`) && await disabled(p, `${tau} input.hs-number`), 'τ can be edited');
    assert((await p.textContent(tau)).includes('Fixed for this exercise'), 'no note on the locked control');
    assert(!(await disabled(p, '.hs-case[data-case=A] input.hs-range')), 'K_SE locked too');
    assert(!(await p.isVisible('.hs-banner')), `banner: ${await p.textContent('.hs-banner')}`);
    await closePage(p);
  });

  await check('classroom: answer=collapsed (default) is a button, answer=shown shows it, answer=hidden writes none; hide= takes every panel; unknown names are reported', async () => {
    const c = await openPage(`${origin}/embed.html?preset=assignment-part2`, { width: 900, height: 900 });
    assert(!(await c.isVisible('.hs-answer')), 'the collapsed answer is visible');
    const button = c.locator('.hs-answer-toggle');
    assert((await button.textContent()).includes('Show an explanation built from these runs'), `button: ${await button.textContent()}`);
    assert((await button.getAttribute('aria-expanded')) === 'false', 'aria-expanded');
    await button.click();
    assert(await c.isVisible('.hs-answer'), 'the button does not show the answer');
    assert((await button.getAttribute('aria-expanded')) === 'true', 'aria-expanded after the click');
    await closePage(c);
    const s = await openPage(`${origin}/embed.html?preset=assignment-part2&answer=shown`, { width: 900, height: 900 });
    assert(await s.isVisible('.hs-answer') && /W/.test(await s.textContent('.hs-answer')), 'answer=shown does not show it');
    await closePage(s);
    const hidden = await openPage(`${origin}/index.html?answer=hidden`);
    assert(!(await hidden.isVisible('[data-panel=answer]')) && (await hidden.textContent('[data-panel=answer] .hs-section-body')).trim() === '', 'answer=hidden');
    const names = await hidden.evaluate(() => import('./www/classroom.js').then((m) => Object.keys(m.PANELS)));
    for (const need of ['answer', 'algorithm', 'sweep', 'numerics', 'results', 'curves', 'joint', 'experiments', 'charts', 'start']) {
      assert(names.includes(need), `no panel ${need}`);
    }
    await closePage(hidden);
    const all = await openPage(`${origin}/index.html?hide=${names.join(',')}`);
    const shown = await all.$$eval('[data-panel]', (els) => els.filter((e) => !e.hidden).map((e) => e.dataset.panel));
    assert(!shown.length, `still shown: ${shown}`);
    const present = await all.$$eval('[data-panel]', (els) => [...new Set(els.map((e) => e.dataset.panel))]);
    for (const n of names) assert(present.includes(n), `panel ${n} is not a data-panel section of the full page`);
    await closePage(all);
    const bad = await openPage(`${origin}/embed.html?hide=anwser&lock=tua&answer=maybe`, { width: 900, height: 900 });
    const banner = await bad.textContent('.hs-banner');
    for (const w of ['"anwser"', '"tua"', 'answer=maybe']) assert(banner.includes(w), `banner lacks ${w}: ${banner}`);
    await closePage(bad);
  });

  await check('classroom: lock=preset,model,system,cases,k_se fixes the choices and the cases; the rest stays editable', async () => {
    const p = await openPage(`${origin}/embed.html?preset=assignment-part2&lock=preset,model,system,cases,k_se`, { width: 900, height: 900 });
    for (const n of [0, 1, 2]) assert(await p.$eval(`.hs-scenario select >> nth=${n}`.split(' >> ')[0], () => true), 'no select');
    const selects = await p.$$eval('.hs-scenario select', (els) => els.map((e) => e.disabled));
    assert(selects.length === 3 && selects.every(Boolean), `selects disabled: ${selects}`);
    assert(await p.$eval('text=Add case', (e) => e.disabled), 'Add case enabled');
    assert(!(await p.$('[aria-label="Remove case B"]')), 'Remove offered');
    const ks = await p.$$eval('.hs-case input.hs-range', (els) => els.map((e) => e.disabled));
    assert(ks.length === 2 && ks.every(Boolean), `K_SE sliders: ${ks}`);
    assert(!(await disabled(p, '[data-param=mass] input.hs-range')), 'mass locked');
    await closePage(p);
  });

  await check('classroom: mount() with lock and hide, and an auto-sized iframe on a host page (postMessage height)', async () => {
    const p = await openPage(`${origin}/tests/e2e/classroom-host.html`, { ready: false, width: 1000, height: 800 });
    await p.waitForFunction(() => window.hillsimMounted && document.querySelectorAll('#mounted td[data-metric]').length > 0, null, { timeout: 15000 });
    await p.evaluate(() => window.hillsimMounted);
    // mount(): k_se and mass locked, results and start hidden, answer shown
    const m = '#mounted';
    const ks = await p.$$eval(`${m} .hs-case input.hs-number`, (els) => els.map((e) => e.disabled));
    assert(ks.length === 2 && ks.every(Boolean), `K_SE boxes disabled: ${ks}`);
    assert(await disabled(p, `${m} [data-param=mass] input.hs-number`), 'mass editable');
    assert(!(await disabled(p, `${m} [data-param=tau] input.hs-number`)), 'τ locked');
    assert(!(await p.isVisible(`${m} [data-panel=results]`)) && !(await p.isVisible(`${m} [data-panel=start]`)), 'hidden panels shown');
    assert(await p.isVisible(`${m} .hs-answer`), 'answer not shown');
    // the API still sets a locked field
    const k = await p.evaluate(async () => { const a = await window.hillsimMounted; const s = a.getScenario(); s.model.k_se = 700; await a.setScenario(0, s); return a.getScenario().model.k_se; });
    assert(k === 700, `setScenario k_se ${k}`);
    // the iframe: fitted to its page's height by the host's few lines
    const frame = p.frameLocator('iframe.hillsim');
    await frame.locator('td[data-metric]').first().waitFor({ timeout: 15000 });
    await p.waitForFunction(() => {
      const f = document.querySelector('iframe.hillsim');
      const d = f.contentDocument?.documentElement;
      return d && Math.abs(f.clientHeight - d.getBoundingClientRect().height) <= 2 && f.clientHeight > 700;
    }, null, { timeout: 10000 });
    const fit = await p.evaluate(() => {
      const f = document.querySelector('iframe.hillsim');
      return { frame: f.clientHeight, content: f.contentDocument.documentElement.scrollHeight, inner: f.contentWindow.innerHeight };
    });
    assert(fit.content <= fit.inner + 2, `the frame scrolls: content ${fit.content} px in ${fit.inner} px`);
    // it follows the content: fold a group and the frame fits again
    const before = fit.frame;
    await frame.locator('[data-panel=activation] summary').click();
    await p.waitForFunction((b) => document.querySelector('iframe.hillsim').clientHeight !== b, before, { timeout: 5000 });
    await p.screenshot({ path: path.join(t.SHOTS, 'classroom-host.png'), fullPage: true });
    await closePage(p);
  });

  await check('classroom: axe-core finds no serious or critical violation on any view (every preset at 1280 px, phone, embed, host page; explanation and a data table open)', async () => {
    const axe = fs.readFileSync(path.join(t.ROOT, 'node_modules', 'axe-core', 'axe.min.js'), 'utf8');
    const presets = cliPresets(t.cli);
    const views = [
      ...presets.map((name) => ({ url: `${HOME}?preset=${name}`, width: 1280 })),
      { url: `${HOME}?preset=assignment-part2`, width: 375 },
      { url: `${HOME}?preset=elbow-flexion`, width: 375 },
      { url: `${origin}/embed.html?preset=assignment-part1`, width: 900 },
      { url: `${origin}/embed.html?preset=assignment-part2&answer=shown&lock=tau,mass`, width: 375 },
      { url: `${origin}/tests/e2e/classroom-host.html`, width: 1000, host: true },
    ];
    const found = [];
    for (const v of views) {
      const p = await openPage(v.url, { width: v.width, height: 800, ready: !v.host });
      if (v.host) await p.waitForFunction(() => window.hillsimMounted && document.querySelectorAll('#mounted td[data-metric]').length > 0, null, { timeout: 15000 });
      else {
        const toggle = p.locator('.hs-answer-toggle');
        if (await toggle.count() && await toggle.isVisible()) await toggle.click();
        const data = p.locator('[data-chart=force] .hs-data > summary');
        if (await data.count()) await data.click();
        await p.waitForTimeout(300);
      }
      const bad = await axeSerious(p, axe);
      if (bad.length) found.push(`${v.url} at ${v.width} px: ${bad.join('; ')}`);
      await closePage(p);
    }
    assert(!found.length, found.join('\n'));
  });
}

/** The preset names `hillsim presets` lists. */
function cliPresets(cli) {
  return cli(['presets']).split('--set keys:')[0].split('\n').slice(1).map((l) => l.trim().split(/\s+/)[0]).filter(Boolean);
}

/** axe-core's violations of `impact` serious or critical on the page (axe injected, as a test tool, past the CSP). */
export async function axeSerious(page, axeSource) {
  await page.evaluate(axeSource);
  const res = await page.evaluate(() => window.axe.run(document, { resultTypes: ['violations'] }));
  return res.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical')
    .map((v) => `${v.impact} ${v.id} (${v.nodes.length}): ${v.nodes.slice(0, 2).map((n) => n.target.join(' ')).join(' | ')}`);
}
