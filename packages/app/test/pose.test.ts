import { beforeAll, describe, expect, it } from 'vitest';
import {
  bipedKnowledge,
  cameraFrame,
  distance,
  documentSequence,
  documentSkeleton,
  drawingAtTime,
  localMatrix,
  makeProblem,
  mat4InvertAffine,
  mat4Multiply,
  mat4TransformPoint,
  projectPoint,
  sampleInbetween,
  solveAuto,
  type DocumentPose,
  type Mat4,
  type PixelPoint,
  type ProjectDocument,
  type WorldPoint,
} from '@flipbook3d/core';
import { dragSolve, framePose, poseKeys, poseRig } from '../src/pose/posing.ts';
import { countInRect, line, meanColour, openApp, penStroke, screenshotPixels, settle, useApp, type Pixels } from './browser.ts';
import { documentOf, placement, sessionOf, toClient } from './sheet.ts';
import { rendered, viewPixel } from './viewport.ts';

const app = useApp((h) => h.page.on('pageerror', (e) => console.error('page error:', e.message)));
let demo: ProjectDocument;

beforeAll(async () => {
  demo = await documentOf(app.page);
});

interface Shown {
  frame: number;
  positions: WorldPoint[];
  flips: ('toward' | 'away')[];
  targets: (PixelPoint | null)[];
  source: string;
  residualPx: number;
  tooLong: number[];
}

/** What pose mode shows for the current frame, read through the app's state hook. */
function shown(): Promise<Shown> {
  return app.page.evaluate(() => {
    const d = window.__flipbook3d!.app.pose.display()!;
    return { frame: d.frame, positions: d.pose.positions, flips: d.pose.flips, targets: d.pose.targets.map((t) => t ?? null), source: d.pose.source, residualPx: d.residualPx, tooLong: d.tooLong };
  });
}

/** Joint and segment indices by name in the demo biped. */
function names(doc: ProjectDocument) {
  const sk = documentSkeleton(doc.scene.skeleton);
  const joint = (n: string) => sk.skeleton.joints.findIndex((j) => j.name === n);
  const segment = (a: string, b: string) => sk.skeleton.segments.findIndex((s) => (s.a === joint(a) && s.b === joint(b)) || (s.a === joint(b) && s.b === joint(a)));
  return { sk, joint, segment };
}

const lengthsKept = (doc: ProjectDocument, p: WorldPoint[]) =>
  documentSkeleton(doc.scene.skeleton).skeleton.segments.every((s) => Math.abs(distance(p[s.a], p[s.b]) - s.length) < 1e-6 * s.length);

/** Page position of a sheet pixel. */
async function client(p: PixelPoint): Promise<{ x: number; y: number }> {
  return toClient(await placement(app.page), p[0], p[1]);
}

/** Replaces the project (as opening a file would) and goes to frame `frame` in pose mode. */
async function load(doc: ProjectDocument, frame = 0): Promise<void> {
  await app.page.evaluate(([d, f]) => {
    const a = window.__flipbook3d!.app;
    a.player.stop();
    a.build.skel.set({ layout: 'sheet+3d' });
    a.store.replace(d as ProjectDocument, 'test');
    a.session.set({ frame: f as number });
    a.pose.setEnabled(true);
  }, [doc, frame] as const);
  await settle(app.page);
}

const unposed = (): ProjectDocument => ({ ...structuredClone(demo), scene: { ...structuredClone(demo.scene), poses: {} } });

/** A real left-button mouse drag through CDP, ending with the button still down when `hold` is set. */
async function drag(from: { x: number; y: number }, to: { x: number; y: number }, steps = 10, hold = false): Promise<void> {
  await app.page.mouse.move(from.x, from.y);
  await app.page.mouse.down();
  await app.page.mouse.move(to.x, to.y, { steps });
  if (!hold) await app.page.mouse.up();
}

/** Hue (degrees) of a colour. */
function hue([r, g, b]: [number, number, number]): number {
  const max = Math.max(r, g, b);
  const min = Math.min(r, g, b);
  if (max === min) return 0;
  const d = max - min;
  const h = max === r ? ((g - b) / d) % 6 : max === g ? (b - r) / d + 2 : (r - g) / d + 4;
  return (h * 60 + 360) % 360;
}

/** The most saturated colour within a few pixels of (x, y): the band drawn there. */
function bandColour(p: Pixels, x: number, y: number): [number, number, number] {
  let best: [number, number, number] = [0, 0, 0];
  let sat = -1;
  for (let dy = -3; dy <= 3; dy++) {
    for (let dx = -3; dx <= 3; dx++) {
      const c = meanColour(p, x + dx, y + dy, 0);
      const s = Math.max(...c) - Math.min(...c);
      if (s > sat) (sat = s), (best = c);
    }
  }
  return best;
}

describe('pose mode', () => {
  it('opens the demo posed, as the thesis’ Extended Figure 1: the drawings posed and the motion from the front', async () => {
    const { page } = app;
    const state = await page.evaluate(() => {
      const a = window.__flipbook3d!.app;
      return { enabled: a.pose.state.enabled, layout: a.build.skel.state.layout, kind: a.build.viewports[0].kind, posed: Object.keys(a.store.document.scene.poses).length };
    });
    expect(state).toEqual({ enabled: true, layout: 'sheet+3d', kind: 'front', posed: demo.frames.length });
    const s = await shown();
    expect(s.source).toBe('key');
    expect(lengthsKept(demo, s.positions)).toBe(true);
    expect(s.residualPx).toBeLessThan(1);
    await rendered(page);
    await settle(page);
    const shot = await screenshotPixels(page, 'test-output/pose-demo.png');
    // Every band is drawn over the drawing in its toward/away hue: red or purple, never grey.
    const { sk } = names(demo);
    const place = await placement(page);
    let coloured = 0;
    for (const seg of sk.skeleton.segments) {
      const a = s.targets[seg.a]!;
      const b = s.targets[seg.b]!;
      const mid = toClient(place, (a[0] + b[0]) / 2, (a[1] + b[1]) / 2);
      const c = bandColour(shot, mid.x, mid.y);
      const hh = hue(c);
      if (Math.max(...c) - Math.min(...c) > 60 && (hh < 20 || hh > 340 || (hh > 250 && hh < 300))) coloured++;
    }
    expect(coloured).toBeGreaterThanOrEqual(sk.skeleton.segments.length - 2);
    // The front view shows the figure: its joints land on non-background pixels.
    let lit = 0;
    for (const p of s.positions) {
      const q = await page.evaluate((w) => window.__flipbook3d!.app.build.viewports[0].project(w as WorldPoint), p);
      if (!q) continue;
      const c = meanColour(shot, q.pixel[0], q.pixel[1], 1);
      if (Math.max(...c) > 90) lit++;
    }
    expect(lit).toBeGreaterThanOrEqual(s.positions.length - 3);
    // J hides the ghosts of the neighbouring frames' poses in the 3D view: its picture loses them.
    const front = async () => {
      await rendered(page);
      return screenshotPixels(page);
    };
    await page.evaluate(() => window.__flipbook3d!.app.session.set({ frame: 10 }));
    const withGhosts = await front();
    await page.keyboard.press('j');
    const without = await front();
    expect(await page.evaluate(() => window.__flipbook3d!.app.pose.state.ghosts)).toBe(false);
    const r = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].element.getBoundingClientRect().toJSON() as DOMRect);
    let gone = 0;
    for (let y = Math.ceil(r.top) + 30; y < r.bottom - 1; y++) {
      for (let x = Math.ceil(r.left) + 1; x < r.right - 1; x++) {
        const i = (y * without.width + x) * 4;
        if (Math.abs(withGhosts.data[i] - without.data[i]) + Math.abs(withGhosts.data[i + 2] - without.data[i + 2]) > 40) gone++;
      }
    }
    expect(gone).toBeGreaterThan(100);
    await page.keyboard.press('j');
    await page.evaluate(() => window.__flipbook3d!.app.session.set({ frame: 0 }));
    // A leaves pose mode (the rubber bands go, the light table draws again) and comes back.
    const mode = () => page.evaluate(() => [window.__flipbook3d!.app.pose.state.enabled, document.querySelector<HTMLCanvasElement>('.pose-overlay')!.hidden]);
    await page.keyboard.press('a');
    await settle(page);
    expect(await mode()).toEqual([false, true]);
    await page.keyboard.press('a');
    await settle(page);
    expect(await mode()).toEqual([true, false]);
    // Editing the skeleton as built (S: draw mode) leaves posing.
    await page.keyboard.press('s');
    await settle(page);
    expect(await mode()).toEqual([false, true]);
    await page.keyboard.press('a');
    await settle(page);
    expect(await mode()).toEqual([true, false]);
  });

  /** Zooms the light table to 1:1 with sheet pixel `p` in the middle of the view. */
  async function focus(p: PixelPoint): Promise<void> {
    await app.page.evaluate((q) => {
      const a = window.__flipbook3d!.app;
      const el = a.sheet.element;
      a.session.set({ view: { zoom: 1, panX: el.clientWidth / 2 - q[0], panY: el.clientHeight / 2 - q[1] } });
    }, p);
    await settle(app.page);
  }

  const sheetOf = (p: WorldPoint) => projectPoint(cameraFrame(demo.scene.camera), p)!;
  const poseOf = async (i: number): Promise<DocumentPose> => {
    const d = await documentOf(app.page);
    return d.scene.poses[d.frames[i].id];
  };
  const positionsOf = (doc: ProjectDocument, e: DocumentPose) => doc.scene.skeleton.points.map((p) => e.positions[p.id]);
  const toSheet = (q: { x: number; y: number }) => app.page.evaluate(([x, y]) => window.__flipbook3d!.app.sheet.toSheet(x, y), [q.x, q.y] as const);

  it('drags a knee with the mouse: every length kept, the knee under the cursor, the ankle and foot sliding with it', async () => {
    await load(unposed(), 0);
    const { joint } = names(demo);
    const before = await shown();
    const knee = joint('leftKnee');
    await focus(before.targets[knee]!);
    const from = await client(sheetOf(before.positions[knee]));
    const to = { x: from.x + 30, y: from.y - 12 };
    await drag(from, to);
    const e = await poseOf(0);
    expect(e.key).toBe(true);
    const p = positionsOf(demo, e);
    expect(lengthsKept(demo, p)).toBe(true);
    const cursor = await toSheet(to);
    const at = sheetOf(p[knee]);
    expect(Math.hypot(at[0] - cursor[0], at[1] - cursor[1])).toBeLessThan(0.5);
    const hips = sheetOf(p[joint('hips')]);
    const hipsBefore = before.targets[joint('hips')]!;
    expect(Math.hypot(hips[0] - hipsBefore[0], hips[1] - hipsBefore[1])).toBeLessThan(0.5);
    const ankle = joint('leftAnkle');
    for (let c = 0; c < 3; c++) expect(p[ankle][c] - p[knee][c]).toBeCloseTo(before.positions[ankle][c] - before.positions[knee][c], 3);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Pose leftKnee');
  });

  it('keeps the rubber bands on a canvas only as big as they are, which follows a node dragged away: every node on it, every band drawn', async () => {
    await load(demo, 0);
    // The whole sheet in view (an earlier test may have zoomed in).
    await app.page.evaluate(() => window.__flipbook3d!.app.sheet.fit());
    await settle(app.page);
    const { sk, joint } = names(demo);
    /** The bands' canvas on the page, the light table's, and every node's page position now. */
    const layout = async () => {
      const s = await shown();
      const boxes = await app.page.evaluate(() => {
        const a = window.__flipbook3d!.app;
        return [a.pose.canvas.getBoundingClientRect().toJSON() as DOMRect, a.sheet.element.getBoundingClientRect().toJSON() as DOMRect];
      });
      return { s, canvas: boxes[0], sheet: boxes[1], nodes: await Promise.all(s.positions.map((p) => client(sheetOf(p)))) };
    };
    const inside = (q: { x: number; y: number }, r: DOMRect) => q.x >= r.left + 5 && q.x <= r.right - 5 && q.y >= r.top + 5 && q.y <= r.bottom - 5;
    const bandsDrawn = async (nodes: { x: number; y: number }[]) => {
      const shot = await screenshotPixels(app.page);
      return sk.skeleton.segments.filter((seg) => {
        const c = bandColour(shot, (nodes[seg.a].x + nodes[seg.b].x) / 2, (nodes[seg.a].y + nodes[seg.b].y) / 2);
        const hh = hue(c);
        return Math.max(...c) - Math.min(...c) > 60 && (hh < 20 || hh > 340 || (hh > 250 && hh < 300) || (hh > 30 && hh < 50));
      }).length;
    };
    const before = await layout();
    expect(before.nodes.every((q) => inside(q, before.canvas))).toBe(true);
    expect(before.canvas.width * before.canvas.height).toBeLessThan((before.sheet.width * before.sheet.height) / 2);
    expect(await bandsDrawn(before.nodes)).toBeGreaterThanOrEqual(sk.skeleton.segments.length - 2);
    // A hand pulled far out to the side, held there: the canvas goes with it.
    const hand = joint('leftWrist');
    const from = before.nodes[hand];
    const to = { x: Math.min(before.sheet.right - 20, from.x + 160), y: from.y + 40 };
    await drag(from, to, 12, true);
    await settle(app.page);
    const held = await layout();
    expect(held.s.targets[hand]).not.toEqual(before.s.targets[hand]);
    expect(inside(to, held.canvas)).toBe(true);
    expect(held.nodes.every((q) => inside(q, held.canvas))).toBe(true);
    expect(await bandsDrawn(held.nodes)).toBeGreaterThanOrEqual(sk.skeleton.segments.length - 2);
    await app.page.mouse.up();
  });

  it('redraws only the bands while a node is dragged: the light table\'s drawing layer (sheet, onion skins, strokes) is repainted on no move, but is for another frame, a zoom and a new stroke', async () => {
    await load(demo, 2);
    await app.page.evaluate(() => window.__flipbook3d!.app.sheet.fit());
    await settle(app.page);
    const { joint } = names(demo);
    const state = () => app.page.evaluate(() => ({ renders: window.__flipbook3d!.app.sheet.renders, moves: window.__flipbook3d!.app.pose.moveTimes.length, drawn: window.__flipbook3d!.app.sheet.lastDrawn }));
    const s = await shown();
    const from = await client(s.targets[joint('leftKnee')]!);
    const before = await state();
    await drag(from, { x: from.x + 30, y: from.y - 20 }, 12, true);
    await settle(app.page);
    const held = await state();
    expect(held.moves - before.moves).toBeGreaterThanOrEqual(6);
    expect(held.renders).toBe(before.renders);
    await app.page.mouse.up();
    await settle(app.page);
    // Another drawing (the next-frame key), a zoom (ctrl + wheel over the sheet), a stroke.
    const repaints = async (act: () => Promise<void>) => {
      const r = (await state()).renders;
      await act();
      await settle(app.page);
      return (await state()).renders - r;
    };
    expect(await repaints(() => app.page.keyboard.press('.'))).toBeGreaterThan(0);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.session.state.frame)).toBe(3);
    await app.page.mouse.move(from.x, from.y);
    expect(await repaints(async () => {
      await app.page.keyboard.down('Control');
      await app.page.mouse.wheel(0, -120);
      await app.page.keyboard.up('Control');
    })).toBeGreaterThan(0);
    // Strokes are drawn outside pose mode (A leaves it).
    await app.page.keyboard.press('a');
    await settle(app.page);
    const strokes = (await state()).drawn;
    expect(await repaints(() => penStroke(app.cdp, line(from.x - 40, from.y + 30, from.x + 40, from.y + 30, 12, () => 0.5)))).toBeGreaterThan(0);
    expect((await state()).drawn).toBe(strokes + 1);
    await app.page.keyboard.press('a');
  });

  it('draws the 3D view as a cheap draft while a node is dragged and at full quality after, the solve the same as without any view', async () => {
    await load(unposed(), 0);
    const { joint } = names(demo);
    const before = await shown();
    const knee = joint('leftKnee');
    await focus(before.targets[knee]!);
    const look = () =>
      app.page.evaluate(() => {
        const b = window.__flipbook3d!.app.build;
        const v = b.visibleViewports[0];
        const draft = v.draftCanvas;
        // getContext hands back the context each canvas already has.
        const multisampled = (c: HTMLCanvasElement) => c.getContext('webgl2')?.getContextAttributes()?.antialias ?? null;
        return {
          interacting: b.interacting,
          quality: v.lastQuality,
          full: v.canvas.width,
          css: v.canvas.clientWidth,
          multisampled: multisampled(v.canvas),
          draft: draft.hidden ? null : draft.width,
          draftMultisampled: draft.hidden ? null : multisampled(draft),
          costume: b.content.context.visible,
        };
      });
    await rendered(app.page);
    const idle = await look();
    expect(idle).toMatchObject({ interacting: false, quality: 'full', full: idle.css, multisampled: true, draft: null, costume: true });
    const from = await client(before.targets[knee]!);
    await drag(from, { x: from.x + 25, y: from.y - 10 }, 8, true);
    await rendered(app.page);
    const dragging = await look();
    // Layered: the figure alone on the draft canvas over its box — a quarter of the pixels (half
    // each way) at most, not multisampled — and the costume still shown, on the view's own canvas
    // drawn once at full quality when the drag began.
    expect(dragging).toMatchObject({ interacting: true, quality: 'draft', draftMultisampled: false, costume: true });
    expect(dragging.draft).toBeGreaterThan(20);
    expect(dragging.draft).toBeLessThanOrEqual(Math.floor(idle.css / 2));
    const view = await app.page.evaluate(() => window.__flipbook3d!.app.build.visibleViewports[0].element.getBoundingClientRect().toJSON() as DOMRect);
    // The costume's skin (no other part of the view is that warm a brown).
    const skin = (r: number, g: number, b: number) => r > 150 && r - b > 50 && g > 100 && g < r - 25 && g > b + 15;
    expect(countInRect(await screenshotPixels(app.page), view, skin)).toBeGreaterThan(500);
    const live = await shown();
    await app.page.mouse.up();
    await rendered(app.page);
    expect(await look()).toMatchObject({ interacting: false, quality: 'full', full: idle.css, multisampled: true, draft: null, costume: true });
    // The pose kept is the one shown while dragging, and exactly what the solver gives for the
    // last cursor position with no view at all (here in Node).
    const kept = positionsOf(demo, await poseOf(0));
    expect(kept).toEqual(live.positions);
    const rig = poseRig(unposed())!;
    const alone = dragSolve(rig, framePose(rig, unposed(), 0), knee, live.targets[knee]!);
    expect(kept).toEqual(alone.solution.pose.positions);
  });

  it('draws the posed figure where its joints project in every kind of view, at full quality and as the draft while dragging: a ball on each joint, a coloured rod along each segment', async () => {
    await load(demo, 3);
    const { sk, joint } = names(demo);
    const s = await shown();
    const orange = (c: [number, number, number]) => c[0] > 170 && c[0] - c[2] > 90 && hue(c) > 18 && hue(c) < 45;
    const rodColoured = (c: [number, number, number]) => Math.max(...c) - Math.min(...c) > 50 && !orange(c);
    /** How many joints show a ball, and segments a rod, in viewport `v` of the page's picture now. */
    const count = async (v: number, draft: boolean) => {
      await rendered(app.page);
      const shot = await screenshotPixels(app.page, `test-output/pose-figure-${v}${draft ? '-draft' : ''}.png`);
      const px = await Promise.all(s.positions.map((p) => viewPixel(app.page, v, p)));
      // A ball's colour on the joint's pixel or one beside it (a rod crossing in front may cover the middle).
      const ball = (q: { x: number; y: number }) => [-1, 0, 1].some((dy) => [-1, 0, 1].some((dx) => orange(meanColour(shot, q.x + dx, q.y + dy, 0))));
      const balls = px.filter((q, j) => j === selected || ball(q)).length;
      // A rod's middle (the most saturated pixel near it), on every rod long enough on screen
      // for its middle to be clear of the balls at its ends.
      const long = sk.skeleton.segments.filter((seg) => Math.hypot(px[seg.a].x - px[seg.b].x, px[seg.a].y - px[seg.b].y) > 16);
      const rods = long.filter((seg) => rodColoured(bandColour(shot, (px[seg.a].x + px[seg.b].x) / 2, (px[seg.a].y + px[seg.b].y) / 2))).length;
      return { balls, rods, of: { balls: s.positions.length, rods: long.length } };
    };
    let selected = -1;
    const everything = (c: { balls: number; rods: number; of: { balls: number; rods: number } }) => {
      expect(c.of.rods).toBeGreaterThan(sk.skeleton.segments.length / 2);
      expect({ balls: c.balls, rods: c.rods }).toEqual(c.of);
    };
    // A perspective and an orthographic (front) view, two at once, each framed on the figure.
    await app.page.evaluate(() => {
      const a = window.__flipbook3d!.app;
      a.build.skel.set({ layout: '2' });
      a.build.viewports[1].setKind('perspective');
      a.build.viewports[0].setKind('front');
      for (const v of a.build.viewports.slice(0, 2)) v.frame(a.pose.figure.shown!);
    });
    everything(await count(1, false));
    everything(await count(0, false));
    // A perspective view beside the light table, drawn as the draft while a knee is held mid-drag.
    await app.page.evaluate(() => {
      const a = window.__flipbook3d!.app;
      a.build.skel.set({ layout: 'sheet+3d' });
      a.build.viewports[0].setKind('perspective');
      a.build.viewports[0].frame(a.pose.figure.shown!);
    });
    const knee = joint('leftKnee');
    await focus(s.targets[knee]!);
    const from = await client(s.targets[knee]!);
    await drag(from, { x: from.x + 12, y: from.y - 6 }, 4, true);
    selected = knee;
    const dragging = await shown();
    s.positions.splice(0, s.positions.length, ...dragging.positions);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.build.visibleViewports[0].lastQuality)).toBe('draft');
    const draft = await count(0, true);
    // At a quarter of the pixels, stretched, a ball may blur into a rod crossing it.
    expect(draft.balls).toBeGreaterThanOrEqual(draft.of.balls - 2);
    expect(draft.rods).toBeGreaterThanOrEqual(draft.of.rods - 2);
    await app.page.mouse.up();
  });

  it('stops a leg drawn too long at its full length and says so while dragging and after', async () => {
    await load(unposed(), 0);
    const { joint, segment } = names(demo);
    const before = await shown();
    const knee = joint('leftKnee');
    const hip = joint('leftHip');
    await focus(before.targets[knee]!);
    const h = before.targets[hip]!;
    const k = before.targets[knee]!;
    const far: PixelPoint = [h[0] + (k[0] - h[0]) * 2.5, h[1] + (k[1] - h[1]) * 2.5];
    await drag(await client(k), await client(far), 10, true);
    await settle(app.page);
    const live = await shown();
    expect(live.tooLong).toContain(segment('leftHip', 'leftKnee'));
    expect(await app.page.locator('.pose-status').textContent()).toContain('Drawn too long: leftHip–leftKnee');
    await app.page.mouse.up();
    await settle(app.page);
    expect(await app.page.locator('.pose-status').textContent()).toContain('Drawn too long: leftHip–leftKnee');
    const p = positionsOf(demo, await poseOf(0));
    expect(lengthsKept(demo, p)).toBe(true);
    const at = sheetOf(p[knee]);
    const hipAt = sheetOf(p[hip]);
    expect(Math.hypot(at[0] - far[0], at[1] - far[1])).toBeGreaterThan(50);
    // On the line from the hip to the cursor: the limb points where it was drawn.
    const cross = (at[0] - hipAt[0]) * (far[1] - hipAt[1]) - (at[1] - hipAt[1]) * (far[0] - hipAt[0]);
    expect(Math.abs(cross) / Math.hypot(far[0] - hipAt[0], far[1] - hipAt[1])).toBeLessThan(3);
  });

  it('flips the selected limb with R: its band changes colour, its 3D end changes depth, and what hangs off it follows', async () => {
    await load(structuredClone(demo), 0);
    const { sk, segment } = names(demo);
    const before = await shown();
    const camera = cameraFrame(demo.scene.camera);
    // The most foreshortened leg or arm segment, where a flip moves the most.
    const limbs = [['hips', 'leftHip'], ['chest', 'leftShoulder'], ['leftHip', 'leftKnee'], ['leftKnee', 'leftAnkle'], ['leftShoulder', 'leftElbow'], ['leftElbow', 'leftWrist']].map(([a, b]) => segment(a, b));
    const depth = (s: number) => {
      const seg = sk.skeleton.segments[s];
      const d = [0, 1, 2].map((c) => before.positions[seg.b][c] - before.positions[seg.a][c]);
      return Math.abs(d[0] * camera.forward[0] + d[1] * camera.forward[1] + d[2] * camera.forward[2]);
    };
    const s = limbs.reduce((best, x) => (depth(x) > depth(best) ? x : best));
    const seg = sk.skeleton.segments[s];
    const a = before.targets[seg.a]!;
    const b = before.targets[seg.b]!;
    const mid: PixelPoint = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
    await focus(mid);
    const m = await client(mid);
    await app.page.mouse.click(m.x, m.y);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.pose.state.segment)).toBe(s);
    await app.page.mouse.move(m.x, m.y + 200);
    await settle(app.page);
    const hueBefore = hue(bandColour(await screenshotPixels(app.page), m.x, m.y));
    await app.page.keyboard.press('r');
    await settle(app.page);
    const after = await shown();
    const hueAfter = hue(bandColour(await screenshotPixels(app.page, 'test-output/pose-flip.png'), m.x, m.y));
    const isRed = (x: number) => x < 25 || x > 335;
    const isPurple = (x: number) => x > 250 && x < 305;
    expect(after.flips[s]).not.toBe(before.flips[s]);
    expect(before.flips[s] === 'toward' ? isRed(hueBefore) && isPurple(hueAfter) : isPurple(hueBefore) && isRed(hueAfter)).toBe(true);
    const moved = (j: number) => distance(after.positions[j], before.positions[j]);
    expect(Math.max(moved(seg.a), moved(seg.b))).toBeGreaterThan(0.1);
    // What hangs off the flipped end follows it in 3D (the shoulder's elbow and wrist).
    const end = moved(seg.a) > moved(seg.b) ? seg.a : seg.b;
    const below = sk.skeleton.segments.filter((q) => q.a === end && q.b !== seg.a && q.b !== seg.b).map((q) => q.b);
    expect(below.length).toBeGreaterThan(0);
    for (const j of below) expect(moved(j)).toBeGreaterThan(0.05);
    expect(lengthsKept(demo, after.positions)).toBe(true);
    // The drawing is kept: every node still projects onto its drawn position.
    after.positions.forEach((p, j) => {
      const q = sheetOf(p);
      expect(Math.hypot(q[0] - before.targets[j]![0], q[1] - before.targets[j]![1])).toBeLessThan(0.5);
    });
    expect((await poseOf(0)).flips[demo.scene.skeleton.segments[s].id]).toBe(after.flips[s]);
  });

  it('flips the selected limb over a range of frames with Shift+R: each posed frame there flips, held as the animator\'s flip, in one undo step, and the strip shows its side in every frame', async () => {
    await load(structuredClone(demo), 0);
    const { sk, segment } = names(demo);
    const s = segment('leftElbow', 'leftWrist');
    const seg = sk.skeleton.segments[s];
    const sid = demo.scene.skeleton.segments[s].id;
    /** Toward / away of the limb in frame i of `doc`, from its stored pose. */
    const side = (doc: ProjectDocument, i: number) => {
      const p = positionsOf(doc, doc.scene.poses[doc.frames[i].id]);
      const d = [0, 1, 2].map((c) => p[seg.b][c] - p[seg.a][c]);
      const v = [0, 1, 2].map((c) => p[seg.b][c] - doc.scene.camera.position[c]);
      return d[0] * v[0] + d[1] * v[1] + d[2] * v[2] < 0 ? 'toward' : 'away';
    };
    const before = await shown();
    const mid: PixelPoint = [(before.targets[seg.a]![0] + before.targets[seg.b]![0]) / 2, (before.targets[seg.a]![1] + before.targets[seg.b]![1]) / 2];
    await focus(mid);
    const m = await client(mid);
    await app.page.mouse.click(m.x, m.y);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.pose.state.segment)).toBe(s);
    // The strip shows the selected limb's side in every posed frame.
    const barSides = () => app.page.locator('.limb-bar').evaluateAll((bars) => bars.map((b) => [Number((b as HTMLElement).dataset.frame), (b as HTMLElement).dataset.flip]));
    expect(await barSides()).toEqual(demo.frames.map((_, i) => [i, side(demo, i)]));
    const [from, to] = await app.page.locator('.pose-range').all();
    await from.fill('3');
    await to.fill('6');
    await app.page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
    await app.page.keyboard.press('Shift+R');
    await settle(app.page);
    const after = await documentOf(app.page);
    for (let i = 0; i < demo.frames.length; i++) {
      const id = demo.frames[i].id;
      if (i < 2 || i > 5) {
        expect(after.scene.poses[id]).toEqual(demo.scene.poses[id]);
        continue;
      }
      expect(side(after, i)).not.toBe(side(demo, i));
      expect(after.scene.poses[id].flips[sid]).toBe(side(after, i));
      expect(lengthsKept(demo, positionsOf(demo, after.scene.poses[id]))).toBe(true);
    }
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Flip leftElbow–leftWrist over frames 3–6');
    expect(await app.page.locator('.toast').last().textContent()).toContain('in 4 posed frames');
    expect(await barSides()).toEqual(demo.frames.map((_, i) => [i, side(after, i)]));
    await app.page.keyboard.press('Control+z');
    await settle(app.page);
    expect((await documentOf(app.page)).scene.poses).toEqual(demo.scene.poses);
    // The panel's button does the same.
    await app.page.getByRole('button', { name: 'Flip over frames (Shift+R)' }).click();
    await settle(app.page);
    expect(side(await documentOf(app.page), 4)).not.toBe(side(demo, 4));
    // A range typed backwards is read the right way round, and shown so.
    await app.page.keyboard.press('Control+z');
    await from.fill('6');
    await to.fill('3');
    await app.page.getByRole('button', { name: 'Flip over frames (Shift+R)' }).click();
    await settle(app.page);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Flip leftElbow–leftWrist over frames 3–6');
    expect([await from.inputValue(), await to.inputValue()]).toEqual(['3', '6']);
    // Back to the whole sequence, as the other tests expect the panel.
    await from.fill('1');
    await to.fill('');
    await app.page.evaluate(() => (document.activeElement as HTMLElement | null)?.blur());
  });

  it('gives a new frame the pose and flips of the frame before it', async () => {
    await load(unposed(), 0);
    const { joint } = names(demo);
    const wrist = joint('leftWrist');
    const start = await shown();
    await focus(start.targets[wrist]!);
    const from = await client(start.targets[wrist]!);
    await drag(from, { x: from.x - 25, y: from.y - 30 });
    const posed = await shown();
    await app.page.keyboard.press('.');
    await settle(app.page);
    const next = await shown();
    expect(next.frame).toBe(1);
    expect(next.source).toBe('inbetween');
    expect(next.positions).toEqual(posed.positions);
    expect(next.flips).toEqual(posed.flips);
  });

  it('solves the sequence in a worker with a progress bar, keeping the animator’s flip, as one undo step', async () => {
    const { sk, segment } = names(demo);
    const doc = structuredClone(demo);
    const rest = Object.fromEntries(doc.scene.skeleton.points.map((p) => [p.id, p.rest]));
    const s = segment('rightKnee', 'rightAnkle');
    const sid = doc.scene.skeleton.segments[s].id;
    const t9 = demo.frames[9].id;
    const demo9 = positionsOf(demo, demo.scene.poses[t9]);
    const seg = sk.skeleton.segments[s];
    const was = (projectPoint(cameraFrame(demo.scene.camera), demo9[seg.b]) && (() => {
      const d = [0, 1, 2].map((c) => demo9[seg.b][c] - demo9[seg.a][c]);
      const v = [0, 1, 2].map((c) => demo9[seg.b][c] - demo.scene.camera.position[c]);
      return d[0] * v[0] + d[1] * v[1] + d[2] * v[2] < 0 ? 'toward' : 'away';
    })())!;
    const wanted = was === 'toward' ? 'away' : 'toward';
    for (const f of doc.frames) doc.scene.poses[f.id] = { ...doc.scene.poses[f.id], positions: rest };
    doc.scene.poses[t9].flips = { [sid]: wanted };
    await load(doc, 9);
    const started = await app.page.evaluate(() => {
      const bar = document.querySelector<HTMLProgressElement>('.pose-progress')!;
      const percent = document.querySelector('.pose-percent')!;
      // Every value the bar takes, with the percentage shown beside it at that moment.
      const seen: { value: number; percent: string; running: boolean }[] = [];
      (window as unknown as { __barSeen: typeof seen }).__barSeen = seen;
      new MutationObserver(() => {
        if (bar.hasAttribute('value')) seen.push({ value: bar.value, percent: percent.textContent ?? '', running: window.__flipbook3d!.app.pose.solves === 0 });
      }).observe(bar, { attributes: true, attributeFilter: ['value'] });
      const b = [...document.querySelectorAll('button')].find((x) => x.textContent === 'Solve sequence')!;
      b.click();
      return { shown: !(bar.parentElement as HTMLElement).hidden, indeterminate: !bar.hasAttribute('value') };
    });
    expect(started).toEqual({ shown: true, indeterminate: true });
    await app.page.waitForFunction(() => window.__flipbook3d!.app.pose.solves > 0, null, { timeout: 60_000 });
    // The bar went determinate while the worker ran (the core's limb-by-limb reports), only ever
    // rose, and ended full at 100%.
    const bar = await app.page.evaluate(() => (window as unknown as { __barSeen: { value: number; percent: string; running: boolean }[] }).__barSeen);
    const during = bar.filter((b) => b.running && b.value < 1);
    expect(during.length).toBeGreaterThan(0);
    for (const b of during) expect(b.percent).toBe(`${Math.floor(b.value * 100)}%`);
    bar.forEach((b, i) => i && expect(b.value).toBeGreaterThanOrEqual(bar[i - 1].value));
    expect(bar[bar.length - 1]).toMatchObject({ value: 1, percent: '100%' });
    const out = await documentOf(app.page);
    for (const f of out.frames) {
      const p = positionsOf(out, out.scene.poses[f.id]);
      expect(lengthsKept(out, p)).toBe(true);
      for (const [j, pt] of out.scene.skeleton.points.entries()) {
        const q = sheetOf(p[j]);
        const t = out.scene.poses[f.id].targets[pt.id];
        // The solve denoises drawn lengths, so a node may sit a pixel or two off a sloppy line.
        expect(Math.hypot(q[0] - t[0], q[1] - t[1])).toBeLessThan(3);
      }
    }
    expect((await shown()).flips[s]).toBe(wanted);
    expect(await app.page.evaluate(() => (document.querySelector('.pose-progress') as HTMLProgressElement).value)).toBe(1);
    const message = (await app.page.locator('.pose-message').textContent())!;
    expect(message).toMatch(new RegExp(`^Solved ${out.frames.length} frames\\. \\d+ flips to check`));
    // Limbs drawn too long are counted as limbs and frames, from the solve's notes.
    const tooLong = await app.page.evaluate(() => {
      const notes = [...(window.__flipbook3d!.app.pose as unknown as { notes(): Map<string, { drawnTooLong: number[] }> }).notes().values()];
      return { limbs: new Set(notes.flatMap((n) => n.drawnTooLong)).size, frames: notes.filter((n) => n.drawnTooLong.length).length };
    });
    expect(tooLong.limbs).toBeLessThanOrEqual(out.scene.skeleton.segments.length);
    expect(message.match(/(\d+) limbs? drawn too long in (\d+) frames?/)?.slice(1).map(Number) ?? [0, 0]).toEqual([tooLong.limbs, tooLong.frames]);
    // The panel names the riskiest three of this frame's, and counts the rest; a name selects its limb.
    const check = (await app.page.locator('.pose-checks').textContent())!.match(/^Check the flip of (.*?)(?: and (\d+) more)?$/);
    expect(check).not.toBeNull();
    const named = app.page.locator('.pose-checks button');
    expect(await named.count()).toBeGreaterThan(0);
    expect(await named.count()).toBeLessThanOrEqual(3);
    const first = Number(await named.first().getAttribute('data-segment'));
    await named.first().click();
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.pose.state.segment)).toBe(first);
    // The panel redraws on the next frame.
    const name = await named.first().textContent();
    await expect.poll(() => app.page.locator('.pose-selection').textContent()).toContain(`Limb ${name}`);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Solve sequence');
    await app.page.evaluate(() => window.__flipbook3d!.app.store.undo());
    expect(positionsOf(demo, await poseOf(3))).toEqual(demo.scene.skeleton.points.map((p) => p.rest));
  });

  /**
   * Expects `doc`'s posed drawings to hold the poses a whole sequence solve of it gives (here in
   * Node, with the options the app's worker uses); returns that solve's frames by drawing index.
   */
  function expectWholeSolve(doc: ProjectDocument) {
    const view = documentSkeleton(doc.scene.skeleton);
    const seq = documentSequence(doc, view);
    const full = solveAuto(makeProblem(view.skeleton, doc.scene.camera), seq.frames, { fps: seq.fps, ...bipedKnowledge(view.skeleton), rigidGroups: view.rigidGroups });
    seq.indices.forEach((i, k) => {
      const p = positionsOf(doc, doc.scene.poses[doc.frames[i].id]);
      full.frames[k].pose.positions.forEach((q, j) => expect(distance(q, p[j])).toBeLessThan(1e-9));
    });
    return Object.fromEntries(seq.indices.map((i, k) => [i, full.frames[k]]));
  }

  it('carries a flip made after a sequence solve through the frames around it: the solve runs again at once, reusing the last for that limb, and ends where a full solve with the flip does', async () => {
    await load(structuredClone(demo), 9);
    const { sk, segment } = names(demo);
    const solves = () => app.page.evaluate(() => window.__flipbook3d!.app.pose.solves);
    // What each solve hands the worker to reuse: the limbs solved again, or null for a full solve.
    await app.page.evaluate(() => {
      const w = window as unknown as { __reused: (number[] | null)[]; __post: typeof Worker.prototype.postMessage };
      w.__reused = [];
      w.__post = Worker.prototype.postMessage;
      Worker.prototype.postMessage = function (this: Worker, m: { reuse?: { segments: number[] } | null }, ...rest: unknown[]) {
        if (m && 'reuse' in m) w.__reused.push(m.reuse ? m.reuse.segments : null);
        return (w.__post as (...a: unknown[]) => void).call(this, m, ...rest);
      } as typeof Worker.prototype.postMessage;
    });
    const n = await solves();
    await app.page.evaluate(() => window.__flipbook3d!.app.pose.solveSequence());
    const before = await shown();
    const camera = cameraFrame(demo.scene.camera);
    // The most foreshortened arm or leg segment in this frame, where a flip moves the most.
    const limbs = [['leftHip', 'leftKnee'], ['leftKnee', 'leftAnkle'], ['leftShoulder', 'leftElbow'], ['leftElbow', 'leftWrist'], ['rightHip', 'rightKnee'], ['rightShoulder', 'rightElbow']].map(([a, b]) => segment(a, b));
    const depth = (q: number) => {
      const seg = sk.skeleton.segments[q];
      return Math.abs([0, 1, 2].reduce((sum, c) => sum + (before.positions[seg.b][c] - before.positions[seg.a][c]) * camera.forward[c], 0));
    };
    const s = limbs.reduce((best, x) => (depth(x) > depth(best) ? x : best));
    const seg = sk.skeleton.segments[s];
    const mid: PixelPoint = [(before.targets[seg.a]![0] + before.targets[seg.b]![0]) / 2, (before.targets[seg.a]![1] + before.targets[seg.b]![1]) / 2];
    await focus(mid);
    const m = await client(mid);
    await app.page.mouse.click(m.x, m.y);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.pose.state.segment)).toBe(s);
    await app.page.keyboard.press('r');
    await app.page.waitForFunction((k) => window.__flipbook3d!.app.pose.solves === k, n + 2, { timeout: 60_000 });
    const reused = await app.page.evaluate(() => {
      const w = window as unknown as { __reused: (number[] | null)[]; __post: typeof Worker.prototype.postMessage };
      Worker.prototype.postMessage = w.__post;
      return w.__reused;
    });
    expect(reused).toEqual([null, [s]]);
    const name = `${sk.skeleton.joints[seg.a].name}–${sk.skeleton.joints[seg.b].name}`;
    expect(await app.page.locator('.pose-message').textContent()).toMatch(new RegExp(`^Carried the flip of ${name} through frames 1–${demo.frames.length}\\. Solved ${demo.frames.length} frames\\.`));
    const doc = await documentOf(app.page);
    const flip = doc.scene.poses[doc.frames[9].id].flips[doc.scene.skeleton.segments[s].id];
    expect(flip).toBe(before.flips[s] === 'toward' ? 'away' : 'toward');
    expect((await shown()).flips[s]).toBe(flip);
    // A full solve of the flipped project, here in Node, lands on the same poses.
    expectWholeSolve(doc);
    // Undo takes back the re-solve, then the flip.
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe(`Carry the flip of ${name}`);
    await app.page.keyboard.press('Control+z');
    await settle(app.page);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe(`Flip ${name}`);
    // With the re-solve undone, a flip is just a flip: nothing solves the sequence behind the animator's back.
    await app.page.keyboard.press('r');
    expect(await app.page.evaluate(() => (window.__flipbook3d!.app.pose as unknown as { solver: { running: boolean } }).solver.running)).toBe(false);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe(`Flip ${name}`);
    expect(await solves()).toBe(n + 2);
  });

  it('carries a flip made while that re-solve runs once it ends: every flip held, the end a full solve with both', async () => {
    await load(structuredClone(demo), 9);
    const { segment } = names(demo);
    const s = segment('leftKnee', 'leftAnkle');
    const n = await app.page.evaluate(() => window.__flipbook3d!.app.pose.solves);
    await app.page.evaluate(() => window.__flipbook3d!.app.pose.solveSequence());
    // Two flips in one go, so the second certainly lands while the first one's re-solve runs.
    const sides = await app.page.evaluate((seg) => {
      const a = window.__flipbook3d!.app;
      a.pose.state = { ...a.pose.state, segment: seg, point: null };
      const flipped: string[] = [];
      for (const frame of [9, 12]) {
        a.session.set({ frame });
        a.pose.flipSelected();
        flipped.push(a.pose.display()!.pose.flips[seg]);
      }
      return flipped;
    }, s);
    await app.page.waitForFunction((k) => window.__flipbook3d!.app.pose.solves === k, n + 3, { timeout: 60_000 });
    expect(await app.page.locator('.pose-message').textContent()).toMatch(/^Carried what was flipped or pinned while solving\. Solved /);
    const doc = await documentOf(app.page);
    const sid = doc.scene.skeleton.segments[s].id;
    expect([9, 12].map((i) => doc.scene.poses[doc.frames[i].id].flips[sid])).toEqual(sides);
    const full = expectWholeSolve(doc);
    expect([9, 12].map((i) => full[i].pose.flips[s])).toEqual(sides);
  });

  it('carries a pin made after a sequence solve through the sequence: it is solved again, in full, with the pin', async () => {
    await load(structuredClone(demo), 9);
    const { joint } = names(demo);
    const knee = joint('leftKnee');
    const n = await app.page.evaluate(() => window.__flipbook3d!.app.pose.solves);
    await app.page.evaluate(() => window.__flipbook3d!.app.pose.solveSequence());
    const at = (await shown()).positions[knee];
    await app.page.evaluate((j) => {
      const p = window.__flipbook3d!.app.pose;
      p.state = { ...p.state, point: j, segment: null };
      p.pinSelected();
    }, knee);
    await app.page.waitForFunction((k) => window.__flipbook3d!.app.pose.solves === k, n + 2, { timeout: 60_000 });
    expect(await app.page.locator('.pose-message').textContent()).toMatch(new RegExp(`^Carried the pin of leftKnee through frames 1–${demo.frames.length}\\. Solved `));
    const doc = await documentOf(app.page);
    expect(doc.scene.poses[doc.frames[9].id].pins[doc.scene.skeleton.points[knee].id]).toEqual(at);
    expect(expectWholeSolve(doc)[9].pose.positions[knee]).toEqual(at);
  });

  it('counts as drawn too long only limbs the solved poses cannot reach: none on the demo, drawn exactly, whose solve meets every drawing', async () => {
    // The count came from the walk, before the refinement that fits the drawing: the demo was said
    // to have limbs drawn too long in frames its solve fits to a tenth of a pixel.
    await load(structuredClone(demo), 0);
    const n = await app.page.evaluate(() => window.__flipbook3d!.app.pose.solves);
    const message = await app.page.evaluate(() => window.__flipbook3d!.app.pose.solveSequence());
    await app.page.waitForFunction((k) => window.__flipbook3d!.app.pose.solves > k, n, { timeout: 60_000 });
    const out = await documentOf(app.page);
    for (const f of out.frames) {
      const pose = out.scene.poses[f.id];
      if (!pose) continue;
      const p = positionsOf(out, pose);
      for (const [j, pt] of out.scene.skeleton.points.entries()) {
        const t = pose.targets[pt.id];
        if (!t) continue;
        const q = sheetOf(p[j]);
        expect(Math.hypot(q[0] - t[0], q[1] - t[1])).toBeLessThan(0.1);
      }
    }
    expect(message).toMatch(/^Solved \d+ frames\./);
    expect(message).not.toContain('drawn too long');
  });

  it('cancels a sequence solve, leaving the project as it was', async () => {
    await load(structuredClone(demo), 0);
    const message = await app.page.evaluate(async () => {
      const a = window.__flipbook3d!.app;
      const done = a.pose.solveSequence();
      a.pose.cancelSolve();
      return done;
    });
    expect(message).toBe('Sequence solve cancelled; nothing changed.');
    // The last edit is still the project's loading, not a solve.
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('test');
    expect(await documentOf(app.page)).toEqual(demo);
  });

  it('keeps a drawing redrawn while the solve runs as the animator left it, and solves the rest', async () => {
    // Frame 1's stored pose nudged off its solution, so the solve visibly rewrites it.
    const nudged = structuredClone(demo);
    const firstPose = nudged.scene.poses[nudged.frames[0].id];
    for (const p of Object.values(firstPose.positions)) p[0] += 0.01;
    await load(nudged, 9);
    const { joint } = names(demo);
    const wrist = joint('leftWrist');
    // The worker's request is held until the drag is done, so the drag certainly lands mid-solve.
    await app.page.evaluate(() => {
      const w = window as unknown as { __release: () => void; __done: Promise<string> };
      const post = Worker.prototype.postMessage;
      Worker.prototype.postMessage = function (this: Worker, ...args: unknown[]) {
        Worker.prototype.postMessage = post;
        w.__release = () => (post as (...a: unknown[]) => void).apply(this, args);
      } as typeof Worker.prototype.postMessage;
      w.__done = window.__flipbook3d!.app.pose.solveSequence();
    });
    const before = await documentOf(app.page);
    const s = await shown();
    await focus(s.targets[wrist]!);
    const from = await client(s.targets[wrist]!);
    await drag(from, { x: from.x + 25, y: from.y - 15 });
    const dragged = await documentOf(app.page);
    const id = dragged.frames[9].id;
    expect(dragged.scene.poses[id]).not.toEqual(before.scene.poses[id]);
    const message = await app.page.evaluate(() => {
      const w = window as unknown as { __release: () => void; __done: Promise<string> };
      w.__release();
      return w.__done;
    });
    expect(message).toMatch(/^Solved 18 frames\. .* 1 drawing changed while solving kept its pose\.$/);
    // Its flips to check went with its pose: the message counts those the panel lists.
    const listed = await app.page.evaluate(() => [...(window.__flipbook3d!.app.pose as unknown as { notes(): Map<string, { uncertain: unknown[] }> }).notes().values()].reduce((n, f) => n + f.uncertain.length, 0));
    expect(message).toContain(listed ? `Solved 18 frames. ${listed} flip${listed === 1 ? '' : 's'} to check` : 'No flip to check');
    const after = await documentOf(app.page);
    expect(after.scene.poses[id]).toEqual(dragged.scene.poses[id]);
    // The others took the solve's poses: the nudged first frame, for one, moved.
    const first = after.frames[0].id;
    expect(after.scene.poses[first].positions).not.toEqual(firstPose.positions);
    expect(await app.page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Solve sequence');
  });

  it('shows a solve\'s flips to check only while the frame shows the solve\'s pose on the same skeleton: not after an undo or a skeleton edit', async () => {
    await load(structuredClone(demo), 9);
    await app.page.evaluate(() => window.__flipbook3d!.app.pose.solveSequence());
    const checks = app.page.locator('.pose-checks');
    await expect.poll(() => checks.textContent()).toMatch(/^Check the flip of /);
    // A new skeleton (as any skeleton edit makes) says nothing of the notes' limbs: they go, and come back with the undo.
    await app.page.evaluate(() => {
      const a = window.__flipbook3d!.app;
      a.store.apply('Edit skeleton', (d) => ({ ...d, scene: { ...d.scene, skeleton: { ...d.scene.skeleton } } }));
    });
    await expect.poll(() => checks.textContent()).toBe('');
    await app.page.keyboard.press('Control+z');
    await expect.poll(() => checks.textContent()).toMatch(/^Check the flip of /);
    // Undoing the solve takes its notes away with its poses, and its message with them.
    await app.page.keyboard.press('Control+z');
    await expect.poll(() => checks.textContent()).toBe('');
    expect(await app.page.locator('.pose-message').textContent()).toBe('Undid “Solve sequence”.');
    await app.page.keyboard.press('Control+Shift+z');
    expect(await app.page.locator('.pose-message').textContent()).toBe('Redid “Solve sequence”.');
    await expect.poll(() => checks.textContent()).toMatch(/^Check the flip of /);
  });

  it('makes inbetweens between two keys, eases them, retimes a key by dragging it on the timeline, and plays the 3D motion in every view', async () => {
    const { page } = app;
    await load(unposed(), 0);
    const { joint } = names(demo);
    const wrist = joint('leftWrist');
    const dragWrist = async (dx: number, dy: number) => {
      const s = await shown();
      await focus(s.targets[wrist]!);
      const from = await client(s.targets[wrist]!);
      await drag(from, { x: from.x + dx, y: from.y + dy });
    };
    await dragWrist(-10, 10);
    await page.evaluate(() => window.__flipbook3d!.app.session.set({ frame: 6 }));
    await dragWrist(60, -90);
    await page.getByRole('button', { name: 'Make inbetweens (Shift+K)' }).click();
    let doc = await documentOf(page);
    const key0 = positionsOf(doc, doc.scene.poses[doc.frames[0].id]);
    const key6 = positionsOf(doc, doc.scene.poses[doc.frames[6].id]);
    const along = (d: ProjectDocument, i: number) => distance(positionsOf(d, d.scene.poses[d.frames[i].id])[wrist], key0[wrist]) / distance(key6[wrist], key0[wrist]);
    for (let i = 1; i < 6; i++) {
      const e = doc.scene.poses[doc.frames[i].id];
      expect(e.key).toBe(false);
      expect(lengthsKept(doc, positionsOf(doc, e))).toBe(true);
      expect(along(doc, i)).toBeGreaterThan(along(doc, i - 1));
    }
    const linear = along(doc, 5);
    // Slow into key 6: the frame before it is further along.
    await page.evaluate(() => window.__flipbook3d!.app.session.set({ frame: 6 }));
    await settle(page);
    await page.locator('input[data-ease="easeIn"]').fill('1');
    await page.getByRole('button', { name: 'Make inbetweens (Shift+K)' }).click();
    doc = await documentOf(page);
    expect(doc.scene.poses[doc.frames[6].id].easeIn).toBe(1);
    expect(along(doc, 5)).toBeGreaterThan(linear + 0.02);

    // Retime: drag key 6's diamond two cells left, onto frame 4.
    const box = (await page.locator('.key-mark.key[data-frame="6"]').boundingBox())!;
    const c = { x: box.x + box.width / 2, y: box.y + box.height / 2 };
    await drag(c, { x: c.x - 2 * 104, y: c.y }, 8);
    doc = await documentOf(page);
    expect(doc.frames.flatMap((f, i) => (doc.scene.poses[f.id]?.key ? [i] : []))).toEqual([0, 4]);
    expect(positionsOf(doc, doc.scene.poses[doc.frames[4].id])).toEqual(key6);
    expect(doc.scene.poses[doc.frames[5].id]).toBeUndefined();
    expect(doc.scene.poses[doc.frames[3].id].key).toBe(false);
    expect(await page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Retime key');

    // Play in all four 3D views: the figure moves through the keys and inbetweens.
    await page.evaluate(() => {
      const a = window.__flipbook3d!.app;
      a.build.skel.set({ layout: '4' });
      a.session.set({ frame: 0, loop: true });
    });
    await rendered(page);
    const renders0 = await page.evaluate(() => window.__flipbook3d!.app.build.renders);
    // Every frame the player shows, recorded in the page as it happens (polling from here would miss most).
    await page.evaluate((w) => {
      const a = window.__flipbook3d!.app;
      const seen: [number, WorldPoint][] = [];
      (window as unknown as { __seen: typeof seen }).__seen = seen;
      a.session.subscribe((_, changed) => {
        if (changed.has('frame')) seen.push([a.session.state.frame, a.pose.display()!.pose.positions[w]]);
      });
    }, wrist);
    await page.keyboard.press('Enter');
    // SwiftShader draws four views slowly: wait for three frame changes rather than a fixed time.
    await page.waitForFunction(() => (window as unknown as { __seen: unknown[] }).__seen.length >= 3, null, { timeout: 30_000 });
    await page.keyboard.press('Enter');
    const seen = new Map(await page.evaluate(() => (window as unknown as { __seen: [number, WorldPoint][] }).__seen));
    expect(seen.size).toBeGreaterThanOrEqual(3);
    // Each frame shown in play carries its own pose: its key or stored inbetween, or after the last key that key's.
    for (const [i, w] of seen) {
      const e = doc.scene.poses[doc.frames[i].id] ?? doc.scene.poses[doc.frames[4].id];
      expect(distance(w, positionsOf(doc, e)[wrist])).toBeLessThan(1e-9);
    }
    expect(await page.evaluate(() => window.__flipbook3d!.app.build.visibleViewports.length)).toBe(4);
    expect(await page.evaluate(() => window.__flipbook3d!.app.build.renders)).toBeGreaterThan(renders0);
    // Every view draws the pose of the frame on show: each one's picture changes between key 0 and key 4.
    const pictures = async (frame: number) => {
      await page.evaluate((f) => window.__flipbook3d!.app.session.set({ frame: f }), frame);
      await rendered(page);
      return screenshotPixels(page);
    };
    const [a0, a4] = [await pictures(0), await pictures(4)];
    const rects = await page.evaluate(() => window.__flipbook3d!.app.build.visibleViewports.map((v) => v.element.getBoundingClientRect().toJSON() as DOMRect));
    for (const r of rects) {
      let changed = 0;
      for (let y = Math.ceil(r.top) + 30; y < r.bottom - 1; y += 2) {
        for (let x = Math.ceil(r.left) + 1; x < r.right - 1; x += 2) {
          const i = (y * a0.width + x) * 4;
          if (Math.abs(a0.data[i] - a4.data[i]) + Math.abs(a0.data[i + 1] - a4.data[i + 1]) + Math.abs(a0.data[i + 2] - a4.data[i + 2]) > 60) changed++;
        }
      }
      expect(changed).toBeGreaterThan(20);
    }
  });

  it('plays the 3D motion between screen frames in every view: sub-frame poses between the neighbouring keys, lengths exact, the costume riding them', async () => {
    const { page } = app;
    // The demo: 19 keys, each drawing held two screen frames at 24 fps. Start near the end so the loop wraps.
    await load(structuredClone(demo), 15);
    await page.evaluate(() => {
      const a = window.__flipbook3d!.app;
      a.build.skel.set({ layout: '4' });
      a.session.set({ loop: true });
    });
    await rendered(page);
    const renders0 = await page.evaluate(() => window.__flipbook3d!.app.build.renders);
    const riders = demo.scene.objects.filter((o) => o.parent?.kind === 'segment').map((o) => o.id);
    // Every display frame of playback as it happens: its time, what the 3D figure shows, and where the costume is.
    await page.evaluate((ids) => {
      const a = window.__flipbook3d!.app;
      const seen: { time: number; figure: WorldPoint[]; costume: { time: number; drawing: number; pose: WorldPoint[] }; worlds: number[][] }[] = [];
      (window as unknown as { __played: typeof seen }).__played = seen;
      a.player.subscribe((time) => {
        const last = a.costume.layer.last!;
        if (time !== null) seen.push({ time, figure: a.pose.figure.shown!, costume: { time: last.time, drawing: last.drawing, pose: last.pose }, worlds: ids.map((id) => a.costume.layer.nodeOf(id)!.matrix.toArray()) });
      });
    }, riders);
    await page.keyboard.press('Enter');
    // Until the loop has wrapped and three display frames fell between screen frames: on a loaded
    // machine SwiftShader's frames are slow and few, and can land near whole screen frames.
    await page.waitForFunction(() => {
      const s = (window as unknown as { __played: { time: number }[] }).__played;
      const between = s.filter((x) => x.time % 1 > 0.1 && x.time % 1 < 0.9).length;
      return s.length >= 8 && between >= 3 && s.some((x, i) => i > 0 && x.time < s[i - 1].time);
    }, null, { timeout: 60_000 });
    await page.keyboard.press('Enter');
    const played = await page.evaluate(() => (window as unknown as { __played: { time: number; figure: WorldPoint[]; costume: { time: number; drawing: number; pose: WorldPoint[] }; worlds: Mat4[] }[] }).__played);
    expect(await page.evaluate(() => window.__flipbook3d!.app.player.time)).toBeNull();
    expect(await page.evaluate(() => window.__flipbook3d!.app.build.renders)).toBeGreaterThan(renders0 + played.length / 2);
    expect(await page.evaluate(() => window.__flipbook3d!.app.build.visibleViewports.length)).toBe(4);

    const rig = poseRig(demo)!;
    const keys = poseKeys(rig, demo);
    const skeleton = rig.view.skeleton;
    const poseDistance = (p: WorldPoint[], q: WorldPoint[]) => p.reduce((sum, x, j) => sum + distance(x, q[j]), 0);
    const between = played.filter((p) => p.time % 1 > 0.1 && p.time % 1 < 0.9);
    expect(between.length).toBeGreaterThanOrEqual(3);
    for (const { time, figure, costume, worlds } of played) {
      expect(time).toBeGreaterThanOrEqual(0);
      expect(time).toBeLessThan(38);
      // Exactly the core's inbetween at playback's own time, every length kept.
      const expected = sampleInbetween(rig.rig, keys, time);
      figure.forEach((p, j) => expect(distance(p, expected[j])).toBeLessThan(1e-9));
      for (const seg of skeleton.segments) expect(Math.abs(distance(figure[seg.a], figure[seg.b]) - seg.length)).toBeLessThan(1e-9 * seg.length);
      // Between its two neighbouring keys: nearer to each than they are to each other, and
      // moved off the key it left (not held with its drawing).
      let k = 0;
      while (k + 1 < keys.length && keys[k + 1].time <= time) k++;
      if (k < keys.length - 1) {
        const [a, b] = [keys[k].positions, keys[k + 1].positions];
        expect(poseDistance(figure, a)).toBeLessThan(poseDistance(a, b));
        expect(poseDistance(figure, b)).toBeLessThan(poseDistance(a, b));
        if (time - keys[k].time > 0.1) expect(poseDistance(figure, a)).toBeGreaterThan(1e-3);
      }
      // The costume at the same time, on the drawing then on screen (exposures kept), riding the same pose:
      // each piece on a segment carries the segment's rest ends exactly onto its ends now.
      expect(costume.time).toBe(time);
      expect(costume.drawing).toBe(drawingAtTime(demo, Math.floor(time)));
      expect(costume.pose).toEqual(figure);
      riders.forEach((id, r) => {
        const o = demo.scene.objects.find((x) => x.id === id)!;
        const seg = skeleton.segments[rig.view.segmentOf.get((o.parent as { id: string }).id)!];
        const carry = mat4Multiply(worlds[r], mat4InvertAffine(localMatrix(o, time)));
        for (const j of [seg.a, seg.b]) expect(distance(mat4TransformPoint(carry, skeleton.joints[j].rest), figure[j])).toBeLessThan(1e-6);
      });
    }
  });

  it('selects a limb by the middle of its band however short it is drawn, and drops a drag on Ctrl+Z, undoing nothing else', async () => {
    const { page } = app;
    await load(demo, 4);
    const { sk } = names(demo);
    const s = await shown();
    // Zoomed out with the wheel until the figure is small on screen.
    const centre = await client(s.targets[0]!);
    await page.mouse.move(centre.x, centre.y);
    for (let i = 0; i < 3; i++) await page.mouse.wheel(0, 240);
    await settle(page);
    const zoom = (await placement(page)).zoom;
    // The shortest band on screen at least 10 px long, under two nodes' grabbing range: its
    // middle used to grab an end. (On a shorter one a press is within 4 px of a node, which wins.)
    const drawnLength = (i: number) => {
      const a = s.targets[sk.skeleton.segments[i].a], b = s.targets[sk.skeleton.segments[i].b];
      return a && b ? Math.hypot(b[0] - a[0], b[1] - a[1]) * zoom : Infinity;
    };
    const mid = (i: number): PixelPoint => {
      const a = s.targets[sk.skeleton.segments[i].a]!, b = s.targets[sk.skeleton.segments[i].b]!;
      return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
    };
    // …and with no other node drawn over its middle.
    const clear = (i: number) => s.targets.every((t) => !t || Math.hypot(t[0] - mid(i)[0], t[1] - mid(i)[1]) * zoom > 4);
    const shortest = sk.skeleton.segments.map((_, i) => i).filter((i) => drawnLength(i) >= 10 && clear(i)).sort((i, j) => drawnLength(i) - drawnLength(j))[0];
    expect(drawnLength(shortest)).toBeLessThan(22);
    const { a, b } = sk.skeleton.segments[shortest];
    const middle = await client(mid(shortest));
    await page.mouse.click(middle.x, middle.y);
    expect(await page.evaluate(() => window.__flipbook3d!.app.pose.state)).toMatchObject({ point: null, segment: shortest });
    // Its ends are still easy to grab: 7 px off a node, square to the band, takes the node (a
    // range shrunk with the band left 1.6 px at a new biped's ankles).
    const end = await client(s.targets[a]!);
    const other = await client(s.targets[b]!);
    const across = [-(other.y - end.y), other.x - end.x];
    const n = Math.hypot(across[0], across[1]);
    await page.mouse.click(end.x + (7 * across[0]) / n, end.y + (7 * across[1]) / n);
    expect(await page.evaluate(() => window.__flipbook3d!.app.pose.state)).toMatchObject({ point: a, segment: null });
    // A drag under way, then Ctrl+Z: the drag is gone and the edit before it stays.
    await page.keyboard.press('k');
    const before = await documentOf(page);
    const lastEdit = await page.evaluate(() => window.__flipbook3d!.app.store.undoLabel);
    const node = await client(s.targets[a]!);
    await drag(node, { x: node.x + 40, y: node.y + 30 }, 8, true);
    await page.keyboard.press('Control+z');
    await page.mouse.up();
    expect(await documentOf(page)).toEqual(before);
    expect(await page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe(lastEdit);
  });

  it('pins a joint in 3D for this frame with I: it stays put while the rest is dragged, and shows as pinned', async () => {
    const { page } = app;
    await load(unposed(), 0);
    const { joint } = names(demo);
    const hips = joint('hips');
    const before = await shown();
    await focus(before.targets[hips]!);
    const at = await client(before.targets[hips]!);
    await page.mouse.click(at.x, at.y);
    expect(await page.evaluate(() => window.__flipbook3d!.app.pose.state.point)).toBe(hips);
    await page.keyboard.press('i');
    const e = await poseOf(0);
    expect(e.pins[demo.scene.skeleton.points[hips].id]).toEqual(before.positions[hips]);
    await settle(page);
    expect(await page.locator('.pose-status').textContent()).toContain('Pinned: hips');
    const wrist = joint('leftWrist');
    const w = await client(before.targets[wrist]!);
    await drag(w, { x: w.x + 40, y: w.y - 40 });
    const after = await shown();
    expect(after.positions[hips]).toEqual(before.positions[hips]);
    expect(distance(after.positions[wrist], before.positions[wrist])).toBeGreaterThan(0.05);
    // Dragging the pinned node itself says how to unpin it and leaves it where it is.
    await page.mouse.move(at.x, at.y);
    await page.mouse.down();
    await page.waitForFunction(() => [...document.querySelectorAll('.toast-text')].some((t) => t.textContent?.includes('press I to unpin')));
    await page.mouse.move(at.x + 30, at.y, { steps: 5 });
    await page.mouse.up();
    expect((await shown()).positions[hips]).toEqual(before.positions[hips]);
    await page.keyboard.press('i');
    expect((await poseOf(0)).pins).toEqual({});
  });
  it('poses a node with one finger, pans with a finger elsewhere and never draws in pose mode; once a pen is used, fingers only navigate', async () => {
    // A fresh page: no pen has touched its sheet yet.
    await openApp(app);
    await load(structuredClone(demo), 9);
    const { page, cdp } = app;
    const { joint } = names(demo);
    const wrist = joint('leftWrist');
    const strokes = async () => (await documentOf(page)).frames[9].layers.rough.strokes.length;
    const before = await strokes();
    const touchDrag = async (from: { x: number; y: number }, dx: number, dy: number) => {
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: from.x, y: from.y }] });
      for (let i = 1; i <= 6; i++) await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: from.x + (i * dx) / 6, y: from.y + (i * dy) / 6 }] });
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
      await settle(page);
    };
    const s = await shown();
    await focus(s.targets[wrist]!);
    const node = await client(s.targets[wrist]!);
    await touchDrag(node, 30, -20);
    expect(await page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Pose leftWrist');
    const moved = (await shown()).targets[wrist]!;
    const at = await client(moved);
    expect(Math.hypot(at.x - node.x - 30, at.y - node.y + 20)).toBeLessThan(2);
    // Off the nodes a finger pans the sheet.
    const view = (await sessionOf(page)).view;
    await touchDrag({ x: node.x + 150, y: node.y + 150 }, 40, 10);
    const panned = (await sessionOf(page)).view;
    expect([panned.panX - view.panX, panned.panY - view.panY]).toEqual([expect.closeTo(40, 0), expect.closeTo(10, 0)]);
    expect(await strokes()).toBe(before);
    // A pen on the sheet (here a pen press on a node, which poses) leaves fingers to navigate: a finger on a node pans.
    const p = await client((await shown()).targets[wrist]!);
    await penStroke(cdp, [{ x: p.x, y: p.y, pressure: 0.5 }, { x: p.x + 5, y: p.y, pressure: 0.5 }]);
    const posed = await documentOf(page);
    const v2 = (await sessionOf(page)).view;
    await touchDrag(await client((await shown()).targets[wrist]!), 20, 0);
    expect((await documentOf(page)).scene.poses).toEqual(posed.scene.poses);
    expect((await sessionOf(page)).view.panX - v2.panX).toBeCloseTo(20, 0);
    expect(await strokes()).toBe(before);
  });
});
