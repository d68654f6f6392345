/// <reference types="node" />
/**
 * Benchmarks the light table on a big project: 1,000 frames of 50 strokes (about 1.5 million
 * pen samples). Measures loading, flipping (render time per frame), drawing while the project
 * is open, and autosave. Run: `npm run bench -w @flipbook3d/app` (needs /usr/bin/chromium).
 */
import { openApp, line, penStroke, startApp } from '../test/browser.ts';
import { placement, toClient } from '../test/sheet.ts';

const FRAMES = 1000;
const STROKES = 50;
const POINTS = 30;

const h = await startApp();
try {
  await openApp(h);
  // Page code goes in as source text: tsx's name-keeping helpers (__name) do not exist there.
  const load = (await h.page.evaluate(`(async ({ FRAMES, STROKES, POINTS }) => {
      const app = window.__flipbook3d.app;
      const core = await import('/@id/@flipbook3d/core');
      const base = app.store.document;
      let seed = 1;
      const rnd = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
      const frames = Array.from({ length: FRAMES }, (_, f) => ({
        id: 'f' + f,
        hold: 1,
        layers: {
          rough: { strokes: [] },
          clean: {
            strokes: Array.from({ length: STROKES }, (_, s) => {
              const x0 = 200 + rnd() * 1500;
              const y0 = 100 + rnd() * 850;
              const a = rnd() * Math.PI * 2;
              return {
                id: 's' + s,
                color: '#1d1d24',
                size: 5,
                points: Array.from({ length: POINTS }, (_, i) => [
                  Math.round((x0 + Math.cos(a) * i * 4 + Math.sin(i / 3) * 3) * 100) / 100,
                  Math.round((y0 + Math.sin(a) * i * 4) * 100) / 100,
                  Math.round((0.3 + 0.4 * Math.sin((i / POINTS) * Math.PI)) * 1000) / 1000,
                  i * 8,
                ]),
              };
            }),
          },
        },
      }));
      const text = core.serializeDocument({ ...base, frames });
      const t0 = performance.now();
      const parsed = core.parseDocument(text);
      const parseMs = performance.now() - t0;
      if (!parsed.ok) throw new Error(parsed.error.message);
      const t1 = performance.now();
      app.store.replace(parsed.document, 'bench');
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      const firstFrameMs = performance.now() - t1;
      const t2 = performance.now();
      await app.autosave.flush();
      const firstSaveMs = performance.now() - t2;
      return { megabytes: text.length / 1e6, parseMs, firstFrameMs, firstSaveMs };
    })(${JSON.stringify({ FRAMES, STROKES, POINTS })})`)) as { megabytes: number; parseMs: number; firstFrameMs: number; firstSaveMs: number };
  console.log(`file ${load.megabytes.toFixed(1)} MB; parse+validate ${load.parseMs.toFixed(0)} ms; open to first frame ${load.firstFrameMs.toFixed(0)} ms; first autosave (all frames) ${load.firstSaveMs.toFixed(0)} ms`);

  const flip = (await h.page.evaluate(`(async () => {
    const app = window.__flipbook3d.app;
    app.session.set({ onion: { ...app.session.state.onion, enabled: true, before: 2, after: 2 } });
    const idle = [];
    for (let i = 0; i < 20; i++) {
      const t = performance.now();
      await new Promise((r) => requestAnimationFrame(r));
      idle.push(performance.now() - t);
    }
    const times = [];
    const walls = [];
    const syncs = [];
    // Flipping forward through 100 frames never shown before (outlines and thumbnails computed
    // on the spot), then through the same 100 again (all cached), as playback would.
    for (let i = 0; i < 200; i++) {
      const t = performance.now();
      app.session.set({ frame: 500 + (i % 100) });
      syncs.push(performance.now() - t);
      await new Promise((r) => requestAnimationFrame(r));
      walls.push(performance.now() - t);
      times.push(app.sheet.lastRenderMs);
    }
    const med = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length / 2)];
    const p95 = (a) => a.slice().sort((x, y) => x - y)[Math.floor(a.length * 0.95)];
    return {
      cold: { render: med(times.slice(0, 100)), renderP95: p95(times.slice(0, 100)), wall: med(walls.slice(0, 100)), sync: med(syncs.slice(0, 100)) },
      warm: { render: med(times.slice(100)), renderP95: p95(times.slice(100)), wall: med(walls.slice(100)), wallP95: p95(walls.slice(100)), sync: med(syncs.slice(100)) },
      drawn: app.sheet.lastDrawn,
      idle: med(idle),
    };
  })()`)) as {
    cold: { render: number; renderP95: number; wall: number; sync: number };
    warm: { render: number; renderP95: number; wall: number; wallP95: number; sync: number };
    drawn: number;
    idle: number;
  };
  const f = (v: number) => v.toFixed(1);
  console.log(`each flip draws ${flip.drawn} strokes (50 + 4 onion neighbours); an idle animation frame takes ${f(flip.idle)} ms on this machine`);
  console.log(`flip to an unseen frame: UI ${f(flip.cold.sync)} ms + canvas commands ${f(flip.cold.render)} ms (p95 ${f(flip.cold.renderP95)}); request to next frame on screen, median ${f(flip.cold.wall)} ms`);
  console.log(`flip to a seen frame:    UI ${f(flip.warm.sync)} ms + canvas commands ${f(flip.warm.render)} ms (p95 ${f(flip.warm.renderP95)}); request to next frame on screen, median ${f(flip.warm.wall)} ms, p95 ${f(flip.warm.wallP95)} ms`);

  const pl = await placement(h.page);
  const a = toClient(pl, 300, 500);
  const b = toClient(pl, 1500, 600);
  const t = Date.now();
  await penStroke(h.cdp, line(a.x, a.y, b.x, b.y, 60, (u) => 0.2 + 0.6 * u));
  const drawMs = Date.now() - t;
  const save = (await h.page.evaluate(`(async () => {
    const app = window.__flipbook3d.app;
    const t0 = performance.now();
    await app.autosave.flush();
    return { ms: performance.now() - t0, writes: app.autosave.lastWrites };
  })()`)) as { ms: number; writes: number };
  console.log(`a 61-sample pen stroke through CDP took ${drawMs} ms end to end; the autosave after it wrote ${save.writes} frame record(s) in ${save.ms.toFixed(1)} ms`);
} finally {
  await h.close();
}
