/// <reference types="node" />
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium, type BrowserContext, type CDPSession, type Page } from 'playwright-core';
import { createServer, type ViteDevServer } from 'vite';
import { afterAll, beforeAll } from 'vitest';

/** Debian's Chromium, as installed by .ci/run; playwright's own browsers are never downloaded. */
export const CHROMIUM = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';

/** A running app: a Vite dev server on a free localhost port and a headless Chromium. */
export interface AppHarness {
  url: string;
  context: BrowserContext;
  page: Page;
  cdp: CDPSession;
  close(): Promise<void>;
}

/** The app served by a Vite dev server on a free localhost port. */
export interface AppServer {
  url: string;
  close(): Promise<void>;
}

/** Starts Vite for packages/app programmatically on a free localhost port (no HMR, no watcher). */
export async function serveApp(): Promise<AppServer> {
  const root = fileURLToPath(new URL('..', import.meta.url));
  const cacheDir = mkdtempSync(join(tmpdir(), 'flipbook3d-vite-'));
  const server: ViteDevServer = await createServer({
    root,
    configFile: join(root, 'vite.config.ts'),
    cacheDir,
    logLevel: 'error',
    clearScreen: false,
    server: { host: '127.0.0.1', port: 0, strictPort: false, hmr: false, watch: null },
  });
  await server.listen();
  const address = server.httpServer?.address();
  if (!address || typeof address === 'string') throw new Error('serveApp: the Vite server has no port');
  return {
    url: `http://127.0.0.1:${address.port}/`,
    async close() {
      await server.close();
      rmSync(cacheDir, { recursive: true, force: true });
    },
  };
}

/**
 * Serves the app (see {@link serveApp}) and opens it in a fresh headless Chromium profile.
 * WebGL runs on SwiftShader (no GPU in CI); networking extras are off so the browser only talks
 * to the local server. `args` are added to Chromium's switches (the pose benchmark compares
 * frame-scheduling flags).
 */
export async function startApp(options: { args?: string[] } = {}): Promise<AppHarness> {
  const server = await serveApp();
  const url = server.url;
  const profile = mkdtempSync(join(tmpdir(), 'flipbook3d-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    headless: true,
    viewport: { width: 1280, height: 800 },
    deviceScaleFactor: 1,
    args: [
      '--no-sandbox',
      '--enable-unsafe-swiftshader',
      '--use-angle=swiftshader',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
      '--disable-quic',
      // 2D canvases on Skia's CPU rasteriser: SwiftShader is needed for WebGL but rasterises
      // canvas paths five times slower (measured: 728 vs 141 ms per onion-skinned flip).
      '--disable-accelerated-2d-canvas',
      ...(options.args ?? []),
    ],
  });
  const page = context.pages()[0] ?? (await context.newPage());
  const cdp = await context.newCDPSession(page);
  return {
    url,
    context,
    page,
    cdp,
    async close() {
      await context.close();
      await server.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/**
 * The app for one test file: started and opened before its tests (`prepare` runs on it first,
 * e.g. to listen to the page) and closed after them. The harness returned is filled in by the
 * time the tests, or `beforeAll` hooks registered after this call, run.
 */
export function useApp(prepare?: (app: AppHarness) => void): AppHarness {
  const app = {} as AppHarness;
  beforeAll(async () => {
    Object.assign(app, await startApp());
    prepare?.(app);
    await openApp(app);
  });
  afterAll(async () => {
    if (app.close) await app.close();
  });
  return app;
}

/** Opens the app and waits until it has mounted and exposed its test hook. */
export async function openApp(h: AppHarness): Promise<void> {
  await h.page.goto(h.url);
  await h.page.waitForFunction(() => !!window.__flipbook3d, null, { timeout: 30_000 });
  await settle(h.page);
}

/** Waits two animation frames, so pending canvas renders have happened. */
export function settle(page: Page): Promise<void> {
  return page.evaluate(() => new Promise<void>((r) => requestAnimationFrame(() => requestAnimationFrame(() => r()))));
}

/** One sample of a pen stroke in page CSS pixels with its pressure (0..1). */
export interface PenSample {
  x: number;
  y: number;
  pressure: number;
}

/**
 * Draws with a real pen through CDP (`Input.dispatchMouseEvent` with `pointerType: 'pen'`):
 * press at the first sample, move through the rest holding the tip down (`buttons: 1`, without
 * which Chromium reports pressure 0), release at the last.
 */
export async function penStroke(cdp: CDPSession, samples: PenSample[]): Promise<void> {
  // CDP has no pen eraser end to send: erasing tests use the eraser tool with the pen.
  const button = 'left';
  const buttons = 1;
  const [first, ...rest] = samples;
  const base = { pointerType: 'pen' as const, tiltX: 0, tiltY: 0 };
  const last = samples[samples.length - 1];
  // Sent without waiting for each reply: CDP handles one session's input commands in order, and
  // pipelining them keeps a 60-sample stroke from costing a round trip per sample.
  await Promise.all([
    cdp.send('Input.dispatchMouseEvent', { type: 'mouseMoved', x: first.x, y: first.y, ...base, force: 0, buttons: 0 }),
    cdp.send('Input.dispatchMouseEvent', { type: 'mousePressed', x: first.x, y: first.y, button, buttons, clickCount: 1, force: first.pressure, ...base }),
    ...rest.map((s) => cdp.send('Input.dispatchMouseEvent', { type: 'mouseMoved', x: s.x, y: s.y, button, buttons, force: s.pressure, ...base })),
    cdp.send('Input.dispatchMouseEvent', { type: 'mouseReleased', x: last.x, y: last.y, button, buttons: 0, clickCount: 1, force: 0, ...base }),
  ]);
}

/** A straight pen line from (x0, y0) to (x1, y1) in `n` samples with pressure `pressure(u)`, u in 0..1. */
export function line(x0: number, y0: number, x1: number, y1: number, n: number, pressure: (u: number) => number): PenSample[] {
  return Array.from({ length: n + 1 }, (_, i) => {
    const u = i / n;
    return { x: x0 + (x1 - x0) * u, y: y0 + (y1 - y0) * u, pressure: pressure(u) };
  });
}

/** RGBA pixels of a PNG screenshot, decoded in the page (no image library needed in Node). */
export interface Pixels {
  width: number;
  height: number;
  data: Uint8ClampedArray;
}

/** Takes a screenshot and decodes it to pixels (in the page, which has a PNG decoder). */
export async function screenshotPixels(page: Page, path?: string): Promise<Pixels> {
  const png = await page.screenshot({ path });
  const { width, height, rgba } = await page.evaluate(async (b64) => {
    const blob = await (await fetch(`data:image/png;base64,${b64}`)).blob();
    const bmp = await createImageBitmap(blob);
    const c = new OffscreenCanvas(bmp.width, bmp.height);
    const ctx = c.getContext('2d')!;
    ctx.drawImage(bmp, 0, 0);
    const bytes = new Uint8Array(ctx.getImageData(0, 0, bmp.width, bmp.height).data.buffer);
    // Base64 crosses the CDP boundary far faster than a JSON array of four million numbers.
    let bin = '';
    for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
    return { width: bmp.width, height: bmp.height, rgba: btoa(bin) };
  }, png.toString('base64'));
  return { width, height, data: new Uint8ClampedArray(Buffer.from(rgba, 'base64')) };
}

/** Luminance (0..255) of a pixel. */
export function luminance(p: Pixels, x: number, y: number): number {
  const i = (Math.round(y) * p.width + Math.round(x)) * 4;
  return 0.2126 * p.data[i] + 0.7152 * p.data[i + 1] + 0.0722 * p.data[i + 2];
}

/** Mean colour [r, g, b] over a square of side 2r+1 around (x, y). */
export function meanColour(p: Pixels, x: number, y: number, r: number): [number, number, number] {
  const sum = [0, 0, 0];
  let n = 0;
  for (let yy = Math.round(y) - r; yy <= Math.round(y) + r; yy++) {
    for (let xx = Math.round(x) - r; xx <= Math.round(x) + r; xx++) {
      const i = (yy * p.width + xx) * 4;
      sum[0] += p.data[i];
      sum[1] += p.data[i + 1];
      sum[2] += p.data[i + 2];
      n++;
    }
  }
  return [sum[0] / n, sum[1] / n, sum[2] / n];
}

/** Pixels of the on-screen rectangle [left, left + width] × [top, top + height] (clipped to the image) that match `test`. */
export function countInRect(p: Pixels, rect: { left: number; top: number; width: number; height: number }, test: (r: number, g: number, b: number) => boolean): number {
  let n = 0;
  for (let y = Math.max(0, Math.ceil(rect.top)); y <= Math.min(p.height - 1, Math.floor(rect.top + rect.height)); y++) {
    for (let x = Math.max(0, Math.ceil(rect.left)); x <= Math.min(p.width - 1, Math.floor(rect.left + rect.width)); x++) {
      const i = (y * p.width + x) * 4;
      if (test(p.data[i], p.data[i + 1], p.data[i + 2])) n++;
    }
  }
  return n;
}

/** Colour tests for {@link countInRect}: pencil ink, and the onion skin's red (before) and blue (after). */
export const dark = (r: number, g: number, b: number) => r < 90 && g < 90 && b < 90;
export const reddish = (r: number, g: number, b: number) => r > g + 50 && r > b + 50;
export const bluish = (r: number, g: number, b: number) => b > r + 40 && b > g + 10;

/** How many pixels along a vertical run through (x, y0..y1) are darker than `threshold`. */
export function darkRun(p: Pixels, x: number, y0: number, y1: number, threshold = 128): number {
  let n = 0;
  for (let y = y0; y <= y1; y++) if (luminance(p, x, y) < threshold) n++;
  return n;
}
