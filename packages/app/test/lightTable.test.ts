import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { strokeWidth } from '../src/drawing/strokeOutline.ts';
import { darkRun, line, openApp, penStroke, screenshotPixels, settle, startApp, type AppHarness, type Pixels } from './browser.ts';
import { documentOf, placement, sessionOf, setSession, toClient } from './sheet.ts';

let app: AppHarness;

beforeAll(async () => {
  app = await startApp();
  await openApp(app);
});
afterAll(async () => {
  await app?.close();
});

/** Pixels inside the sheet's on-screen rectangle that match `test`. */
async function countInSheet(p: Pixels, test: (r: number, g: number, b: number) => boolean): Promise<number> {
  const pl = await placement(app.page);
  const doc = await documentOf(app.page);
  const x0 = Math.max(0, Math.ceil(pl.left));
  const y0 = Math.max(0, Math.ceil(pl.top));
  const x1 = Math.min(p.width - 1, Math.floor(pl.left + doc.scene.camera.width * pl.zoom));
  const y1 = Math.min(p.height - 1, Math.floor(pl.top + doc.scene.camera.height * pl.zoom));
  let n = 0;
  for (let y = y0; y <= y1; y++) {
    for (let x = x0; x <= x1; x++) {
      const i = (y * p.width + x) * 4;
      if (test(p.data[i], p.data[i + 1], p.data[i + 2])) n++;
    }
  }
  return n;
}
const dark = (r: number, g: number, b: number) => r < 90 && g < 90 && b < 90;
const reddish = (r: number, g: number, b: number) => r > g + 50 && r > b + 50;
const bluish = (r: number, g: number, b: number) => b > r + 40 && b > g + 10;

describe('the light table in Chromium', () => {
  it('opens the demo jump on a first visit and shows its drawing', async () => {
    const doc = await documentOf(app.page);
    expect(doc.name).toBe('Jump (demo)');
    expect(doc.frames.length).toBe(19);
    expect(await app.page.evaluate(() => window.__flipbook3d!.restored)).toBe(false);
    const shot = await screenshotPixels(app.page, 'test-output/demo.png');
    // The stick figure's ink: a few hundred dark pixels on the sheet, not a blank page.
    expect(await countInSheet(shot, dark)).toBeGreaterThan(300);
  });

  it('records pen strokes with their pressure and draws harder presses wider', async () => {
    const { page, cdp } = app;
    await page.keyboard.press('n');
    await setSession(page, { onion: { enabled: false, before: 2, after: 1, opacity: 0.35, beforeColor: '#e0483e', afterColor: '#2e86de' }, size: 12, showScene: false });
    await setSession(page, { view: { zoom: 1, panX: -200, panY: -100 } });
    await settle(page);
    const frame = (await sessionOf(page)).frame;
    expect(frame).toBe(1);
    const pl = await placement(page);
    const a = toClient(pl, 400, 250);
    const b = toClient(pl, 800, 250);
    await penStroke(cdp, line(a.x, a.y, b.x, b.y, 40, () => 0.15));
    const c = toClient(pl, 400, 400);
    const d = toClient(pl, 800, 400);
    await penStroke(cdp, line(c.x, c.y, d.x, d.y, 40, () => 0.9));
    const e = toClient(pl, 400, 550);
    const f = toClient(pl, 800, 550);
    await penStroke(cdp, line(e.x, e.y, f.x, f.y, 40, (u) => 0.1 + 0.8 * u));
    await settle(page);

    const strokes = (await documentOf(page)).frames[frame].layers.rough.strokes;
    expect(strokes.length).toBe(3);
    const [light, heavy, ramp] = strokes;
    for (const s of strokes) {
      expect(s.size).toBe(12);
      expect(s.points.length).toBeGreaterThanOrEqual(30);
      expect(s.points[0][0]).toBeCloseTo(400, 0);
      expect(s.points.at(-1)![0]).toBeCloseTo(800, 0);
      // Times run forward from 0 ms.
      expect(s.points[0][3]).toBe(0);
      for (let i = 1; i < s.points.length; i++) expect(s.points[i][3]).toBeGreaterThanOrEqual(s.points[i - 1][3]);
    }
    for (const p of light.points) expect(p[2]).toBeCloseTo(0.15, 2);
    for (const p of heavy.points) expect(p[2]).toBeCloseTo(0.9, 2);
    for (const p of light.points) expect(p[1]).toBeCloseTo(250, 0);
    const rampPressures = ramp.points.map((p) => p[2]);
    expect(rampPressures[0]).toBeLessThan(0.2);
    expect(rampPressures.at(-1)!).toBeGreaterThan(0.8);
    for (let i = 1; i < rampPressures.length; i++) expect(rampPressures[i]).toBeGreaterThanOrEqual(rampPressures[i - 1]);

    // On screen (zoom 1: one sheet pixel per CSS pixel), the lines are as wide as the outline says.
    const shot = await screenshotPixels(page, 'test-output/pressure.png');
    const mid = toClient(pl, 600, 0).x;
    const run = (y: number) => darkRun(shot, mid, Math.round(toClient(pl, 0, y - 20).y), Math.round(toClient(pl, 0, y + 20).y));
    expect(Math.abs(run(250) - strokeWidth(12, 0.15))).toBeLessThanOrEqual(2.5);
    expect(Math.abs(run(400) - strokeWidth(12, 0.9))).toBeLessThanOrEqual(2.5);
    expect(run(400)).toBeGreaterThan(run(250) * 2);
    const rampStart = darkRun(shot, toClient(pl, 450, 0).x, Math.round(toClient(pl, 0, 530).y), Math.round(toClient(pl, 0, 570).y));
    const rampEnd = darkRun(shot, toClient(pl, 750, 0).x, Math.round(toClient(pl, 0, 530).y), Math.round(toClient(pl, 0, 570).y));
    expect(rampEnd).toBeGreaterThan(rampStart + 5);
  });

  it('undoes and redoes drawing, and undoes a new frame', async () => {
    const { page } = app;
    const count = async () => (await documentOf(page)).frames[1].layers.rough.strokes.length;
    expect(await count()).toBe(3);
    await page.keyboard.press('Control+z');
    expect(await count()).toBe(2);
    await page.keyboard.press('Control+z');
    expect(await count()).toBe(1);
    await page.keyboard.press('Control+Shift+z');
    expect(await count()).toBe(2);
    await page.keyboard.press('Control+y');
    expect(await count()).toBe(3);
    await page.keyboard.press('Control+z');
    await page.keyboard.press('Control+z');
    await page.keyboard.press('Control+z');
    expect(await count()).toBe(0);
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).frames.length).toBe(19);
    for (let i = 0; i < 4; i++) await page.keyboard.press('Control+Shift+z');
    expect((await documentOf(page)).frames.length).toBe(20);
    expect(await count()).toBe(3);
  });

  it('erases across a stroke, splitting it in two, as one undo step', async () => {
    const { page, cdp } = app;
    await page.keyboard.press('e');
    const pl = await placement(page);
    const top = toClient(pl, 600, 200);
    const bottom = toClient(pl, 600, 300);
    await penStroke(cdp, line(top.x, top.y, bottom.x, bottom.y, 10, () => 0.5));
    const strokes = (await documentOf(page)).frames[1].layers.rough.strokes;
    expect(strokes.length).toBe(4);
    const pieces = strokes.filter((s) => s.points.every((p) => Math.abs(p[1] - 250) < 1));
    expect(pieces.length).toBe(2);
    expect(Math.max(...pieces[0].points.map((p) => p[0]))).toBeLessThan(600);
    expect(Math.min(...pieces[1].points.map((p) => p[0]))).toBeGreaterThan(600);
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).frames[1].layers.rough.strokes.length).toBe(3);
    await page.keyboard.press('b');
  });

  it('selects a stroke by clicking it and deletes it', async () => {
    const { page } = app;
    await page.keyboard.press('v');
    const pl = await placement(page);
    const p = toClient(pl, 600, 400);
    await page.mouse.click(p.x, p.y);
    const heavyId = (await documentOf(page)).frames[1].layers.rough.strokes[1].id;
    expect((await sessionOf(page)).selection).toEqual([heavyId]);
    await page.keyboard.press('Delete');
    const ids = (await documentOf(page)).frames[1].layers.rough.strokes.map((s) => s.id);
    expect(ids).not.toContain(heavyId);
    expect(ids.length).toBe(2);
    await page.keyboard.press('Control+z');
    await page.keyboard.press('b');
  });

  it('refuses to draw on a locked layer and says why', async () => {
    const { page, cdp } = app;
    await page.click('[data-layer=rough] [aria-label="Lock Rough"]');
    const pl = await placement(page);
    const a = toClient(pl, 400, 700);
    const b = toClient(pl, 700, 700);
    await penStroke(cdp, line(a.x, a.y, b.x, b.y, 10, () => 0.5));
    expect((await documentOf(page)).frames[1].layers.rough.strokes.length).toBe(3);
    await expect.poll(() => page.locator('.toast').last().textContent()).toContain('rough layer is locked');
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).layerSettings.rough.locked).toBe(false);
  });

  it('flips frames with the keys and scans while a key is held', async () => {
    const { page } = app;
    await page.keyboard.press('Home');
    expect((await sessionOf(page)).frame).toBe(0);
    await page.keyboard.press('.');
    expect((await sessionOf(page)).frame).toBe(1);
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    expect((await sessionOf(page)).frame).toBe(3);
    await page.keyboard.press(',');
    expect((await sessionOf(page)).frame).toBe(2);
    await page.keyboard.press('End');
    expect((await sessionOf(page)).frame).toBe(19);
    await page.keyboard.press('Home');
    await page.keyboard.down('ArrowRight');
    await expect.poll(async () => (await sessionOf(page)).frame, { timeout: 10_000 }).toBeGreaterThan(4);
    await page.keyboard.up('ArrowRight');
    const stopped = (await sessionOf(page)).frame;
    await settle(page);
    await settle(page);
    expect((await sessionOf(page)).frame).toBe(stopped);
  });

  it('shows the neighbours in onion-skin colours, and hides them with O', async () => {
    const { page } = app;
    await setSession(page, {
      frame: 7,
      onion: { enabled: true, before: 2, after: 2, opacity: 0.5, beforeColor: '#e0483e', afterColor: '#2e86de' },
    });
    await page.keyboard.press('0');
    await settle(page);
    const on = await screenshotPixels(page, 'test-output/onion.png');
    const redOn = await countInSheet(on, reddish);
    const blueOn = await countInSheet(on, bluish);
    expect(redOn).toBeGreaterThan(100);
    expect(blueOn).toBeGreaterThan(100);
    await page.keyboard.press('o');
    await settle(page);
    const off = await screenshotPixels(page, 'test-output/onion-off.png');
    expect(await countInSheet(off, reddish)).toBeLessThan(redOn / 20);
    expect(await countInSheet(off, bluish)).toBeLessThan(blueOn / 20);
    // The current drawing itself is still there.
    expect(await countInSheet(off, dark)).toBeGreaterThan(300);
  });

  it('lists the shortcuts in the help panel', async () => {
    const { page } = app;
    await page.keyboard.press('?');
    await expect.poll(() => page.locator('.help').isVisible()).toBe(true);
    const text = await page.locator('.help').textContent();
    for (const s of ['Previous drawing', 'Onion skin on / off', 'Undo', 'Duplicate frame', 'Eraser']) expect(text).toContain(s);
    await page.keyboard.press('Escape');
    await expect.poll(() => page.locator('.help').isVisible()).toBe(false);
  });
});
