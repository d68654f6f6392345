import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { cameraFrame, distance, documentSkeleton, projectPoint, type PixelPoint, type ProjectDocument, type WorldPoint } from '@flipbook3d/core';
import { meanColour, openApp, screenshotPixels, settle, startApp, type AppHarness, type Pixels } from './browser.ts';
import { documentOf, placement, toClient } from './sheet.ts';
import { rendered } from './viewport.ts';

let app: AppHarness;
let demo: ProjectDocument;

beforeAll(async () => {
  app = await startApp();
  await openApp(app);
  demo = await documentOf(app.page);
});
afterAll(async () => {
  await app?.close();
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

const view = documentSkeleton(structuredClone({ points: [], segments: [] }));
void view;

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
  });
});
