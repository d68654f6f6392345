/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { CURRENT_VERSION, parseDocument } from '@flipbook3d/core';
import { line, penStroke, screenshotPixels, settle, useApp } from './browser.ts';
import { documentOf, placement, sessionOf, toClient, useLightTable } from './sheet.ts';

const app = useApp();
const demo = readFileSync(new URL('../../../examples/jump.flipbook3d', import.meta.url), 'utf8');
const v1Fixture = readFileSync(new URL('../../core/src/document/fixtures/v1.flipbook3d', import.meta.url), 'utf8');

beforeAll(async () => {
  await useLightTable(app.page);
});

/** Chooses a file in the app's Open dialog, exactly as a user picking it would. */
async function openFile(name: string, content: string | Buffer): Promise<void> {
  await app.page.setInputFiles('input[type=file][accept=".flipbook3d,application/json"]', {
    name,
    mimeType: 'application/json',
    buffer: typeof content === 'string' ? Buffer.from(content) : content,
  });
}

/** The demo with its drawing camera's fields changed. */
function withCamera(fields: object): string {
  const doc = JSON.parse(demo);
  return JSON.stringify({ ...doc, scene: { ...doc.scene, camera: { ...doc.scene.camera, ...fields } } });
}

/** The demo with its first skeleton point's rest position at `rest`. */
function withFirstPointAt(rest: number[]): string {
  const doc = JSON.parse(demo);
  doc.scene.skeleton.points[0].rest = rest;
  return JSON.stringify(doc);
}

async function drawMark(y: number): Promise<void> {
  const pl = await placement(app.page);
  const a = toClient(pl, 300, y);
  const b = toClient(pl, 900, y + 40);
  await penStroke(app.cdp, line(a.x, a.y, b.x, b.y, 20, (u) => 0.3 + 0.5 * u));
}

describe('documents and data safety in Chromium', () => {
  it('restores the work from IndexedDB after a reload', async () => {
    const { page } = app;
    await page.keyboard.press('End');
    await drawMark(900);
    await page.keyboard.press('h');
    const before = await documentOf(page);
    expect(before.frames[18].layers.rough.strokes.length).toBe(2);
    expect(before.frames[18].hold).toBe(3);
    // The debounced autosave lands by itself shortly after the last edit.
    await expect.poll(() => page.evaluate(() => window.__flipbook3d!.app.autosave.lastSavedAt), { timeout: 5000 }).toBeGreaterThan(0);
    await page.evaluate(() => window.__flipbook3d!.app.autosave.flush());
    await page.reload();
    await page.waitForFunction(() => !!window.__flipbook3d);
    expect(await page.evaluate(() => window.__flipbook3d!.restored)).toBe(true);
    expect(await documentOf(page)).toEqual(before);
  });

  it('remembers the tool and onion settings between visits, outside the project', async () => {
    const { page } = app;
    await page.keyboard.press('v');
    await page.evaluate(() => {
      const s = window.__flipbook3d!.app.session;
      s.set({ onion: { ...s.state.onion, before: 3 } });
    });
    await expect.poll(() => page.evaluate(() => localStorage.getItem('flipbook3d.session') ?? '')).toContain('"before":3');
    const doc = await documentOf(page);
    await page.reload();
    await page.waitForFunction(() => !!window.__flipbook3d);
    const s = await sessionOf(page);
    expect(s.tool).toBe('select');
    expect(s.onion.before).toBe(3);
    expect(await documentOf(page)).toEqual(doc);
    expect(JSON.stringify(doc)).not.toContain('onion');
    await page.keyboard.press('b');
  });

  it('writes only the changed frame on an edit', async () => {
    const { page } = app;
    await page.keyboard.press('Home');
    await drawMark(100);
    await page.evaluate(() => window.__flipbook3d!.app.autosave.flush());
    expect(await page.evaluate(() => window.__flipbook3d!.app.autosave.lastWrites)).toBe(1);
  });

  it('keeps a tab left open on an older save from overwriting another tab\'s newer work, and says so', async () => {
    const { page, context, url } = app;
    const other = await context.newPage();
    try {
      await other.goto(url);
      await other.waitForFunction(() => !!window.__flipbook3d);
      const flush = (p: typeof page) => p.evaluate(() => window.__flipbook3d!.app.autosave.flush());
      await page.keyboard.press('n');
      await flush(page);
      // The other tab still shows the project as it was before that frame. Its edit, and the save
      // when it is closed (pagehide), used to replace this tab's work wholesale.
      await other.keyboard.press('Home');
      await other.keyboard.press('Shift+Delete');
      await flush(other);
      expect(await other.evaluate(() => window.__flipbook3d!.app.autosave.stale)).toBe(true);
      expect(await other.evaluate(() => document.querySelector('.toasts')?.textContent ?? '')).toContain('Another tab has saved this project since this tab opened it');
      expect(await other.evaluate(() => document.querySelector('.status')?.textContent ?? '')).toContain('not autosaved');
      // Work done there since is in no autosave: closing the tab asks first.
      await other.keyboard.press('h');
      let asked = '';
      other.once('dialog', (d) => {
        asked = d.type();
        void d.accept();
      });
      await other.close({ runBeforeUnload: true });
      await expect.poll(() => other.isClosed()).toBe(true);
      expect(asked).toBe('beforeunload');
      await page.keyboard.press('h');
      await flush(page);
      expect(await page.evaluate(() => window.__flipbook3d!.app.autosave.stale)).toBe(false);
      const expected = await documentOf(page);
      await page.reload();
      await page.waitForFunction(() => !!window.__flipbook3d);
      expect(await page.evaluate(() => window.__flipbook3d!.restored)).toBe(true);
      expect(await documentOf(page)).toEqual(expected);
    } finally {
      if (!other.isClosed()) await other.close();
    }
  });

  for (const [what, name, content, message] of [
    ['a truncated file', 'cut.flipbook3d', demo.slice(0, demo.length / 3), 'corrupt or truncated'],
    ['a file from a newer version', 'future.flipbook3d', demo.replace(/"version": \d+/, `"version": ${CURRENT_VERSION + 1}`), `newer Flipbook3D (document version ${CURRENT_VERSION + 1})`],
    ['a file that is not a project', 'picture.flipbook3d', Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13]), 'not valid JSON'],
    ['JSON that is not a project', 'data.json', '{"type": "FeatureCollection", "features": []}', 'not a Flipbook3D project'],
    ['a damaged project', 'bad.flipbook3d', demo.replace('"hold": 2', '"hold": 0'), 'frames.0.hold'],
    // Both were opened, and then every render threw: nothing on screen changed, and the autosave
    // kept the file, so the app never started again.
    ['a drawing camera that looks nowhere', 'nowhere.flipbook3d', withCamera({ target: JSON.parse(demo).scene.camera.position }), 'scene.camera.target: equals camera.position, so the camera looks nowhere'],
    ['a drawing camera with a field of view of 200°', 'fov.flipbook3d', withCamera({ fovY: 200 }), 'scene.camera.fovY: expected degrees strictly between 0 and 180, got 200'],
    ['a skeleton point beyond the coordinates the solver takes', 'far.flipbook3d', withFirstPointAt([1e308, 0, 0]), 'scene.skeleton.points.0.rest.0: expected a coordinate of at most 1e9 in size, got 1e+308'],
  ] as const) {
    it(`refuses ${what} with a clear message and keeps the work`, async () => {
      const { page } = app;
      const before = await documentOf(page);
      await page.evaluate(() => (window.__flipbook3d!.app.lastError = null));
      await openFile(name, content);
      await expect.poll(() => page.evaluate(() => window.__flipbook3d!.app.lastError), { timeout: 5000 }).toContain(message);
      const error = await page.evaluate(() => window.__flipbook3d!.app.lastError);
      expect(error).toContain(`Could not open "${name}"`);
      expect(error).toContain('Your current work is unchanged.');
      expect(await documentOf(page)).toEqual(before);
      await expect.poll(() => page.locator('.toast.error').last().textContent()).toContain(message);
    });
  }

  it('still has the work after the refusals and a reload', async () => {
    const { page } = app;
    const before = await documentOf(page);
    await page.evaluate(() => window.__flipbook3d!.app.autosave.flush());
    await page.reload();
    await page.waitForFunction(() => !!window.__flipbook3d);
    expect(await documentOf(page)).toEqual(before);
    const shot = await screenshotPixels(page, 'test-output/restored.png');
    expect(shot.width).toBe(1280);
  });

  it('saves the project to a .flipbook3d file that reads back the same', async () => {
    const { page } = app;
    const before = await documentOf(page);
    // Headless Chromium has no save dialog to answer, so take the download route.
    await page.evaluate(() => {
      (window as unknown as { showSaveFilePicker?: unknown }).showSaveFilePicker = undefined;
    });
    const [download] = await Promise.all([page.waitForEvent('download'), page.keyboard.press('Control+s')]);
    expect(download.suggestedFilename()).toBe('Jump_demo.flipbook3d');
    const text = readFileSync((await download.path())!, 'utf8');
    const back = parseDocument(text);
    expect(back.ok && back.document).toEqual(before);
  });

  it('opens an older-version file, upgrading it, as an edit that Undo takes back', async () => {
    const { page } = app;
    const before = await documentOf(page);
    await openFile('old.flipbook3d', v1Fixture);
    await expect.poll(async () => (await documentOf(page)).name).toBe('Two frames, version 1');
    const doc = await documentOf(page);
    expect(doc.version).toBe(CURRENT_VERSION);
    expect(doc.frames[0].layers.rough.strokes[0].points).toEqual([[10, 20, 0.5, 0], [30, 40, 0.75, 16]]);
    await expect.poll(() => page.locator('.toast').last().textContent()).toContain('Undo brings the previous project back.');
    // Opening over unsaved work (or dropping a file on the window by accident) lost it for good.
    await page.keyboard.press('Control+z');
    await expect.poll(() => documentOf(page)).toEqual(before);
    await page.keyboard.press('Control+y');
    await expect.poll(async () => (await documentOf(page)).name).toBe('Two frames, version 1');
  });

  it('says so when a project names reference footage this browser does not have', async () => {
    const { page } = app;
    const withRef = JSON.parse(demo);
    withRef.name = 'Rotoscope';
    withRef.reference = { kind: 'video', name: 'missing-take.webm', offset: 0, opacity: 0.5, visible: true, fit: 'contain' };
    await openFile('roto.flipbook3d', JSON.stringify(withRef));
    await expect.poll(() => page.locator('.toast').last().textContent()).toContain('"missing-take.webm" is not in this browser');
    expect((await documentOf(page)).reference?.name).toBe('missing-take.webm');
  });

  it('opens a project dropped on the window', async () => {
    const { page } = app;
    await page.evaluate((text) => {
      const dt = new DataTransfer();
      dt.items.add(new File([text], 'jump.flipbook3d', { type: 'application/json' }));
      document.querySelector('.app')!.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    }, demo);
    await expect.poll(async () => (await documentOf(page)).name).toBe('Jump (demo)');
    expect((await documentOf(page)).frames.length).toBe(19);
    await settle(page);
  });
});
