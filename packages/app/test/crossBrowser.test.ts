/// <reference types="node" />
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { By, Key, type WebDriver } from 'selenium-webdriver';
import { parseDocument, type ProjectDocument } from '@flipbook3d/core';
import type { SessionState } from '../src/state/Session.ts';
import { bluish, countInRect, dark, darkRun, reddish, serveApp, type AppServer, type Pixels } from './browser.ts';
import { toClient, type SheetPlacement } from './sheet.ts';
import { launchEngine, penActions, pressKey, run, screenshot, touchActions, waitInPage, wheelAction, type Engine, type EngineHarness, type PenPoint } from './webdriver.ts';

/**
 * How each engine's WebDriver can draw, as measured on Firefox ESR 153 and WebKitGTK 2.50:
 * - Firefox's driver refuses pen pointers ("Unimplemented pointerMove for pointerType pen"), but
 *   its touch pointers carry the pressure sent, so Firefox draws with a finger (a touch screen).
 * - WebKitGTK's driver sends real pen pointer events but ignores the pressure sent: the pen lands
 *   at pressure 1 and moves at 0 whatever was asked, which the app reads as "no pressure" (0.5).
 * Neither driver has the pen's eraser end (button 5 arrives as the tip), so erasing uses the
 * eraser tool (E) with the same pointer.
 *
 * The video reference is tested in Chromium only (lightTable.test.ts), which records its own
 * clip: Firefox's MediaRecorder WebM has no seek index, and Firefox seeking forward in it by more
 * than a second shows the old frame (the same outside the app, on a bare video element), while
 * WebKitGTK here records MP4 that it then refuses to play (MEDIA_ERR_SRC_NOT_SUPPORTED).
 */
const INPUT: Record<Engine, { pointerType: 'pen' | 'touch'; pressure: boolean }> = {
  firefox: { pointerType: 'touch', pressure: true },
  webkit: { pointerType: 'pen', pressure: false },
};

const demo = readFileSync(new URL('../../../examples/jump.flipbook3d', import.meta.url), 'utf8');
let server: AppServer;
let scratch: string;

beforeAll(async () => {
  server = await serveApp();
  scratch = mkdtempSync(join(tmpdir(), 'flipbook3d-cross-'));
}, 60_000);
afterAll(async () => {
  await server?.close();
  if (scratch) rmSync(scratch, { recursive: true, force: true });
});

/**
 * The current document (a JSON copy). It crosses the driver as text: geckodriver re-encodes the
 * numbers in script results and can change their last digit (seen: 0.22292503224178295 arrived
 * as ...298), which would make exact comparisons with saved files fail for the driver's sake.
 */
const documentOf = async (d: WebDriver): Promise<ProjectDocument> => JSON.parse(await run(d, () => JSON.stringify(window.__flipbook3d!.app.store.document)));
/** The session state the tests read. */
const sessionOf = (d: WebDriver) =>
  run(d, () => {
    const s = window.__flipbook3d!.app.session.state;
    return { frame: s.frame, view: s.view, tool: s.tool };
  });
const setSession = (d: WebDriver, patch: Partial<Omit<SessionState, 'selection'>>) => run(d, (p) => window.__flipbook3d!.app.session.set(p), patch);
/** Where the sheet is in the viewport (client = origin + sheet * zoom). */
const placement = (d: WebDriver): Promise<SheetPlacement> =>
  run(d, () => {
    const app = window.__flipbook3d!.app;
    const r = app.sheet.element.getBoundingClientRect();
    const v = app.session.state.view;
    return { left: r.left + v.panX, top: r.top + v.panY, zoom: v.zoom };
  });
/** Waits two animation frames, so pending canvas renders have happened. */
const settle = (d: WebDriver) => run(d, () => new Promise<void>((r) => requestAnimationFrame(() => requestAnimationFrame(() => r()))));

/** A straight stroke in sheet pixels, as viewport samples with pressure `pressure(u)`. */
async function sheetLine(d: WebDriver, from: [number, number], to: [number, number], n: number, pressure: (u: number) => number): Promise<PenPoint[]> {
  const pl = await placement(d);
  return Array.from({ length: n + 1 }, (_, i) => {
    const u = i / n;
    const p = toClient(pl, from[0] + (to[0] - from[0]) * u, from[1] + (to[1] - from[1]) * u);
    return { x: p.x, y: p.y, pressure: pressure(u) };
  });
}

/** Pixels inside the sheet's on-screen rectangle that match `test`. */
async function countInSheet(d: WebDriver, p: Pixels, test: (r: number, g: number, b: number) => boolean): Promise<number> {
  const pl = await placement(d);
  const cam = (await documentOf(d)).scene.camera;
  return countInRect(p, { left: pl.left, top: pl.top, width: cam.width * pl.zoom, height: cam.height * pl.zoom }, test);
}

for (const engine of ['firefox', 'webkit'] as const) {
  describe(`the light table in ${engine === 'firefox' ? 'Firefox' : 'WebKit (Safari’s engine)'}`, () => {
    let h: EngineHarness;
    let d: WebDriver;
    let downloads: string;
    const { pointerType, pressure: hasPressure } = INPUT[engine];
    /** Draws with this engine's drawing pointer (see INPUT). */
    const draw = (samples: PenPoint[]) => penActions(d, samples, 0, pointerType);

    beforeAll(async () => {
      // No engine, no pass: launchEngine throws a sentence naming the missing package.
      downloads = join(scratch, `${engine}-downloads`);
      mkdirSync(downloads, { recursive: true });
      h = await launchEngine(engine, { downloads });
      d = h.driver;
    }, 120_000);
    afterAll(async () => {
      await h?.close();
    });

    it('opens the demo jump on a first visit, with its 3D view rendered by WebGL', async () => {
      await d.get(server.url);
      await waitInPage(d, 'the app to mount', () => !!window.__flipbook3d);
      const doc = await documentOf(d);
      expect(doc.name).toBe('Jump (demo)');
      expect(doc.frames.length).toBe(19);
      expect(await run(d, () => window.__flipbook3d!.restored)).toBe(false);
      // Nothing went wrong on the way: no error message, and WebGL came up.
      expect(await run(d, () => [...document.querySelectorAll('.toast.error')].map((t) => t.textContent))).toEqual([]);
      expect(await run(d, () => !!document.querySelector('.view3d-failed'))).toBe(false);
      await waitInPage(d, 'a 3D render', () => window.__flipbook3d!.app.build.renders > 0);
      await run(d, () => new Promise<void>((r) => requestAnimationFrame(() => requestAnimationFrame(() => r()))));
      // The demo opens beside a 3D view of the figure: on screen it is more than the clear colour.
      const view = await run(d, () => {
        const v = window.__flipbook3d!.app.build.visibleViewports.find((w) => w.canvas.clientWidth > 0)!;
        const r = v.canvas.getBoundingClientRect();
        return { left: r.left, top: r.top, width: r.width, height: r.height };
      });
      const shot = await screenshot(d, `test-output/${engine}-demo.png`);
      let drawn = 0;
      for (let y = Math.ceil(view.top); y < view.top + view.height - 1; y++) {
        for (let x = Math.ceil(view.left); x < view.left + view.width - 1; x++) {
          const i = (y * shot.width + x) * 4;
          // The views clear to #0e0f12; the floor, grid, skeleton and costume are drawn over it.
          if (Math.abs(shot.data[i] - 0x0e) + Math.abs(shot.data[i + 1] - 0x0f) + Math.abs(shot.data[i + 2] - 0x12) > 40) drawn++;
        }
      }
      expect(drawn).toBeGreaterThan(2000);
      // Then the light table alone, for drawing: the jump's ink is on the sheet.
      await run(d, () => {
        const app = window.__flipbook3d!.app;
        app.pose.setEnabled(false);
        app.build.skel.set({ layout: 'sheet' });
      });
      await run(d, () => new Promise((r) => setTimeout(r, 50)));
      await pressKey(d, '0');
      await settle(d);
      expect(await countInSheet(d, await screenshot(d), dark)).toBeGreaterThan(300);
    });

    it(`records a ${pointerType} stroke as points with ${hasPressure ? 'their pressure' : 'half pressure (the driver sends none)'}, and draws it`, async () => {
      await pressKey(d, 'n');
      await setSession(d, { size: 12, showScene: false, view: { zoom: 1, panX: -200, panY: -100 } });
      await setSession(d, { onion: { enabled: false, before: 2, after: 1, opacity: 0.35, beforeColor: '#e0483e', afterColor: '#2e86de' } });
      await settle(d);
      const frame = (await sessionOf(d)).frame;
      expect(frame).toBe(1);
      await draw(await sheetLine(d, [400, 400], [800, 400], 24, (u) => 0.1 + 0.8 * u));
      await settle(d);
      const strokes = (await documentOf(d)).frames[frame].layers.rough.strokes;
      expect(strokes.length).toBe(1);
      const [s] = strokes;
      expect(s.size).toBe(12);
      expect(s.points.length).toBe(25);
      // Whole viewport pixels (WebDriver moves are integers): within a pixel of where it was sent.
      expect(Math.abs(s.points[0][0] - 400)).toBeLessThanOrEqual(1);
      expect(Math.abs(s.points.at(-1)![0] - 800)).toBeLessThanOrEqual(1);
      for (const p of s.points) expect(Math.abs(p[1] - 400)).toBeLessThanOrEqual(1);
      expect(s.points[0][3]).toBe(0);
      for (let i = 1; i < s.points.length; i++) expect(s.points[i][3]).toBeGreaterThanOrEqual(s.points[i - 1][3]);
      const pressures = s.points.map((p) => p[2]);
      if (hasPressure) {
        pressures.forEach((p, i) => expect(p).toBeCloseTo(0.1 + (0.8 * i) / 24, 2));
      } else {
        // WebKitGTK's pen lands at 1 and reports 0 on moves whatever is sent (see INPUT).
        expect(pressures[0]).toBe(1);
        for (const p of pressures.slice(1)) expect(p).toBe(0.5);
      }
      const shot = await screenshot(d, `test-output/${engine}-stroke.png`);
      const pl = await placement(d);
      const across = (x: number) => darkRun(shot, Math.round(toClient(pl, x, 0).x), Math.round(toClient(pl, 0, 370).y), Math.round(toClient(pl, 0, 430).y));
      expect(across(450)).toBeGreaterThan(2);
      expect(across(750)).toBeGreaterThan(2);
      if (hasPressure) expect(across(750)).toBeGreaterThan(across(450) + 5);
    });

    it('sets the pen size by dragging its upright slider with the mouse', async () => {
      const before = (await run(d, () => window.__flipbook3d!.app.session.state.size));
      const r = await run(d, () => {
        const b = document.querySelector('input[data-bind=size]')!.getBoundingClientRect();
        return { x: b.left + b.width / 2, top: b.top, bottom: b.bottom, width: b.width, height: b.height };
      });
      expect(r.height).toBeGreaterThan(r.width * 3);
      const mid = (r.top + r.bottom) / 2;
      // Up past the top end is the largest size, down past the bottom the smallest.
      await penActions(d, [{ x: r.x, y: mid, pressure: 0.5 }, { x: r.x, y: r.top - 30, pressure: 0.5 }], 0, 'mouse');
      expect(await run(d, () => window.__flipbook3d!.app.session.state.size)).toBe(40);
      await penActions(d, [{ x: r.x, y: mid, pressure: 0.5 }, { x: r.x, y: r.bottom + 30, pressure: 0.5 }], 0, 'mouse');
      expect(await run(d, () => window.__flipbook3d!.app.session.state.size)).toBe(1);
      await setSession(d, { size: before });
    });

    it('undoes and redoes the stroke with Ctrl+Z and Shift+Ctrl+Z', async () => {
      const count = async () => (await documentOf(d)).frames[1].layers.rough.strokes.length;
      await pressKey(d, 'z', ['ctrl']);
      expect(await count()).toBe(0);
      await pressKey(d, 'z', ['ctrl', 'shift']);
      expect(await count()).toBe(1);
    });

    it('cuts a long two-sample stroke where the eraser crosses its middle, as one undo step', async () => {
      await draw(await sheetLine(d, [300, 250], [900, 250], 1, (u) => 0.3 + 0.4 * u));
      const [long] = (await documentOf(d)).frames[1].layers.rough.strokes.slice(-1);
      expect(long.points.length).toBe(2);
      await pressKey(d, 'e');
      await draw(await sheetLine(d, [600, 200], [600, 300], 4, () => 0.5));
      await pressKey(d, 'b');
      const strokes = (await documentOf(d)).frames[1].layers.rough.strokes;
      expect(strokes.length).toBe(3);
      const [left, right] = strokes.slice(1);
      // Eraser 24 screen pixels across at zoom 1: the line loses x = 588..612.
      const radius = (await run(d, () => window.__flipbook3d!.app.session.state.eraserSize)) / 2;
      const [a, b] = long.points;
      const on = (x: number) => (x - a[0]) / (b[0] - a[0]);
      expect(left.points.length).toBe(2);
      expect(right.points.length).toBe(2);
      expect(left.points[0]).toEqual(a);
      expect(right.points[1]).toEqual(b);
      const cutL = left.points[1];
      const cutR = right.points[0];
      expect(Math.abs(cutL[0] - (600 - radius))).toBeLessThanOrEqual(1);
      expect(Math.abs(cutR[0] - (600 + radius))).toBeLessThanOrEqual(1);
      // Pressure and time at the cuts are the stroke's own, interpolated along it.
      for (const c of [cutL, cutR]) {
        expect(c[2]).toBeCloseTo(a[2] + (b[2] - a[2]) * on(c[0]), 9);
        expect(c[3]).toBeCloseTo(a[3] + (b[3] - a[3]) * on(c[0]), 9);
      }
      await pressKey(d, 'z', ['ctrl']);
      expect((await documentOf(d)).frames[1].layers.rough.strokes.slice(-1)).toEqual([long]);
    });

    it('selects a stroke by clicking it with the mouse, and deletes it', async () => {
      await pressKey(d, 'v');
      const pl = await placement(d);
      const p = toClient(pl, 600, 400);
      await penActions(d, [{ x: p.x, y: p.y, pressure: 0.5 }], 0, 'mouse');
      // The ramp drawn at y = 400 (the long stroke at y = 250 is the other one on this frame).
      const strokes = (await documentOf(d)).frames[1].layers.rough.strokes;
      const ramp = strokes.find((s) => Math.abs(s.points[0][1] - 400) <= 1)!;
      expect(await run(d, () => [...window.__flipbook3d!.app.session.state.selection])).toEqual([ramp.id]);
      await pressKey(d, Key.DELETE);
      expect((await documentOf(d)).frames[1].layers.rough.strokes).toEqual(strokes.filter((s) => s !== ramp));
      await pressKey(d, 'z', ['ctrl']);
      expect((await documentOf(d)).frames[1].layers.rough.strokes).toEqual(strokes);
      await pressKey(d, 'b');
    });

    it('zooms with the mouse wheel about the pointer', async () => {
      const view = (await sessionOf(d)).view;
      const before = await placement(d);
      const at = { x: 400, y: 300 };
      const sheetAt = (p: SheetPlacement) => [(at.x - p.left) / p.zoom, (at.y - p.top) / p.zoom];
      await wheelAction(d, at.x, at.y, 100);
      await d.wait(async () => (await placement(d)).zoom < before.zoom, 5000, 'the wheel did not zoom');
      const after = await placement(d);
      sheetAt(after).forEach((v, i) => expect(v).toBeCloseTo(sheetAt(before)[i], 0));
      await setSession(d, { view });
    });

    it('scrubs by dragging the mouse along the frame strip', async () => {
      await run(d, () => (document.querySelector('.frame-strip')!.scrollLeft = 0));
      const cell = (i: number) =>
        run(d, (k) => {
          // Cells are 96 px wide every 104 px, after an 8 px margin (FrameStrip).
          const r = document.querySelector('.frame-strip')!.getBoundingClientRect();
          return { x: r.left + 8 + k * 104 + 48, y: r.top + 40, pressure: 0.5 };
        }, i);
      await penActions(d, [await cell(0), await cell(1), await cell(2), await cell(3)], 0, 'mouse');
      expect((await sessionOf(d)).frame).toBe(3);
    });

    if (engine === 'firefox') {
      it('pinch-zooms with two fingers about their midpoint', async () => {
        const view = (await sessionOf(d)).view;
        const frame = (await sessionOf(d)).frame;
        const layers = (await documentOf(d)).frames[frame].layers;
        const before = await placement(d);
        const mid = { x: 500, y: 400 };
        const sheetAt = (p: SheetPlacement) => [(mid.x - p.left) / p.zoom, (mid.y - p.top) / p.zoom];
        await touchActions(d, [
          { from: { x: 450, y: 400 }, to: { x: 400, y: 400 } },
          { from: { x: 550, y: 400 }, to: { x: 600, y: 400 } },
        ]);
        const after = await placement(d);
        expect(after.zoom / before.zoom).toBeCloseTo(2, 2);
        sheetAt(after).forEach((v, i) => expect(v).toBeCloseTo(sheetAt(before)[i], 0));
        // Two fingers never draw.
        expect((await documentOf(d)).frames[frame].layers).toEqual(layers);
        await setSession(d, { view });
      });
    }

    it('flips frames with the keys', async () => {
      const frame = async () => (await sessionOf(d)).frame;
      await pressKey(d, Key.HOME);
      expect(await frame()).toBe(0);
      await pressKey(d, '.');
      expect(await frame()).toBe(1);
      await pressKey(d, Key.ARROW_RIGHT);
      await pressKey(d, Key.ARROW_RIGHT);
      expect(await frame()).toBe(3);
      await pressKey(d, ',');
      expect(await frame()).toBe(2);
      await pressKey(d, Key.END);
      expect(await frame()).toBe((await documentOf(d)).frames.length - 1);
    });

    it('plays with Enter at the scene frame rate and stops with Enter', async () => {
      await pressKey(d, Key.HOME);
      await pressKey(d, Key.ENTER);
      await d.wait(async () => (await sessionOf(d)).frame > 2, 10_000, 'playback did not advance');
      await pressKey(d, Key.ENTER);
      const stopped = await sessionOf(d);
      expect(await run(d, () => window.__flipbook3d!.app.session.state.playing)).toBe(false);
      await settle(d);
      await settle(d);
      expect((await sessionOf(d)).frame).toBe(stopped.frame);
    });

    it('lists the shortcuts in the help panel on ?', async () => {
      await pressKey(d, '?', ['shift']);
      const helpShown = () => (document.querySelector('.help')?.getClientRects().length ?? 0) > 0;
      await waitInPage(d, 'the help panel', helpShown, 5000);
      const text = await run(d, () => document.querySelector('.help')!.textContent);
      for (const s of ['Previous drawing', 'Onion skin on / off', 'Undo', 'Eraser']) expect(text).toContain(s);
      await pressKey(d, Key.ESCAPE);
      await waitInPage(d, 'the help panel to close', () => (document.querySelector('.help')?.getClientRects().length ?? 0) === 0, 5000);
    });

    it('shows the neighbours in onion-skin colours, and hides them with O', async () => {
      await setSession(d, { frame: 7, onion: { enabled: true, before: 2, after: 2, opacity: 0.5, beforeColor: '#e0483e', afterColor: '#2e86de' } });
      await pressKey(d, '0');
      await settle(d);
      const on = await screenshot(d, `test-output/${engine}-onion.png`);
      const redOn = await countInSheet(d, on, reddish);
      const blueOn = await countInSheet(d, on, bluish);
      expect(redOn).toBeGreaterThan(100);
      expect(blueOn).toBeGreaterThan(100);
      await pressKey(d, 'o');
      await settle(d);
      const off = await screenshot(d);
      expect(await countInSheet(d, off, reddish)).toBeLessThan(redOn / 20);
      expect(await countInSheet(d, off, bluish)).toBeLessThan(blueOn / 20);
      expect(await countInSheet(d, off, dark)).toBeGreaterThan(300);
    });

    it('restores the work from IndexedDB after a reload', async () => {
      const before = await documentOf(d);
      expect(before.frames[1].layers.rough.strokes.length).toBe(2);
      await run(d, () => window.__flipbook3d!.app.autosave.flush());
      await d.navigate().refresh();
      await waitInPage(d, 'the app to mount again', () => !!window.__flipbook3d);
      expect(await run(d, () => window.__flipbook3d!.restored)).toBe(true);
      expect(await documentOf(d)).toEqual(before);
    });

    it('saves the project with Ctrl+S as a .flipbook3d download that reads back the same', async () => {
      const before = await documentOf(d);
      const file = join(downloads, 'Jump_demo.flipbook3d');
      await pressKey(d, 's', ['ctrl']);
      await d.wait(async () => existsSync(file) && readFileSync(file, 'utf8').endsWith('}\n'), 10_000, `no ${file} was saved`);
      const back = parseDocument(readFileSync(file, 'utf8'));
      expect(back.ok && back.document).toEqual(before);
    });

    it('refuses a truncated file chosen in the Open dialog and keeps the work', async () => {
      const before = await documentOf(d);
      const file = join(scratch, `${engine}-cut.flipbook3d`);
      writeFileSync(file, demo.slice(0, demo.length / 3));
      await d.findElement(By.css('input[type=file][accept=".flipbook3d,application/json"]')).sendKeys(file);
      await waitInPage(d, 'the refusal', () => !!window.__flipbook3d!.app.lastError);
      const error = await run(d, () => window.__flipbook3d!.app.lastError);
      expect(error).toContain('Could not open "');
      expect(error).toContain('corrupt or truncated');
      expect(error).toContain('Your current work is unchanged.');
      expect(await documentOf(d)).toEqual(before);
      expect(await run(d, () => [...document.querySelectorAll('.toast.error')].at(-1)?.textContent ?? '')).toContain('corrupt or truncated');
    });
  });
}
