import { beforeAll, describe, expect, it } from 'vitest';
import { strokeWidth } from '../src/drawing/strokeOutline.ts';
import { bluish, countInRect, dark, darkRun, line, penStroke, reddish, screenshotPixels, settle, useApp, type Pixels } from './browser.ts';
import { documentOf, placement, sessionOf, setSession, toClient, useLightTable } from './sheet.ts';
import { clipDrawings, recordClip } from './videoClip.ts';

const app = useApp();

beforeAll(async () => {
  await useLightTable(app.page);
});

/** Pixels inside the sheet's on-screen rectangle that match `test`. */
async function countInSheet(p: Pixels, test: (r: number, g: number, b: number) => boolean): Promise<number> {
  const pl = await placement(app.page);
  const cam = (await documentOf(app.page)).scene.camera;
  return countInRect(p, { left: pl.left, top: pl.top, width: cam.width * pl.zoom, height: cam.height * pl.zoom }, test);
}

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
    await penStroke(cdp, line(a.x, a.y, b.x, b.y, 24, () => 0.15));
    const c = toClient(pl, 400, 400);
    const d = toClient(pl, 800, 400);
    await penStroke(cdp, line(c.x, c.y, d.x, d.y, 24, () => 0.9));
    const e = toClient(pl, 400, 550);
    const f = toClient(pl, 800, 550);
    await penStroke(cdp, line(e.x, e.y, f.x, f.y, 24, (u) => 0.1 + 0.8 * u));
    await settle(page);

    const strokes = (await documentOf(page)).frames[frame].layers.rough.strokes;
    expect(strokes.length).toBe(3);
    const [light, heavy, ramp] = strokes;
    for (const s of strokes) {
      expect(s.size).toBe(12);
      // Every sample arrives (pen down + 24 moves): the moves reach the page in bursts, so this
      // only holds because the app reads each pointermove's coalesced events.
      expect(s.points.length).toBe(25);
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

  it('cuts a long two-sample stroke where the pen eraser crosses between its samples', async () => {
    const { page, cdp } = app;
    const pl = await placement(page);
    const a = toClient(pl, 300, 700);
    const b = toClient(pl, 900, 700);
    await penStroke(cdp, line(a.x, a.y, b.x, b.y, 1, (u) => 0.2 + 0.6 * u));
    const long = (await documentOf(page)).frames[1].layers.rough.strokes.at(-1)!;
    expect(long.points.map((p) => p[0])).toEqual([300, 900]);
    // CDP has no eraser end to send, so the pen erases with the eraser tool (E).
    await page.keyboard.press('e');
    const top = toClient(pl, 600, 650);
    const bottom = toClient(pl, 600, 750);
    await penStroke(cdp, line(top.x, top.y, bottom.x, bottom.y, 4, () => 0.5));
    await page.keyboard.press('b');
    const strokes = (await documentOf(page)).frames[1].layers.rough.strokes;
    expect(strokes.length).toBe(5);
    const [left, right] = strokes.slice(-2);
    const radius = (await sessionOf(page)).eraserSize / 2 / pl.zoom;
    const [p0, p1] = long.points;
    expect(left.points[0]).toEqual(p0);
    expect(right.points.at(-1)).toEqual(p1);
    expect(left.points.length).toBe(2);
    expect(right.points.length).toBe(2);
    for (const [cut, x] of [[left.points[1], 600 - radius], [right.points[0], 600 + radius]] as const) {
      expect(cut[0]).toBeCloseTo(x, 0);
      // On the line, with pressure and time interpolated along it to the cut.
      const u = (cut[0] - p0[0]) / (p1[0] - p0[0]);
      expect(cut[1]).toBeCloseTo(p0[1] + (p1[1] - p0[1]) * u, 9);
      expect(cut[2]).toBeCloseTo(p0[2] + (p1[2] - p0[2]) * u, 9);
      expect(cut[3]).toBeCloseTo(p0[3] + (p1[3] - p0[3]) * u, 9);
    }
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).frames[1].layers.rough.strokes.at(-1)).toEqual(long);
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).frames[1].layers.rough.strokes.length).toBe(3);
  });

  it('erases along every sample of a fast eraser sweep, not just one point per frame', async () => {
    const { page, cdp } = app;
    const pl = await placement(page);
    const a = toClient(pl, 300, 150);
    const b = toClient(pl, 900, 150);
    await penStroke(cdp, line(a.x, a.y, b.x, b.y, 1, () => 0.5));
    const count = (await documentOf(page)).frames[1].layers.rough.strokes.length;
    await page.keyboard.press('e');
    // Down through the line and back up in one burst: the samples arrive coalesced, and the
    // event they come in ends where the sweep began, above the line.
    const sweep = [110, 130, 150, 170, 190, 170, 150, 130, 110].map((y) => ({ ...toClient(pl, 600, y), pressure: 0.5 }));
    await penStroke(cdp, sweep);
    await page.keyboard.press('b');
    const strokes = (await documentOf(page)).frames[1].layers.rough.strokes;
    expect(strokes.length).toBe(count + 1);
    await page.keyboard.press('Control+z');
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).frames[1].layers.rough.strokes.length).toBe(count - 1);
  });

  it('sets the pen size by dragging its upright slider with the mouse', async () => {
    const { page } = app;
    const before = (await sessionOf(page)).size;
    const r = (await page.locator('input[data-bind=size]').boundingBox())!;
    expect(r.height).toBeGreaterThan(r.width * 3);
    const x = r.x + r.width / 2;
    const mid = r.y + r.height / 2;
    await page.mouse.move(x, mid);
    await page.mouse.down();
    await page.mouse.move(x, r.y - 30, { steps: 4 });
    await page.mouse.up();
    expect((await sessionOf(page)).size).toBe(40);
    await page.mouse.move(x, mid);
    await page.mouse.down();
    await page.mouse.move(x, r.y + r.height + 30, { steps: 4 });
    await page.mouse.up();
    expect((await sessionOf(page)).size).toBe(1);
    await setSession(page, { size: before });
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

  it('duplicates, holds, moves and deletes frames from the keyboard, each undoable', async () => {
    const { page } = app;
    await setSession(page, { frame: 2 });
    const ids = async () => (await documentOf(page)).frames.map((f) => f.id);
    const start = await ids();
    await page.keyboard.press('d');
    let now = await ids();
    expect(now.length).toBe(start.length + 1);
    expect((await sessionOf(page)).frame).toBe(3);
    const copy = now[3];
    expect((await documentOf(page)).frames[3].layers).toEqual((await documentOf(page)).frames[2].layers);
    await page.keyboard.press('h');
    expect((await documentOf(page)).frames[3].hold).toBe(3);
    await page.keyboard.press('Alt+ArrowRight');
    now = await ids();
    expect(now.indexOf(copy)).toBe(4);
    expect((await sessionOf(page)).frame).toBe(4);
    await page.keyboard.press('Shift+Delete');
    expect(await ids()).toEqual(start);
    for (let i = 0; i < 3; i++) await page.keyboard.press('Control+z');
    expect((await ids()).indexOf(copy)).toBe(3);
    await page.keyboard.press('Control+z');
    expect(await ids()).toEqual(start);
  });

  it('plays at the scene frame rate and stops with Enter', async () => {
    const { page } = app;
    await page.keyboard.press('Home');
    await page.keyboard.press('Enter');
    expect((await sessionOf(page)).playing).toBe(true);
    await expect.poll(async () => (await sessionOf(page)).frame, { timeout: 10_000 }).toBeGreaterThan(2);
    await page.keyboard.press('Enter');
    const s = await sessionOf(page);
    expect(s.playing).toBe(false);
    await settle(page);
    await settle(page);
    expect((await sessionOf(page)).frame).toBe(s.frame);
    // Putting the pen down during playback stops it, and the stroke lands on the frame it began on.
    await page.keyboard.press('Enter');
    await expect.poll(async () => (await sessionOf(page)).frame, { timeout: 10_000 }).not.toBe(s.frame);
    const before = await documentOf(page);
    await drawStroke();
    const after = await sessionOf(page);
    expect(after.playing).toBe(false);
    const doc = await documentOf(page);
    expect(doc.frames[after.frame].layers.rough.strokes.length).toBe(before.frames[after.frame].layers.rough.strokes.length + 1);
    await page.keyboard.press('Control+z');
  });

  it('ignores a palm resting on the screen while the pen draws', async () => {
    const { page, cdp } = app;
    await page.keyboard.press('n');
    const frame = (await sessionOf(page)).frame;
    const pl = await placement(page);
    const pen = line(toClient(pl, 300, 300).x, toClient(pl, 300, 300).y, toClient(pl, 900, 300).x, toClient(pl, 900, 300).y, 12, () => 0.5);
    const palm = toClient(pl, 800, 800);
    const view = (await sessionOf(page)).view;
    const base = { pointerType: 'pen' as const };
    await cdp.send('Input.dispatchMouseEvent', { type: 'mousePressed', x: pen[0].x, y: pen[0].y, button: 'left', buttons: 1, clickCount: 1, force: 0.5, ...base });
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: palm.x, y: palm.y }] });
    for (const [i, p] of pen.slice(1).entries()) {
      await cdp.send('Input.dispatchMouseEvent', { type: 'mouseMoved', x: p.x, y: p.y, button: 'left', buttons: 1, force: 0.5, ...base });
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: palm.x + i * 9, y: palm.y - i * 5 }] });
    }
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    const last = pen[pen.length - 1];
    await cdp.send('Input.dispatchMouseEvent', { type: 'mouseReleased', x: last.x, y: last.y, button: 'left', buttons: 0, clickCount: 1, ...base });
    const strokes = (await documentOf(page)).frames[frame].layers.rough.strokes;
    expect(strokes.length).toBe(1);
    for (const p of strokes[0].points) expect(p[1]).toBeCloseTo(300, 0);
    // The palm neither drew nor panned.
    expect((await sessionOf(page)).view).toEqual(view);
  });

  it('pans with a finger once a pen has been used, instead of drawing', async () => {
    const { page, cdp } = app;
    const frame = (await sessionOf(page)).frame;
    const before = (await sessionOf(page)).view;
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: 500, y: 400 }] });
    for (let i = 1; i <= 5; i++) await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: 500 + i * 10, y: 400 + i * 4 }] });
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    expect((await documentOf(page)).frames[frame].layers.rough.strokes.length).toBe(1);
    const after = (await sessionOf(page)).view;
    expect(after.panX - before.panX).toBeCloseTo(50, 0);
    expect(after.panY - before.panY).toBeCloseTo(20, 0);
    expect(after.zoom).toBe(before.zoom);
  });

  it('zooms with two fingers about their midpoint, and with the wheel about the pointer', async () => {
    const { page, cdp } = app;
    const before = await placement(page);
    const sheetAt = (p: { left: number; top: number; zoom: number }, x: number, y: number) => [(x - p.left) / p.zoom, (y - p.top) / p.zoom];
    const centre = sheetAt(before, 500, 400);
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x: 450, y: 400, id: 1 }, { x: 550, y: 400, id: 2 }] });
    for (let i = 1; i <= 5; i++) {
      await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [{ x: 450 - i * 10, y: 400, id: 1 }, { x: 550 + i * 10, y: 400, id: 2 }] });
    }
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
    const pinched = await placement(page);
    expect(pinched.zoom / before.zoom).toBeCloseTo(2, 2);
    const [cx, cy] = sheetAt(pinched, 500, 400);
    expect(cx).toBeCloseTo(centre[0], 0);
    expect(cy).toBeCloseTo(centre[1], 0);
    // A mouse wheel notch zooms out about the pointer: the sheet point under it stays put.
    await page.mouse.move(300, 300);
    const under = sheetAt(pinched, 300, 300);
    await page.mouse.wheel(0, 100);
    await expect.poll(async () => (await placement(page)).zoom).toBeLessThan(pinched.zoom);
    const wheeled = await placement(page);
    const [wx, wy] = sheetAt(wheeled, 300, 300);
    expect(wx).toBeCloseTo(under[0], 0);
    expect(wy).toBeCloseTo(under[1], 0);
    await page.keyboard.press('0');
  });

  it('scrubs by dragging along the frame strip, and Alt+drag moves a frame', async () => {
    const { page } = app;
    const cell = async (i: number) => {
      const box = await page.evaluate((i) => {
        const strip = document.querySelector('.frame-strip')!.getBoundingClientRect();
        return { x: strip.left + 8 + i * 104 + 48, y: strip.top + 40 };
      }, i);
      return box;
    };
    await page.evaluate(() => (document.querySelector('.frame-strip')!.scrollLeft = 0));
    const a = await cell(0);
    const b = await cell(5);
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    const seen: number[] = [];
    for (let k = 1; k <= 5; k++) {
      await page.mouse.move(a.x + ((b.x - a.x) * k) / 5, a.y);
      seen.push((await sessionOf(page)).frame);
    }
    await page.mouse.up();
    expect(seen).toEqual([1, 2, 3, 4, 5]);
    const ids = (await documentOf(page)).frames.map((f) => f.id);
    await page.keyboard.down('Alt');
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    await page.mouse.move((a.x + b.x) / 2, a.y);
    await page.mouse.move(b.x, b.y);
    await page.mouse.up();
    await page.keyboard.up('Alt');
    const moved = (await documentOf(page)).frames.map((f) => f.id);
    expect(moved[5]).toBe(ids[0]);
    expect(moved.slice(0, 5)).toEqual(ids.slice(1, 6));
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).frames.map((f) => f.id)).toEqual(ids);
  });

  it('shows an image-sequence reference under the drawings, one image per screen frame', async () => {
    const { page } = app;
    await page.keyboard.press('0');
    // Three solid images dropped on the window, as a user dragging a numbered sequence in.
    await page.evaluate(async () => {
      const dt = new DataTransfer();
      for (const [i, colour] of ['#ff0000', '#00c000', '#0000ff'].entries()) {
        const c = new OffscreenCanvas(64, 36);
        const ctx = c.getContext('2d')!;
        ctx.fillStyle = colour;
        ctx.fillRect(0, 0, 64, 36);
        dt.items.add(new File([await c.convertToBlob({ type: 'image/png' })], `ref_${i + 1}.png`, { type: 'image/png' }));
      }
      document.querySelector('.app')!.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    });
    await expect.poll(async () => (await documentOf(page)).reference?.name).toBe('ref_1.png (+2)');
    const colourAt = async (frame: number) => {
      await setSession(page, { frame });
      await settle(page);
      const pl = await placement(page);
      const shot = await screenshotPixels(page);
      const p = toClient(pl, 60, 60);
      const i = (Math.round(p.y) * shot.width + Math.round(p.x)) * 4;
      return [shot.data[i], shot.data[i + 1], shot.data[i + 2]];
    };
    // Frame 1 is screen frame 0 (image 1, red at half opacity over the paper).
    const [r0, g0, b0] = await colourAt(0);
    expect(r0).toBeGreaterThan(200);
    expect(g0).toBeLessThan(150);
    expect(b0).toBeLessThan(150);
    // Frame 2 starts at screen frame 2 (the demo is on twos): image 3, blue.
    const [r1, g1, b1] = await colourAt(1);
    expect(b1).toBeGreaterThan(200);
    expect(r1).toBeLessThan(150);
    expect(g1).toBeLessThan(150);
    // Past the footage there is only paper.
    const [r9, g9, b9] = await colourAt(9);
    expect(Math.min(r9, g9, b9)).toBeGreaterThan(230);
  });

  it('shows a video reference frame by frame', async () => {
    const { page } = app;
    // A real WebM recorded in the page (see recordClip), dropped on the window.
    const timing = await page.evaluate(recordClip, { mimeType: 'video/webm', name: 'take1.webm' });
    await expect.poll(async () => (await documentOf(page)).reference?.kind, { timeout: 10_000 }).toBe('video');
    /** Red minus blue on an empty spot of the sheet, once the seek for `frame` has landed there. */
    const redMinusBlue = async (frame: number, want: 'red' | 'blue') => {
      await setSession(page, { frame });
      let diff = 0;
      // A seek lands asynchronously (the old picture stays up meanwhile), so wait for the change.
      await expect
        .poll(
          async () => {
            const pl = await placement(page);
            const shot = await screenshotPixels(page);
            const p = toClient(pl, 60, 60);
            const i = (Math.round(p.y) * shot.width + Math.round(p.x)) * 4;
            diff = shot.data[i] - shot.data[i + 2];
            return want === 'red' ? diff : -diff;
          },
          { timeout: 10_000 },
        )
        .toBeGreaterThan(80);
      return diff;
    };
    const duration = await page.evaluate(() => window.__flipbook3d!.app.reference.frameCount(24) / 24);
    const { switchAt, red: redDrawing, blue: blueDrawing } = clipDrawings(duration, timing.blueSeconds);
    expect(switchAt, 'the recording kept too little of its red part').toBeGreaterThan(0.3);
    expect(blueDrawing, 'the recording is longer than the demo').toBeLessThan(19);
    expect(await redMinusBlue(redDrawing, 'red')).toBeGreaterThan(80);
    expect(await redMinusBlue(blueDrawing, 'blue')).toBeLessThan(-80);
    // And back again: seeking backwards works too.
    expect(await redMinusBlue(redDrawing, 'red')).toBeGreaterThan(80);
    // Undo brings back the image sequence this video replaced, and its pictures: the browser kept
    // only the last footage imported, so the project named one it could no longer show.
    await page.keyboard.press('Control+z');
    await expect.poll(() => page.evaluate(() => window.__flipbook3d!.app.reference.loaded)).toBe('ref_1.png (+2)');
    await page.keyboard.press('Control+Shift+z');
    await expect.poll(() => page.evaluate(() => window.__flipbook3d!.app.reference.loaded)).toBe('take1.webm');
  });

  it('keeps a 1,000-frame project light: few strip cells, culled strokes, one frame per autosave', async () => {
    const { page } = app;
    // Core as the dev server serves it to the app (a string, so Vitest leaves the import alone).
    await page.evaluate("import('/@id/@flipbook3d/core').then((m) => { window.__core = m; })");
    await page.evaluate(() => {
      const app = window.__flipbook3d!.app;
      const core = (window as unknown as { __core: typeof import('@flipbook3d/core') }).__core;
      // A fresh project: no skeleton, poses or keys tied to the demo's frames.
      const base = core.newDocument('big');
      // 1,000 drawings of 50 strokes in a 10 x 5 grid across the sheet.
      const frames = Array.from({ length: 1000 }, (_, f) => ({
        id: `big${f}`,
        hold: 1,
        layers: {
          rough: { strokes: [] },
          clean: {
            strokes: Array.from({ length: 50 }, (_, k) => {
              const x = 100 + (k % 10) * 175;
              const y = 100 + Math.floor(k / 10) * 200;
              return {
                id: `s${k}`,
                color: '#1d1d24',
                size: 5,
                points: Array.from({ length: 30 }, (_, i): [number, number, number, number] => [x + i * 4, y + ((f + i) % 7), 0.5, i * 8]),
              };
            }),
          },
        },
      }));
      const checked = core.loadDocument({ ...base, frames });
      if (!checked.ok) throw new Error(checked.error.message);
      app.store.replace(checked.document, 'big');
    });
    await page.evaluate(() => window.__flipbook3d!.app.autosave.flush());
    await setSession(page, { onion: { enabled: true, before: 2, after: 1, opacity: 0.35, beforeColor: '#e0483e', afterColor: '#2e86de' } });
    await page.keyboard.press('End');
    await settle(page);
    expect(await page.locator('.strip-cell').count()).toBeLessThan(30);
    const lastDrawn = () => page.evaluate(() => window.__flipbook3d!.app.sheet.lastDrawn);
    // The last drawing and its two predecessors in onion skin (there is no next one).
    await expect.poll(lastDrawn).toBe(50 * (1 + 2));
    // Zoomed in on the top-left corner only the strokes in view are drawn.
    await setSession(page, { view: { zoom: 2, panX: 0, panY: 0 } });
    await expect.poll(lastDrawn).toBeLessThan(50);
    expect(await lastDrawn()).toBeGreaterThan(0);
    await page.keyboard.press('0');
    await settle(page);
    const savedAt = () => page.evaluate(() => window.__flipbook3d!.app.autosave.lastSavedAt);
    const before = await savedAt();
    await drawStroke();
    expect(await page.evaluate(() => window.__flipbook3d!.app.store.document.frames[999].layers.rough.strokes.length)).toBe(1);
    // The debounced autosave that follows the stroke writes that one frame and nothing else.
    await expect.poll(savedAt, { timeout: 10_000 }).toBeGreaterThan(before);
    expect(await page.evaluate(() => window.__flipbook3d!.app.autosave.lastWrites)).toBe(1);
  });
});

/** A short pen stroke across the middle of the sheet. */
async function drawStroke(): Promise<void> {
  const pl = await placement(app.page);
  const a = toClient(pl, 800, 540);
  const b = toClient(pl, 1100, 560);
  await penStroke(app.cdp, line(a.x, a.y, b.x, b.y, 10, () => 0.6));
}
