// The browser checks of issue 18 ("classroom-ready"), run by run.mjs with its helpers; every
// check's name contains "classroom" (HILLSIM_E2E_ONLY=classroom runs only these).

import fs from 'node:fs';
import path from 'node:path';

export async function classroomChecks(t) {
  const { check, assert, openPage, closePage, readResults, expectMatches, cliRun, origin, HOME, updateCount, waitUpdate } = t;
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
    assert(await p.$$eval('[data-panel=start] button', (bs) => bs.length > 0 && bs.every((b) => b.disabled)), 'the Start strip still loads presets');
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
    // it follows the content: a third case makes the page taller, and the frame follows
    const before = fit.frame;
    await frame.locator('text=Add case').click();
    await p.waitForFunction((b) => document.querySelector('iframe.hillsim').clientHeight !== b, before, { timeout: 5000 });
    await p.screenshot({ path: path.join(t.SHOTS, 'classroom-host.png'), fullPage: true });
    await closePage(p);
  });

  await check('classroom: first view at 1280×800: the Start strip (Part 1 → Part 2 → the question), Part 1 first, a chart and the stiffness sliders in view without scrolling, exports in view', async () => {
    const p = await openPage(HOME, { width: 1280, height: 800 });
    expectMatches(await readResults(p), 'A', part1A);
    const steps = await p.$$eval('[data-panel=start] li', (els) => els.map((e) => e.textContent));
    assert(steps.length === 3 && /Part 1/.test(steps[0]) && /Part 2/.test(steps[1]) && /question/.test(steps[2]), `steps: ${steps}`);
    const inView = (sel) => p.$eval(sel, (e) => { const r = e.getBoundingClientRect(); return r.top >= 0 && r.left >= 0 && r.bottom <= innerHeight && r.right <= innerWidth && r.width > 0; });
    assert(await inView('[data-panel=charts] .hs-card:not([hidden]) canvas'), 'no chart in view');
    assert(await inView('.hs-case[data-case=A] input.hs-range') && await inView('.hs-case[data-case=B] input.hs-range'), 'the stiffness sliders are not in view');
    assert(await inView('text=Download all figures') && await inView('text=Copy link'), 'exports not in view');
    assert((await p.$eval('.hs-scenario select', (e) => e.value)) === 'assignment-part1', 'preset is not Part 1');
    // Part 2 from the strip; an edit makes the preset "Custom"
    const n = await updateCount(p);
    await p.click('[data-panel=start] button[data-preset=assignment-part2]');
    await waitUpdate(p, n);
    assert((await p.$eval('.hs-scenario select', (e) => e.value)) === 'assignment-part2', 'Part 2 not loaded');
    assert((await p.getAttribute('[data-preset=assignment-part2]', 'aria-current')) === 'true', 'Part 2 not marked current');
    const n2 = await updateCount(p);
    await p.fill('[data-param=tau] input.hs-number', '0.03');
    await p.press('[data-param=tau] input.hs-number', 'Enter');
    await waitUpdate(p, n2);
    const preset = await p.$eval('.hs-scenario select', (e) => e.options[e.selectedIndex].textContent);
    assert(/Custom/.test(preset), `preset after an edit: ${preset}`);
    await p.screenshot({ path: path.join(t.SHOTS, 'classroom-first-view-1280.png') });
    await closePage(p);
  });

  await check('classroom: at 375×812 a moved stiffness slider has a chart in view (above the controls), touch targets ≥ 24 px, no sideways scrolling', async () => {
    const p = await openPage(HOME, { width: 375, height: 812 });
    const slider = p.locator('.hs-case[data-case=B] input.hs-range');
    const before = await p.$eval('[data-chart=force] canvas', (c) => c.toDataURL());
    const n = await updateCount(p);
    await slider.focus();
    for (let i = 0; i < 5; i += 1) await slider.press('ArrowLeft');
    await waitUpdate(p, n);
    const geo = await p.evaluate(() => {
      const side = document.querySelector('.hs-side').getBoundingClientRect();
      const s = document.querySelector('.hs-case[data-case=B] input.hs-range').getBoundingClientRect();
      const charts = [...document.querySelectorAll('[data-panel=charts] canvas')].map((c) => c.getBoundingClientRect())
        .filter((r) => r.top >= 0 && r.bottom <= Math.min(innerHeight, side.top) + 1 && r.left >= 0 && r.right <= innerWidth + 1 && r.width > 0);
      return { slider: [s.top, s.bottom], sideTop: side.top, charts: charts.length, width: document.documentElement.scrollWidth };
    });
    assert(geo.slider[0] >= 0 && geo.slider[1] <= 812, `slider off screen: ${geo.slider}`);
    assert(geo.charts >= 1, `no chart fully in view above the controls (top ${geo.sideTop})`);
    assert(geo.width <= 375, `page scrolls sideways: ${geo.width} px`);
    assert((await p.$eval('[data-chart=force] canvas', (c) => c.toDataURL())) !== before, 'the force chart did not change');
    // scrolled down the page the controls stay on screen, and a chart with them
    await p.mouse.wheel(0, 1200);
    await p.waitForTimeout(200);
    const later = await p.evaluate(() => document.querySelector('.hs-side').getBoundingClientRect().top);
    assert(later < 812 && later > 300, `controls sheet at ${later}`);
    const small = await p.$$eval('button, select, input, summary, a[href], .u-legend .u-series', (els) => els.filter((e) => {
      const r = e.getBoundingClientRect();
      if (!r.width || getComputedStyle(e).visibility === 'hidden' || e.closest('[hidden]')) return false;
      return r.height < 23.5 || (r.width < 23.5 && e.type !== 'checkbox');
    }).map((e) => `${e.tagName}.${e.className} ${Math.round(e.getBoundingClientRect().width)}×${Math.round(e.getBoundingClientRect().height)}`));
    assert(!small.length, `targets under 24 px: ${small.slice(0, 8).join(', ')}`);
    await p.screenshot({ path: path.join(t.SHOTS, 'classroom-phone-375.png') });
    await closePage(p);
  });

  await check('classroom: no unstable case from Add case (C, D) or the stiffness slider\'s extremes; log slider steps of ~1.5 %', async () => {
    const p = await openPage(`${HOME}?preset=assignment-part2`);
    for (const letter of ['C', 'D']) {
      const n = await updateCount(p);
      await p.click('text=Add case');
      await waitUpdate(p, n);
      const r = await readResults(p);
      assert(r[`${letter}:stop_reason`].value !== 'unstable' && r[`${letter}:integrator`].value === 'euler', `${letter}: ${r[`${letter}:stop_reason`].value} with ${r[`${letter}:integrator`].value}`);
      const k = await p.$eval(`.hs-case[data-case=${letter}] input.hs-number`, (e) => e.value);
      expectMatches(r, letter, cliRun('assignment-part2', [`k_se=${k}`]).summary);
    }
    const range = '.hs-case[data-case=A] input.hs-range';
    for (const key of ['Home', 'End']) {
      const n = await updateCount(p);
      await p.focus(range);
      await p.press(range, key);
      await waitUpdate(p, n);
      const r = await readResults(p);
      assert(r['A:stop_reason'].value !== 'unstable', `A at the slider's ${key}: unstable`);
      assert(!(await p.$$eval('.hs-warnings li', (ls) => ls.some((l) => /unstable/.test(l.textContent)))), 'an unstable warning is shown');
    }
    // one arrow step from 500 N/m
    const n = await updateCount(p);
    await p.fill('.hs-case[data-case=A] input.hs-number', '500');
    await p.press('.hs-case[data-case=A] input.hs-number', 'Enter');
    await waitUpdate(p, n);
    const n2 = await updateCount(p);
    await p.focus(range);
    await p.press(range, 'ArrowRight');
    await waitUpdate(p, n2);
    const k = Number(await p.$eval('.hs-case[data-case=A] input.hs-number', (e) => e.value));
    assert(k / 500 > 1.01 && k / 500 < 1.02, `one step from 500 N/m gives ${k}`);
    await closePage(p);
  });

  await check('classroom: exported figures: PNG ≥ 1600 px wide with legends by what differs; Download all figures is one ZIP; the CSV reads back with its parameter columns', async () => {
    const p = await openPage(`${HOME}?preset=assignment-part2`);
    const file = await t.download(p, () => p.click('[data-chart=power] .hs-card-head .hs-btn'));
    const png = fs.readFileSync(file);
    const w = png.readUInt32BE(16);
    const hgt = png.readUInt32BE(20);
    assert(png.subarray(1, 4).toString() === 'PNG' && w >= 1600 && hgt >= 600, `PNG ${w}×${hgt}`);
    fs.copyFileSync(file, path.join(t.SHOTS, 'classroom-export-power.png'));
    // or a chosen width
    await p.selectOption('.hs-figure-width', '2400');
    const wide = fs.readFileSync(await t.download(p, () => p.click('[data-chart=force] .hs-card-head .hs-btn')));
    assert(wide.readUInt32BE(16) === 2400, `chosen width: ${wide.readUInt32BE(16)} px`);
    await p.selectOption('.hs-figure-width', '1600');
    const legend = await p.$$eval('[data-chart=power] .u-legend .u-label', (ls) => ls.map((l) => l.textContent));
    assert(legend.some((l) => l.startsWith('A: K_SE = 500 N/m')) && legend.some((l) => l.startsWith('B: K_SE = 10000 N/m')), `legend: ${legend}`);
    // a hidden series leaves the title
    const title0 = await p.textContent('[data-chart=power] .hs-card-title');
    for (const label of legend.filter((l) => l.endsWith('· mass'))) await p.click(`[data-chart=power] .u-legend .u-series:has-text("${label}")`);
    const title1 = await p.textContent('[data-chart=power] .hs-card-title');
    assert(/mass/.test(title0) && !/mass/.test(title1), `titles: "${title0}" → "${title1}"`);
    // the ZIP: every figure and the CSV
    const zip = fs.readFileSync(await t.download(p, () => p.click('text=Download all figures')));
    const names = [];
    for (let i = 0; i + 4 < zip.length; i += 1) {
      if (zip.readUInt32LE(i) === 0x02014b50) names.push(zip.subarray(i + 46, i + 46 + zip.readUInt16LE(i + 28)).toString());
    }
    assert(names.includes('hillsim-power.png') && names.includes('hillsim-force.png') && names.includes('hillsim-sweep.png') && names.includes('hillsim-cases.csv'), `zip: ${names}`);
    // the CSV: one header line, then numbers; per case its parameters and quantities
    const csv = fs.readFileSync(await t.download(p, () => p.click('text=CSV (all cases)')), 'utf8');
    const lines = csv.trimEnd().split('\r\n');
    const header = lines[0].split(',');
    assert(header.every((hd) => /^[A-Za-z][A-Za-z0-9_]*$/.test(hd)), `header names are not identifiers: ${header.filter((hd) => !/^[A-Za-z][A-Za-z0-9_]*$/.test(hd))}`);
    for (const c of ['time', 'A_k_se', 'A_tau', 'A_mass', 'A_model', 'B_k_se', 'A_muscle_force', 'B_norm_muscle_power']) assert(header.includes(c), `no column ${c}`);
    const row = lines[1].split(',');
    const at = (c) => row[header.indexOf(c)];
    assert(Number(at('A_k_se')) === 500 && Number(at('B_k_se')) === 10000 && Number(at('A_tau')) === 0.02 && Number(at('A_mass')) === 5 && at('A_model') === 'course', `parameters: ${['A_k_se', 'B_k_se', 'A_tau', 'A_mass', 'A_model'].map(at)}`);
    assert(lines.every((l) => l.split(',').length === header.length), 'rows of unequal length');
    assert(!lines.some((l) => l.startsWith('#')), 'comment lines');
    await closePage(p);
  });

  await check('classroom: the explanation says what the runs show: amplification by the tendon, the muscle\'s own lower peak, the sweep\'s optimum, the price; Part 1 names the integrator\'s error', async () => {
    const p = await openPage(`${HOME}?preset=assignment-part2`);
    await p.waitForSelector('[data-chart=sweep][data-done=true]', { timeout: 20000 });
    await p.click('.hs-answer-toggle');
    await p.waitForFunction(() => /optimum/.test(document.querySelector('.hs-answer').textContent), null, { timeout: 5000 });
    const text = await p.textContent('.hs-answer');
    const A = cliRun('assignment-part2', ['k_se=500']).summary;
    const B = cliRun('assignment-part2', ['k_se=10000']).summary;
    assert(text.includes(`own peak power is lower with the compliant tendon: ${A.peak_muscle_power.toPrecision(4)} W against ${B.peak_muscle_power.toPrecision(4)} W`), `no lower own peak: ${text}`);
    assert(/stores up to .* returns that energy/.test(text), 'no storage and return');
    assert(/optimum stiffness.*K_SE ≈ [\d.]+ N\/m/.test(text), 'no optimum quoted');
    assert(/slower force rise/.test(text), 'no price');
    assert(!/more series elasticity means more/.test(text), 'the old overstatement');
    await closePage(p);
    const q = await openPage(`${HOME}?answer=shown`);
    const iso = await q.textContent('.hs-answer');
    assert(/integrator's error: forward Euler with Δt = 0.001 s/.test(iso), `Part 1 energy: ${iso}`);
    await closePage(q);
  });

  await check('classroom: pins carry their settings in their labels and are cleared (said) when the model changes', async () => {
    const p = await openPage(`${HOME}?preset=assignment-part2`);
    await p.click('text=Pin');
    const n = await updateCount(p);
    await p.fill('[data-param=tau] input.hs-number', '0.05');
    await p.press('[data-param=tau] input.hs-number', 'Enter');
    await waitUpdate(p, n);
    const legend = await p.$$eval('[data-chart=velocity] .u-legend .u-label', (ls) => ls.map((l) => l.textContent));
    assert(legend.includes('A pinned: K_SE = 500 N/m, τ = 0.02 s') && legend.includes('A: K_SE = 500 N/m, τ = 0.05 s'), `legend: ${legend}`);
    const n2 = await updateCount(p);
    await p.selectOption('.hs-scenario select >> nth=1', 'millard');
    await waitUpdate(p, n2);
    const after = await p.$$eval('[data-chart=velocity] .u-legend .u-label', (ls) => ls.map((l) => l.textContent));
    assert(!after.some((l) => /pinned/.test(l)), `pins stay: ${after}`);
    assert(/pinned runs were cleared/.test(await p.textContent('[data-panel=compare]')), 'not said');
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
