/// <reference types="node" />
/**
 * Benchmarks posing: a scripted drag of a node in pose mode with real pointer input (CDP
 * `Input.dispatchMouseEvent`, each move sent once the one before it is drawn), measuring in the page the time from
 * each pointer event (its `timeStamp`) to the end of the animation frame that drew its pose — the
 * greedy conversion plus the global refine, the rubber bands on the light table and the 3D view
 * — for the demo's 19-point biped and a 25-point one (the biped with hands, thumbs, heels and a
 * head top). Run: `npm run bench:pose -w @flipbook3d/app` (needs /usr/bin/chromium).
 */
import { openApp, settle, startApp } from '../test/browser.ts';

const MOVES = 150;
/** How often the closed loop looks whether the last move has been drawn. */
const FRAME_MS = 4;

const h = await startApp();
try {
  await openApp(h);
  const cases: [string, string, number][] = [
    ['19-point biped (demo), table + 3D view', 'sheet+3d', 19],
    ['19-point biped (demo), light table only', 'sheet', 19],
    ['25-point biped, table + 3D view', 'sheet+3d', 25],
    ['25-point biped, light table only', 'sheet', 25],
  ];
  for (const [label, layout, points] of cases) {
    // Page code goes in as source text: tsx's name-keeping helpers (__name) do not exist there.
    const start = (await h.page.evaluate(`(async ({ layout, points }) => {
      const app = window.__flipbook3d.app;
      const core = await import('/@id/@flipbook3d/core');
      if (!window.__benchDemo) window.__benchDemo = app.store.document;
      let doc = window.__benchDemo;
      if (points === 25) {
        const base = core.bipedTemplate();
        const at = (n) => base.joints.findIndex((j) => j.name === n);
        const extra = [['leftHand', 'leftWrist', [0.01, -0.08, 0.01]], ['rightHand', 'rightWrist', [-0.01, -0.08, 0.01]], ['leftThumb', 'leftWrist', [0.03, -0.04, 0.04]],
          ['rightThumb', 'rightWrist', [-0.03, -0.04, 0.04]], ['leftHeel', 'leftAnkle', [0, -0.06, -0.05]], ['rightHeel', 'rightAnkle', [0, -0.06, -0.05]]];
        const joints = base.joints.slice();
        const segments = base.segments.slice();
        for (const [name, parent, off] of extra) {
          const p = joints[at(parent)].rest;
          joints.push({ name, rest: [p[0] + off[0], p[1] + off[1], p[2] + off[2]] });
          segments.push({ a: at(parent), b: joints.length - 1, length: Math.hypot(...off) });
        }
        doc = { ...doc, scene: { ...doc.scene, skeleton: core.skeletonToDocument({ joints, segments }), poses: {} } };
      }
      app.store.replace(doc, 'bench');
      app.session.set({ frame: 0 });
      app.pose.setEnabled(true);
      app.build.skel.set({ layout });
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      const d = app.pose.display();
      const j = d.pose.positions.length > 0 ? app.store.document.scene.skeleton.points.findIndex((p) => p.name === 'leftElbow') : 0;
      const t = d.pose.targets[j];
      const el = app.sheet.element;
      app.session.set({ view: { zoom: 1, panX: el.clientWidth / 2 - t[0], panY: el.clientHeight / 2 - t[1] } });
      await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
      const r = el.getBoundingClientRect();
      app.pose.latencies.length = 0;
      app.pose.solveTimes.length = 0;
      app.pose.inputDelays.length = 0;
      app.pose.handlerLatencies.length = 0;
      return { x: r.left + el.clientWidth / 2, y: r.top + el.clientHeight / 2, points: d.pose.positions.length };
    })(${JSON.stringify({ layout, points })})`)) as { x: number; y: number; points: number };
    await settle(h.page);
    const send = (type: string, x: number, y: number, buttons: number) =>
      h.cdp.send('Input.dispatchMouseEvent', { type: type as 'mouseMoved', x, y, button: 'left', buttons, clickCount: 1 });
    await send('mouseMoved', start.x, start.y, 0);
    await send('mousePressed', start.x, start.y, 1);
    for (let i = 1; i <= MOVES; i++) {
      // Round and round the elbow's start, 40 px out: the arm bends and turns through every depth.
      const a = (i / MOVES) * Math.PI * 4;
      const r = 40 * Math.min(1, i / 20);
      await send('mouseMoved', start.x + r * Math.cos(a), start.y + r * Math.sin(a), 1);
      // Closed loop, like a hand that sees each pose before moving on: the next move goes once
      // this one is drawn, so a slow frame cannot pile later events up behind it.
      await h.page.waitForFunction(`window.__flipbook3d.app.pose.latencies.length >= ${i}`, null, { polling: FRAME_MS });
    }
    await send('mouseReleased', start.x, start.y, 0);
    await settle(h.page);
    const m = (await h.page.evaluate(`(() => {
      const app = window.__flipbook3d.app;
      const q = (a, f) => a.slice().sort((x, y) => x - y)[Math.min(a.length - 1, Math.floor(a.length * f))];
      const l = app.pose.latencies;
      const s = app.pose.solveTimes;
      const i = app.pose.inputDelays;
      const a = app.pose.handlerLatencies;
      return { n: l.length, median: q(l, 0.5), p95: q(l, 0.95), solveMedian: q(s, 0.5), solveP95: q(s, 0.95), moves: s.length, inputMedian: q(i, 0.5), inputP95: q(i, 0.95), appMedian: q(a, 0.5), appP95: q(a, 0.95), appMax: q(a, 1) };
    })()`)) as { n: number; median: number; p95: number; solveMedian: number; solveP95: number; moves: number; inputMedian: number; inputP95: number; appMedian: number; appP95: number; appMax: number };
    const f = (v: number) => v.toFixed(2);
    console.log(
      `${label} (${start.points} points), ${m.moves} moves / ${m.n} drawn frames:\n` +
        `  pointer handler to drawn frame (solve + rubber bands + 3D): median ${f(m.appMedian)} ms, p95 ${f(m.appP95)} ms, max ${f(m.appMax)} ms ${m.appP95 < 16 ? '(under 16 ms)' : '(OVER 16 ms)'}\n` +
        `  of which the solve (greedy + refine): median ${f(m.solveMedian)} ms, p95 ${f(m.solveP95)} ms\n` +
        `  event timeStamp to drawn frame: median ${f(m.median)} ms, p95 ${f(m.p95)} ms — of which the browser's input pipeline before any page code runs: median ${f(m.inputMedian)} ms, p95 ${f(m.inputP95)} ms`,
    );
  }
} finally {
  await h.close();
}
