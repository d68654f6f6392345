/// <reference types="node" />
import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync, mkdirSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { createServer } from 'node:net';
import { Builder, Key, type WebDriver } from 'selenium-webdriver';
import firefox from 'selenium-webdriver/firefox.js';
import { Command, Name } from 'selenium-webdriver/lib/command.js';
import { unzlibSync } from 'fflate';
import type { Pixels } from './browser.ts';

/**
 * The engines the cross-browser tests drive through classic W3C WebDriver (selenium-webdriver):
 * Debian's Firefox ESR through geckodriver, and WebKitGTK (the engine of Safari, with its
 * MiniBrowser) through WebKitWebDriver, both on Xvfb. .ci/run installs them all.
 */
export type Engine = 'firefox' | 'webkit';

/** Debian's Firefox ESR (apt `firefox-esr`). */
export const FIREFOX = process.env.FIREFOX_PATH ?? '/usr/bin/firefox-esr';
/** geckodriver as `cargo install geckodriver` puts it (it is not in Debian; npm's package downloads it, which CI cannot). */
export const GECKODRIVER = process.env.GECKODRIVER_PATH ?? `${process.env.CARGO_HOME ?? `${process.env.HOME ?? '/root'}/.cargo`}/bin/geckodriver`;
/** WebKitGTK's WebDriver (apt `webkit2gtk-driver`) and the MiniBrowser it automates (apt `libwebkit2gtk-4.1-0`). */
export const WEBKIT_DRIVER = process.env.WEBKIT_DRIVER_PATH ?? '/usr/bin/WebKitWebDriver';
export const MINIBROWSER = process.env.MINIBROWSER_PATH ?? '/usr/lib/x86_64-linux-gnu/webkit2gtk-4.1/MiniBrowser';
/** Xvfb (apt `xvfb`): both engines run on a virtual display (see {@link launchEngine}). */
export const XVFB = '/usr/bin/Xvfb';

/** The programs each engine needs, with what installs them: a missing one fails the test loudly. */
const NEEDS: Record<Engine, [string, string][]> = {
  firefox: [
    [FIREFOX, 'apt-get install firefox-esr'],
    [GECKODRIVER, 'cargo install geckodriver --version 0.37.1 --locked'],
  ],
  webkit: [
    [WEBKIT_DRIVER, 'apt-get install webkit2gtk-driver'],
    [MINIBROWSER, 'apt-get install libwebkit2gtk-4.1-0'],
  ],
};

/** A page of the app open in one engine, driven by W3C WebDriver. */
export interface EngineHarness {
  engine: Engine;
  driver: WebDriver;
  close(): Promise<void>;
}

/** A free TCP port on localhost. */
function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const s = createServer();
    s.once('error', reject);
    s.listen(0, '127.0.0.1', () => {
      const a = s.address();
      s.close(() => (a && typeof a !== 'string' ? resolve(a.port) : reject(new Error('freePort: no port'))));
    });
  });
}

/** Starts an X server on a free display; resolves with its name (":N") once it accepts clients. */
function startXvfb(): Promise<{ display: string; process: ChildProcess }> {
  return new Promise((resolve, reject) => {
    // -displayfd: Xvfb picks a free display itself and writes its number on fd 3 when ready.
    const p = spawn(XVFB, ['-displayfd', '3', '-screen', '0', '1400x1000x24', '-nolisten', 'tcp'], { stdio: ['ignore', 'ignore', 'pipe', 'pipe'] });
    let out = '';
    let err = '';
    p.stderr!.on('data', (d) => (err += d));
    p.stdio[3]!.on('data', (d) => {
      out += d;
      if (out.includes('\n')) resolve({ display: `:${out.trim()}`, process: p });
    });
    p.once('exit', (code) => reject(new Error(`Xvfb exited (${code}) before it was ready: ${err.trim()}`)));
  });
}

/** Waits until an HTTP server answers on the port (WebKitWebDriver takes a moment to listen). */
async function waitForHttp(url: string, child: ChildProcess): Promise<void> {
  for (let i = 0; i < 200; i++) {
    if (child.exitCode !== null) throw new Error(`${WEBKIT_DRIVER} exited (${child.exitCode}) before it listened`);
    try {
      await fetch(url);
      return;
    } catch {
      await new Promise((r) => setTimeout(r, 50));
    }
  }
  throw new Error(`${WEBKIT_DRIVER} did not listen on ${url}`);
}

/**
 * Launches `engine` with a fresh profile and a 1280 x 800 viewport, on its own virtual display
 * (WebKitGTK has no headless mode, and headless Firefox finds no GL driver without a GPU, while
 * under X it renders WebGL on Mesa's llvmpipe). Throws a sentence naming what to install when
 * the engine is not on the machine: these tests fail, never skip.
 */
export async function launchEngine(engine: Engine, options: { downloads?: string } = {}): Promise<EngineHarness> {
  const missing = [...NEEDS[engine], [XVFB, 'apt-get install xvfb'] as [string, string]].filter(([path]) => !existsSync(path));
  if (missing.length) {
    throw new Error(`Cannot test ${engine}: ${missing.map(([path, how]) => `${path} is missing (${how})`).join('; ')}. .ci/run installs them.`);
  }
  const x = await startXvfb();
  const env: Record<string, string> = { ...(process.env as Record<string, string>), DISPLAY: x.display };
  let webkitDriver: ChildProcess | null = null;
  const stop = () => {
    webkitDriver?.kill();
    x.process.kill();
  };
  try {
    let driver: WebDriver;
    if (engine === 'firefox') {
      const ff = new firefox.Options()
        .setBinary(FIREFOX)
        .addArguments('--width=1280', '--height=800')
        // No telemetry, updates or first-run pages: the browser only talks to the local server.
        .setPreference('app.update.enabled', false)
        .setPreference('datareporting.policy.dataSubmissionEnabled', false)
        .setPreference('browser.shell.checkDefaultBrowser', false)
        .setPreference('network.captive-portal-service.enabled', false)
        // Firefox blocklists software GL by default; llvmpipe is all a GPU-less machine has.
        .setPreference('webgl.force-enabled', true);
      if (options.downloads) {
        // Downloads land in that folder without a dialog.
        ff.setPreference('browser.download.folderList', 2)
          .setPreference('browser.download.dir', options.downloads)
          .setPreference('browser.download.useDownloadDir', true)
          .setPreference('browser.download.always_ask_before_handling_new_types', false);
      }
      const service = new firefox.ServiceBuilder(GECKODRIVER).setEnvironment(env);
      driver = await new Builder().forBrowser('firefox').setFirefoxOptions(ff).setFirefoxService(service).build();
    } else {
      const port = await freePort();
      if (options.downloads) {
        // GLib reads the download folder from XDG_CONFIG_HOME/user-dirs.dirs.
        const config = join(options.downloads, '.config');
        mkdirSync(config, { recursive: true });
        writeFileSync(join(config, 'user-dirs.dirs'), `XDG_DOWNLOAD_DIR="${options.downloads}"\n`);
        env.XDG_CONFIG_HOME = config;
      }
      webkitDriver = spawn(WEBKIT_DRIVER, [`--port=${port}`, '--host=127.0.0.1'], { stdio: 'ignore', env });
      await waitForHttp(`http://127.0.0.1:${port}/status`, webkitDriver);
      driver = await new Builder()
        .usingServer(`http://127.0.0.1:${port}`)
        .withCapabilities({ browserName: 'MiniBrowser', 'webkitgtk:browserOptions': { binary: MINIBROWSER, args: ['--automation'] } })
        .build();
    }
    await fitViewport(driver);
    return {
      engine,
      driver,
      async close() {
        try {
          await driver.quit();
        } finally {
          stop();
        }
      },
    };
  } catch (e) {
    stop();
    throw e;
  }
}

/** Sizes the window so the page's viewport is 1280 x 800 CSS pixels, like the Chromium tests. */
async function fitViewport(driver: WebDriver): Promise<void> {
  for (let i = 0; i < 3; i++) {
    const inner = await driver.executeScript<{ w: number; h: number }>('return { w: innerWidth, h: innerHeight }');
    if (inner.w === 1280 && inner.h === 800) return;
    const rect = await driver.manage().window().getRect();
    await driver.manage().window().setRect({ width: rect.width + 1280 - inner.w, height: rect.height + 800 - inner.h });
  }
}

/**
 * Runs `fn` in the page with JSON arguments and returns its (awaited) result. `fn` is sent as
 * source text, so it must not close over anything in the test.
 */
export function run<A extends unknown[], R>(driver: WebDriver, fn: (...args: A) => R, ...args: A): Promise<Awaited<R>> {
  return driver.executeScript(`return (${fn.toString()})(...arguments)`, ...args) as Promise<Awaited<R>>;
}

/** Polls `fn` in the page until it returns a truthy value; fails with `what` after `timeout` ms. */
export async function waitInPage(driver: WebDriver, what: string, fn: () => unknown, timeout = 30_000): Promise<void> {
  await driver.wait(async () => !!(await run(driver, fn)), timeout, `timed out waiting for ${what}`);
}

/** One pen sample in viewport CSS pixels with its pressure (0..1). */
export interface PenPoint {
  x: number;
  y: number;
  pressure: number;
}

/**
 * Draws through W3C pointer actions with a pen (or another `pointerType`): move to the first
 * sample, press with its pressure, move through the rest with theirs, release. `button` 5 is the
 * pen's eraser end in the W3C model. Positions are rounded to whole pixels, as classic WebDriver
 * requires of pointer moves.
 */
export async function penActions(driver: WebDriver, samples: PenPoint[], button = 0, pointerType: 'pen' | 'touch' | 'mouse' = 'pen'): Promise<void> {
  const [first, ...rest] = samples;
  const move = (p: PenPoint, pressure?: number) => ({
    type: 'pointerMove',
    origin: 'viewport',
    duration: 0,
    x: Math.round(p.x),
    y: Math.round(p.y),
    ...(pressure === undefined ? {} : { pressure }),
  });
  // The W3C action source as the spec spells it, sent as is (selenium's builder would add
  // tilt and angle defaults the engines need not accept).
  const source = {
    type: 'pointer',
    id: pointerType,
    parameters: { pointerType },
    actions: [move(first), { type: 'pointerDown', button, pressure: first.pressure }, ...rest.map((p) => move(p, p.pressure)), { type: 'pointerUp', button }],
  };
  await driver.execute(new Command(Name.ACTIONS).setParameter('actions', [source]));
}

/** One mouse-wheel notch or swipe through a W3C wheel action at (x, y), viewport CSS pixels. */
export async function wheelAction(driver: WebDriver, x: number, y: number, deltaY: number): Promise<void> {
  const source = { type: 'wheel', id: 'wheel', actions: [{ type: 'scroll', origin: 'viewport', x: Math.round(x), y: Math.round(y), deltaX: 0, deltaY, duration: 0 }] };
  await driver.execute(new Command(Name.ACTIONS).setParameter('actions', [source]));
}

/**
 * A multi-finger touch gesture through W3C actions: each finger is a touch pointer source moving
 * in lockstep from its start to its end in `steps` moves, then lifting.
 */
export async function touchActions(driver: WebDriver, fingers: { from: { x: number; y: number }; to: { x: number; y: number } }[], steps = 5): Promise<void> {
  const sources = fingers.map((f, k) => {
    const at = (u: number) => ({ type: 'pointerMove', origin: 'viewport', duration: 0, x: Math.round(f.from.x + (f.to.x - f.from.x) * u), y: Math.round(f.from.y + (f.to.y - f.from.y) * u) });
    return {
      type: 'pointer',
      id: `finger${k}`,
      parameters: { pointerType: 'touch' },
      actions: [at(0), { type: 'pointerDown', button: 0 }, ...Array.from({ length: steps }, (_, i) => at((i + 1) / steps)), { type: 'pointerUp', button: 0 }],
    };
  });
  await driver.execute(new Command(Name.ACTIONS).setParameter('actions', sources));
}

/**
 * Presses a key (a character or one of selenium's `Key` values) with the given modifiers held,
 * as real key events through W3C key actions.
 */
export async function pressKey(driver: WebDriver, key: string, modifiers: ('ctrl' | 'shift' | 'alt')[] = []): Promise<void> {
  const mods = modifiers.map((m) => ({ ctrl: Key.CONTROL, shift: Key.SHIFT, alt: Key.ALT })[m]);
  let a = driver.actions({ async: true });
  for (const m of mods) a = a.keyDown(m);
  a = a.keyDown(key).keyUp(key);
  for (const m of mods.reverse()) a = a.keyUp(m);
  await a.perform();
}

/** A screenshot of the viewport, decoded to RGBA pixels (and kept at `path` if given). */
export async function screenshot(driver: WebDriver, path?: string): Promise<Pixels> {
  const png = Buffer.from(await driver.takeScreenshot(), 'base64');
  if (path) {
    mkdirSync(dirname(path), { recursive: true });
    writeFileSync(path, png);
  }
  return decodePng(png);
}

/**
 * Decodes an 8-bit, non-interlaced RGB or RGBA PNG (what WebDriver screenshots are) to RGBA.
 * Written here so the pixels do not pass through the browser under test.
 */
export function decodePng(png: Uint8Array): Pixels {
  const view = new DataView(png.buffer, png.byteOffset, png.byteLength);
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat: Uint8Array[] = [];
  for (let at = 8; at < png.length; ) {
    const length = view.getUint32(at);
    const type = String.fromCharCode(...png.subarray(at + 4, at + 8));
    const data = png.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = view.getUint32(at + 8);
      height = view.getUint32(at + 12);
      const [depth, colour, , , interlace] = data.subarray(8, 13);
      if (depth !== 8 || (colour !== 2 && colour !== 6) || interlace !== 0) {
        throw new Error(`decodePng: only 8-bit non-interlaced RGB/RGBA is read (depth ${depth}, colour type ${colour}, interlace ${interlace})`);
      }
      channels = colour === 6 ? 4 : 3;
    } else if (type === 'IDAT') idat.push(data);
    at += 12 + length;
  }
  const joined = new Uint8Array(idat.reduce((n, d) => n + d.length, 0));
  idat.reduce((o, d) => (joined.set(d, o), o + d.length), 0);
  const raw = unzlibSync(joined);
  const stride = width * channels;
  const rows = new Uint8Array(stride * height);
  // PNG filters (spec section 9): each row predicts from its left, upper and upper-left bytes.
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    const row = rows.subarray(y * stride, (y + 1) * stride);
    const up = y > 0 ? rows.subarray((y - 1) * stride, y * stride) : new Uint8Array(stride);
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? row[i - channels] : 0;
      const b = up[i];
      const c = i >= channels ? up[i - channels] : 0;
      let pred = 0;
      if (filter === 1) pred = a;
      else if (filter === 2) pred = b;
      else if (filter === 3) pred = (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      }
      row[i] = (src[i] + pred) & 0xff;
    }
  }
  const data = new Uint8ClampedArray(width * height * 4);
  for (let i = 0, j = 0; i < width * height; i++, j += channels) {
    data[i * 4] = rows[j];
    data[i * 4 + 1] = rows[j + 1];
    data[i * 4 + 2] = rows[j + 2];
    data[i * 4 + 3] = channels === 4 ? rows[j + 3] : 255;
  }
  return { width, height, data };
}
