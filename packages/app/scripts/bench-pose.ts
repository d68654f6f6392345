/// <reference types="node" />
/**
 * Benchmarks posing: a scripted drag of a node in pose mode with real pointer input (CDP
 * `Input.dispatchMouseEvent`), for a 25-point biped (the demo's 19 points plus hands, thumbs and
 * heels) and the demo's own 19, each with and without the 3D view beside the light table. Every
 * move is timed three ways, on one clock (both sides' `performance.timeOrigin + now()`, the
 * system clock's):
 *
 * - input dispatch, outside the page: from the script sending the move to the app's pointer
 *   handler starting — CDP to the browser process (up to the event's `timeStamp`), then the
 *   renderer's input queue, which hands moves to the page at the start of its next frame;
 * - handler to drawn frame, in the page: the solve (greedy + refine), the rubber bands and the
 *   3D view, up to the frame being committed (after the browser's rendering update);
 * - total: send to committed frame.
 *
 * Moves go three ways: closed loop (the next move once this one's frame is committed, like a hand
 * that sees each pose before moving on; nothing queues), open loop at 60 Hz, not waiting (a
 * mouse; moves arriving within one frame are coalesced and the frame counts for the last), and
 * spaced: closed loop with 100 ms between a commit and the next move, so each move finds the page
 * idle and Chromium starts its frame at once instead of at the next frame tick — the latency of
 * the page's own pipeline, without the wait for the frame clock that every drag at display rate
 * has. Each runs first with the software compositor (`--disable-gpu-compositing`; WebGL stays on
 * SwiftShader) — the headline figures: by default headless Chromium composites on SwiftShader
 * too, and each swap then takes 140–300 ms even for a blank page, which is this GPU-less
 * machine, not the app (a real browser composites on its GPU) — then under the default switches,
 * still reported, and with the software compositor and frame pacing off (`--disable-gpu-vsync
 * --disable-frame-rate-limit`). The closed
 * loop also runs under a trace, for Chromium's own EventLatency: each event from reaching the
 * browser to its frame being presented, by pipeline stage. A control page in the same browser —
 * one 2D canvas that draws a dot per move, no app — shows what the browser alone costs.
 *
 * Run: `npm run bench:pose -w @flipbook3d/app` (needs /usr/bin/chromium). The machine's load
 * average is printed with each run: other jobs on the same cores stretch every figure.
 * `npm run bench:pose -w @flipbook3d/app -- --profile` instead says where a move's time goes: the
 * 25-point cases (closed loop and 100 ms apart, software compositor) under a devtools.timeline
 * trace, with the page's pieces (solve, sheet, bands, panel, 3D views) timed in place — each
 * thread's self time by event, per drawn move.
 */
import { loadavg } from 'node:os';
import { openApp, settle, startApp, type AppHarness } from '../test/browser.ts';

const MOVES = 80;
const OPEN_LOOP_MS = 1000 / 60;
const SPACED_MS = 100;

/** How moves are paced (see the header). */
type Pace = 'closed' | 'open' | 'spaced';
const PACE_LABEL: Record<Pace, string> = { closed: 'closed loop', open: 'open loop at 60 Hz', spaced: `closed loop, ${SPACED_MS} ms apart` };

const VARIANTS: [string, string[]][] = [
  ['--disable-gpu-compositing (software compositor; WebGL still on SwiftShader)', ['--disable-gpu-compositing']],
  ['default switches (compositing on SwiftShader)', []],
  ['--disable-gpu-compositing --disable-gpu-vsync --disable-frame-rate-limit', ['--disable-gpu-compositing', '--disable-gpu-vsync', '--disable-frame-rate-limit']],
];
const CASES: [string, string, number][] = [
  ['25-point biped, table + 3D view', 'sheet+3d', 25],
  ['25-point biped, light table only', 'sheet', 25],
  ['19-point biped (demo), table + 3D view', 'sheet+3d', 19],
];

/** One drawn move: page times, as the app's MoveTiming. */
interface Drawn {
  event: number;
  handler: number;
  solved: number;
  drawn: number;
  committed: number;
}

const now = () => performance.timeOrigin + performance.now();
const quantile = (a: number[], f: number) => a.slice().sort((x, y) => x - y)[Math.min(a.length - 1, Math.floor(a.length * f))];
const stat = (a: number[]) => `median ${quantile(a, 0.5).toFixed(1)} ms, p95 ${quantile(a, 0.95).toFixed(1)} ms`;

/** Puts the case's skeleton in pose mode with the left elbow's node in the sheet's centre; returns where that is on the page. */

async function setUp(h: AppHarness, layout: string, points: number): Promise<{ x: number; y: number; points: number; origin: number }> {
  // Page code goes in as source text: tsx's name-keeping helpers (__name) do not exist there.
  return (await h.page.evaluate(`(async ({ layout, points }) => {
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
    const j = app.store.document.scene.skeleton.points.findIndex((p) => p.name === 'leftElbow');
    const t = d.pose.targets[j];
    const el = app.sheet.element;
    app.session.set({ view: { zoom: 1, panX: el.clientWidth / 2 - t[0], panY: el.clientHeight / 2 - t[1] } });
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
    const r = el.getBoundingClientRect();
    app.pose.moveTimes.length = 0;
    app.pose.onMoveCommitted = () => window.__benchMoveCommitted('');
    return { x: r.left + el.clientWidth / 2, y: r.top + el.clientHeight / 2, points: d.pose.positions.length, origin: performance.timeOrigin };
  })(${JSON.stringify({ layout, points })})`)) as { x: number; y: number; points: number; origin: number };
}

/**
 * The control: a blank page with one sheet-sized 2D canvas that draws a dot at each move, timed
 * as the app times its moves (the same MoveTiming fields and commit message).
 */
async function setUpControl(h: AppHarness): Promise<{ x: number; y: number; origin: number; idle: number }> {
  await h.page.goto('about:blank');
  // The binding added at start-up does not reach this page (without this, every move waited out the 1 s time-out).
  await h.cdp.send('Runtime.addBinding', { name: '__benchMoveCommitted' });
  return (await h.page.evaluate(`(async () => {
    document.body.style.margin = '0';
    const c = document.createElement('canvas');
    c.width = 1280; c.height = 700;
    document.body.append(c);
    const ctx = c.getContext('2d');
    const moveTimes = [];
    window.__flipbook3d = { app: { pose: { moveTimes } } };
    const channel = new MessageChannel();
    channel.port1.onmessage = (e) => { moveTimes[e.data].committed = performance.now(); window.__benchMoveCommitted(''); };
    let pending = null;
    let raf = 0;
    c.addEventListener('pointermove', (e) => {
      if (!e.buttons) return;
      const t = performance.now();
      pending = { event: e.timeStamp, handler: t, solved: t, x: e.offsetX, y: e.offsetY };
      if (!raf) raf = requestAnimationFrame(() => {
        raf = 0;
        ctx.clearRect(0, 0, c.width, c.height);
        ctx.beginPath(); ctx.arc(pending.x, pending.y, 6, 0, 7); ctx.fill();
        moveTimes.push({ event: pending.event, handler: pending.handler, solved: pending.solved, drawn: performance.now(), committed: NaN });
        channel.port2.postMessage(moveTimes.length - 1);
      });
    });
    // The browser's own frame interval with nothing to draw but a frame callback.
    const intervals = [];
    await new Promise((done) => { let last = 0; const tick = (t) => { if (last) intervals.push(t - last); last = t; if (intervals.length < 60) requestAnimationFrame(tick); else done(); }; requestAnimationFrame(tick); });
    intervals.sort((a, b) => a - b);
    return { x: 640, y: 350, origin: performance.timeOrigin, idle: intervals[30] };
  })()`)) as { x: number; y: number; origin: number; idle: number };
}

/** Drags round and round the elbow's start, 40 px out (the arm bends and turns through every depth); returns the send times. */
async function drag(h: AppHarness, start: { x: number; y: number }, pace: Pace, committed: () => Promise<void>): Promise<number[]> {
  const closed = pace !== 'open';
  const send = (type: string, x: number, y: number, buttons: number) =>
    h.cdp.send('Input.dispatchMouseEvent', { type: type as 'mouseMoved', x, y, button: 'left', buttons, clickCount: 1 });
  await send('mouseMoved', start.x, start.y, 0);
  await send('mousePressed', start.x, start.y, 1);
  await settle(h.page);
  const sent: number[] = [];
  const pending: Promise<unknown>[] = [];
  const t0 = now();
  for (let i = 1; i <= MOVES; i++) {
    const a = (i / MOVES) * Math.PI * 4;
    const r = 40 * Math.min(1, i / 20);
    if (!closed) await new Promise((res) => setTimeout(res, Math.max(0, t0 + i * OPEN_LOOP_MS - now())));
    const drawn = closed ? committed() : null;
    sent.push(now());
    // Not awaited: the CDP reply comes only after the renderer has handled the event, which
    // would add a round trip to every move and hold the open loop back.
    pending.push(send('mouseMoved', start.x + r * Math.cos(a), start.y + r * Math.sin(a), 1));
    if (drawn) await drawn;
    if (pace === 'spaced') await new Promise((res) => setTimeout(res, SPACED_MS));
  }
  await Promise.all(pending);
  await settle(h.page);
  await send('mouseReleased', start.x, start.y, 0);
  await settle(h.page);
  return sent;
}

/** Times one drag and prints its figures. */
async function report(h: AppHarness, label: string, start: { x: number; y: number; origin: number }, pace: Pace, committed: () => Promise<void>): Promise<void> {
  const closed = pace === 'closed';
  const load = loadavg()[0];
  await settle(h.page);
  // The closed loop runs under a trace of the 'input' category alone, for Chromium's own EventLatency.
  const trace: Record<string, unknown>[] = [];
  const collect = (e: { value: Record<string, unknown>[] }) => trace.push(...e.value);
  if (closed) {
    h.cdp.on('Tracing.dataCollected', collect);
    await h.cdp.send('Tracing.start', { traceConfig: { includedCategories: ['input'] }, transferMode: 'ReportEvents' });
  }
  const sent = await drag(h, start, pace, committed);
  if (closed) {
    const complete = new Promise((r) => h.cdp.once('Tracing.tracingComplete', r));
    await h.cdp.send('Tracing.end');
    await complete;
    h.cdp.off('Tracing.dataCollected', collect);
  }
  const drawn = (await h.page.evaluate('window.__flipbook3d.app.pose.moveTimes')) as Drawn[];
  // Each drawn frame belongs to the last move sent before its event was stamped.
  const rows = drawn.flatMap((d) => {
    const stamped = start.origin + d.event;
    let k = -1;
    while (k + 1 < sent.length && sent[k + 1] <= stamped) k++;
    return k < 0 || !Number.isFinite(d.committed) ? [] : [{ d, send: sent[k] }];
  });
  const epoch = (t: number) => start.origin + t;
  const of = (f: (r: (typeof rows)[number]) => number) => rows.map(f);
  const total = of(({ d, send }) => epoch(d.committed) - send);
  const p95 = quantile(total, 0.95);
  console.log(
    `${label}, ${PACE_LABEL[pace]}: ${MOVES} moves sent, ${rows.length} frames drawn (load average ${load.toFixed(1)})\n` +
      `  input dispatch (script send -> page handler): ${stat(of(({ d, send }) => epoch(d.handler) - send))}\n` +
      `    of which CDP to the browser (send -> event timeStamp) ${stat(of(({ d, send }) => epoch(d.event) - send))}; ` +
      `the renderer's input queue (timeStamp -> handler) ${stat(of(({ d }) => d.handler - d.event))}\n` +
      `  handler -> drawn frame (committed): ${stat(of(({ d }) => d.committed - d.handler))}\n` +
      `    of which the page's own work (solve, bands, 3D) ${stat(of(({ d }) => d.drawn - d.handler))}, the solve ${stat(of(({ d }) => d.solved - d.handler))}\n` +
      `  total (send -> drawn frame): ${stat(total)} ${p95 < 16 ? '(p95 under 16 ms)' : '(p95 OVER 16 ms)'}` +
      (closed ? `\n${eventLatency(trace)}` : ''),
  );
}

/**
 * Chromium's own account of each input event (the trace's EventLatency, from the event reaching
 * the browser to the frame showing it presented) and its stages that took 1 ms or more at the
 * median, longest first.
 */
function eventLatency(trace: Record<string, unknown>[]): string {
  const spans = new Map<string, number[]>();
  const open = new Map<string, number>();
  for (const e of trace as { ph?: string; name: string; ts: number; id?: string; id2?: { local?: string } }[]) {
    if (e.ph !== 'b' && e.ph !== 'e') continue;
    const key = `${e.id2?.local ?? e.id} ${e.name}`;
    if (e.ph === 'b') open.set(key, e.ts);
    else if (open.has(key)) {
      spans.set(e.name, [...(spans.get(e.name) ?? []), (e.ts - open.get(key)!) / 1000]);
      open.delete(key);
    }
  }
  const whole = spans.get('EventLatency');
  if (!whole?.length) return '  (no EventLatency in the trace)';
  spans.delete('EventLatency');
  const stages = [...spans].map(([name, d]) => [name, quantile(d, 0.5)] as const).filter(([, m]) => m >= 1).sort((a, b) => b[1] - a[1]);
  return (
    `  Chromium's EventLatency (event reaching the browser -> frame presented), ${whole.length} events: ${stat(whole)} ${quantile(whole, 0.95) < 16 ? '(p95 under 16 ms)' : '(p95 OVER 16 ms)'}\n` +
    `    stages at 1 ms or more (medians): ${stages.map(([n, m]) => `${n} ${m.toFixed(1)}`).join(', ') || 'none'}`
  );
}

/**
 * The page's pieces timed per move: each wrapped in place (instance properties shadow the
 * prototype's methods, and the app calls them through `this`), summed with call counts. The 3D
 * views' own render calls are wrapped too, so a view drawing twice a move would show.
 */
const SPLITS = `(() => {
  const app = window.__flipbook3d.app;
  const splits = (window.__benchSplits = {});
  const wrap = (label, obj, name) => {
    const f = obj[name];
    obj[name] = function (...args) {
      const t = performance.now();
      try { return f.apply(this, args); } finally { const s = (splits[label] ??= [0, 0]); s[0] += performance.now() - t; s[1]++; }
    };
  };
  wrap('pose: pointer move (toSheet + solve + refresh)', app.pose, 'move');
  wrap('pose: display() (the pose on screen, per call)', app.pose, 'display');
  wrap('pose: sync3d (figure, ghosts)', app.pose, 'sync3d');
  wrap('pose: key track render', app.pose.keys, 'render');
  wrap('pose: overlay frame (panel + bands)', app.pose, 'drawOverlay');
  wrap('pose: panel update', app.pose.ui, 'update');
  wrap('sheet: base render (drawing, onion, backdrop)', app.sheet, 'renderBase');
  wrap('sheet: overlay render', app.sheet, 'renderOverlay');
  wrap('3D: build render (all views)', app.build, 'render');
  app.build.viewports.forEach((v, i) => wrap('3D: viewport ' + i + ' render', v, 'render'));
  app.build.viewports.forEach((v, i) => wrap('3D: viewport ' + i + ' labels', v, 'placeLabels'));
})()`;

/** Self time of each trace event (its duration less its children's), per thread and name. */
function selfTimes(trace: Record<string, unknown>[]): Map<string, Map<string, number>> {
  const names = new Map<string, string>();
  const byThread = new Map<string, { name: string; ts: number; dur: number }[]>();
  for (const e of trace as { ph?: string; name: string; ts: number; dur?: number; pid: number; tid: number; args?: { name?: string } }[]) {
    const key = `${e.pid}:${e.tid}`;
    if (e.ph === 'M' && e.name === 'thread_name') names.set(key, e.args?.name ?? key);
    if (e.ph !== 'X' || e.dur === undefined) continue;
    byThread.set(key, [...(byThread.get(key) ?? []), { name: e.name, ts: e.ts, dur: e.dur }]);
  }
  const out = new Map<string, Map<string, number>>();
  for (const [key, events] of byThread) {
    events.sort((a, b) => a.ts - b.ts || b.dur - a.dur);
    const self = new Map<string, number>();
    const stack: { name: string; end: number; child: number; dur: number }[] = [];
    const close = (upTo: number) => {
      while (stack.length && stack.at(-1)!.end <= upTo) {
        const top = stack.pop()!;
        self.set(top.name, (self.get(top.name) ?? 0) + top.dur - top.child);
        if (stack.length) stack.at(-1)!.child += top.dur;
      }
    };
    for (const e of events) {
      close(e.ts);
      stack.push({ name: e.name, end: e.ts + e.dur, child: 0, dur: e.dur });
    }
    close(Infinity);
    const thread = (names.get(key) ?? key).replace(/\d+$/, '');
    const merged = out.get(thread) ?? new Map<string, number>();
    for (const [n, t] of self) merged.set(n, (merged.get(n) ?? 0) + t);
    out.set(thread, merged);
  }
  return out;
}

/**
 * Where a move's time goes (`--profile`): the closed-loop drag under a devtools.timeline trace,
 * with the page's pieces timed in place (SPLITS). Prints, per drawn move, the page splits (mean ms
 * and calls per move) and each busy thread's heaviest events by self time.
 */
async function profile(h: AppHarness, label: string, start: { x: number; y: number; origin: number }, pace: Pace, committed: () => Promise<void>): Promise<void> {
  await h.page.evaluate(SPLITS);
  const load = loadavg()[0];
  await settle(h.page);
  const trace: Record<string, unknown>[] = [];
  const collect = (e: { value: Record<string, unknown>[] }) => trace.push(...e.value);
  h.cdp.on('Tracing.dataCollected', collect);
  const categories = ['devtools.timeline', 'disabled-by-default-devtools.timeline', 'toplevel', 'cc', 'gpu', 'viz', 'blink', 'v8'];
  await h.cdp.send('Tracing.start', { traceConfig: { includedCategories: categories }, transferMode: 'ReportEvents' });
  await h.page.evaluate('window.__benchSplits && Object.keys(window.__benchSplits).forEach((k) => delete window.__benchSplits[k])');
  await drag(h, start, pace, committed);
  const complete = new Promise((r) => h.cdp.once('Tracing.tracingComplete', r));
  await h.cdp.send('Tracing.end');
  await complete;
  h.cdp.off('Tracing.dataCollected', collect);
  const moves = ((await h.page.evaluate('window.__flipbook3d.app.pose.moveTimes.length')) as number) || 1;
  const splits = (await h.page.evaluate('window.__benchSplits')) as Record<string, [number, number]>;
  const lines = Object.entries(splits).map(([k, [ms, n]]) => `    ${k}: ${(ms / moves).toFixed(2)} ms, ${(n / moves).toFixed(2)} calls per move`);
  const threads = [...selfTimes(trace)]
    .map(([t, m]) => [t, [...m].sort((a, b) => b[1] - a[1]), [...m].reduce((s, [, v]) => s + v, 0)] as const)
    .filter(([, , total]) => total / moves >= 500)
    .sort((a, b) => b[2] - a[2]);
  console.log(
    `${label}, ${PACE_LABEL[pace]}, profiled: ${moves} moves drawn (load average ${load.toFixed(1)})\n  page splits (performance.now(), per drawn move):\n${lines.join('\n')}\n` +
      `  trace self time per drawn move, by thread (events of 0.3 ms or more):\n` +
      threads
        .map(([t, events, total]) => `    ${t} ${(total / moves / 1000).toFixed(1)} ms: ${events.filter(([, v]) => v / moves >= 300).slice(0, 10).map(([n, v]) => `${n} ${(v / moves / 1000).toFixed(2)}`).join(', ')}`)
        .join('\n'),
  );
}

const PROFILE = process.argv.includes('--profile');
const PACES: Pace[] = ['closed', 'open', 'spaced'];
for (const [variant, args] of PROFILE ? VARIANTS.slice(0, 1) : VARIANTS) {
  const h = await startApp({ args });
  try {
    await openApp(h);
    let waiting: (() => void)[] = [];
    await h.cdp.send('Runtime.addBinding', { name: '__benchMoveCommitted' });
    h.cdp.on('Runtime.bindingCalled', (e) => {
      if (e.name !== '__benchMoveCommitted') return;
      const w = waiting;
      waiting = [];
      w.forEach((f) => f());
    });
    // Resolves at the next committed move, or after a second (a move may not be drawn at all).
    const committed = () => new Promise<void>((r) => (waiting.push(r), setTimeout(r, 1000)));
    console.log(`\n== ${variant} ==`);
    if (PROFILE) {
      for (const [label, layout, points] of CASES.slice(0, 2)) {
        for (const pace of ['closed', 'spaced'] as const) await profile(h, label, await setUp(h, layout, points), pace, committed);
      }
      continue;
    }
    for (const [label, layout, points] of CASES) {
      for (const pace of PACES) await report(h, label, await setUp(h, layout, points), pace, committed);
    }
    for (const pace of PACES) {
      const control = await setUpControl(h);
      await report(h, `control: a blank page drawing a dot per move (idle frame interval ${control.idle.toFixed(1)} ms)`, control, pace, committed);
    }
  } finally {
    await h.close();
  }
}
