/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { beforeAll, describe, expect, it } from 'vitest';
import { reddish, screenshotPixels, settle, useApp } from './browser.ts';
import { documentOf, placement, setSession, toastTexts, useLightTable } from './sheet.ts';

const app = useApp();
const demoText = readFileSync(new URL('../../../examples/jump.flipbook3d', import.meta.url), 'utf8');

beforeAll(async () => {
  await useLightTable(app.page);
  // Only the footage may be red: no onion skins, no 3D scene (its posed limbs toward the camera are red).
  await setSession(app.page, { showScene: false, onion: { ...(await app.page.evaluate(() => window.__flipbook3d!.app.session.state.onion)), enabled: false } });
});

/** Drops a 450×800 portrait picture of a red circle 400 px across on the window, as a frame from a phone video. */
async function dropPortraitCircle(name: string): Promise<void> {
  await app.page.evaluate(async (fileName) => {
    const c = new OffscreenCanvas(450, 800);
    const ctx = c.getContext('2d')!;
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, 450, 800);
    ctx.fillStyle = '#ff0000';
    ctx.beginPath();
    ctx.arc(225, 400, 200, 0, Math.PI * 2);
    ctx.fill();
    const dt = new DataTransfer();
    dt.items.add(new File([await c.convertToBlob({ type: 'image/png' })], fileName, { type: 'image/png' }));
    document.querySelector('.app')!.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  }, name);
  await expect.poll(() => app.page.evaluate(() => window.__flipbook3d!.app.reference.loaded)).toBe(name);
}

/** The red circle's bounding box on the sheet, in sheet pixels, from a screenshot. */
async function circleOnSheet(): Promise<{ left: number; top: number; width: number; height: number }> {
  await settle(app.page);
  const shot = await screenshotPixels(app.page, process.env.REFERENCE_SHOT);
  const pl = await placement(app.page);
  const cam = (await documentOf(app.page)).scene.camera;
  let [minX, minY, maxX, maxY] = [Infinity, Infinity, -Infinity, -Infinity];
  for (let y = Math.ceil(pl.top); y < pl.top + cam.height * pl.zoom; y++) {
    for (let x = Math.ceil(pl.left); x < pl.left + cam.width * pl.zoom; x++) {
      const i = (y * shot.width + x) * 4;
      if (!reddish(shot.data[i], shot.data[i + 1], shot.data[i + 2])) continue;
      [minX, minY, maxX, maxY] = [Math.min(minX, x), Math.min(minY, y), Math.max(maxX, x), Math.max(maxY, y)];
    }
  }
  return { left: (minX - pl.left) / pl.zoom, top: (minY - pl.top) / pl.zoom, width: (maxX - minX + 1) / pl.zoom, height: (maxY - minY + 1) / pl.zoom };
}

const note = () => app.page.locator('.side-panel .ref-note');

describe('reference footage of another shape than the sheet, in Chromium', () => {
  it('shows portrait footage whole at its own shape on the landscape demo sheet, centred, and says so', async () => {
    const { page } = app;
    await dropPortraitCircle('circle.png');
    // Shown 1080 high (the sheet's height) and so 607.5 wide: the circle is 540 across either way.
    const c = await circleOnSheet();
    const px = 1 / (await placement(page)).zoom;
    expect(c.width / c.height).toBeCloseTo(1, 1);
    expect(Math.abs(c.width - 540)).toBeLessThan(3 * px);
    expect(Math.abs(c.height - 540)).toBeLessThan(3 * px);
    expect(Math.abs(c.left + c.width / 2 - 960)).toBeLessThan(2 * px);
    const message = 'The 450×800 footage has another shape than the 1920×1080 sheet: it is shown whole, with bars at the sides, so it keeps its proportions. "Sheet to footage" sizes the drawing camera’s image to it.';
    expect(await toastTexts(page, 'info')).toContain(message);
    expect(await note().textContent()).toBe(message);
    expect((await documentOf(page)).reference).toMatchObject({ name: 'circle.png', fit: 'contain' });
  });

  it('stretches it to the sheet when asked, saying by how much, as one undo step', async () => {
    const { page } = app;
    await page.selectOption('.side-panel select[name=referenceFit]', 'stretch');
    const c = await circleOnSheet();
    // 400 of 450 px across the 1920 sheet, 400 of 800 down the 1080: 3.16 times wider than tall.
    expect(c.width / c.height).toBeCloseTo(3.16, 1);
    expect(await note().textContent()).toBe('The 450×800 footage is stretched to the 1920×1080 sheet: it shows 3.16× wider than it is. Fit "Whole" shows its true shape; "Sheet to footage" sizes the drawing camera’s image to it.');
    await page.locator('.side-panel select[name=referenceFit]').blur();
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).reference?.fit).toBe('contain');
  });

  it('sizes the sheet to the footage: 450×800, the circle still round and the drawing moved with it; Undo brings the old sheet back', async () => {
    const { page } = app;
    const before = await documentOf(page);
    const stroke = before.frames[0].layers.clean.strokes[0] ?? before.frames[0].layers.rough.strokes[0];
    await page.click('.side-panel button:text("Sheet to footage")');
    const after = await documentOf(page);
    expect([after.scene.camera.width, after.scene.camera.height]).toEqual([450, 800]);
    expect(await toastTexts(page, 'info')).toContain('The sheet is now 450×800, the footage’s size, and the drawings and poses moved with it. Undo brings the old sheet back.');
    expect(await note().isHidden()).toBe(true);
    const c = await circleOnSheet();
    const px = 1 / (await placement(page)).zoom;
    expect(Math.abs(c.width - 400)).toBeLessThan(3 * px);
    expect(Math.abs(c.height - 400)).toBeLessThan(3 * px);
    // The drawing moved with the footage: 656.25 px of bar gone, 800/1080 the scale.
    const moved = after.frames[0].layers.clean.strokes[0] ?? after.frames[0].layers.rough.strokes[0];
    const s = 800 / 1080;
    expect(moved.points[0][0]).toBeCloseTo((stroke.points[0][0] - 656.25) * s, 1);
    expect(moved.points[0][1]).toBeCloseTo(stroke.points[0][1] * s, 1);
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).scene.camera).toEqual(before.scene.camera);
    expect(await note().isHidden()).toBe(false);
  });

  it('opens a version 6 project over the same footage stretched, as it was drawn over, and says so', async () => {
    const { page } = app;
    const v6 = JSON.parse(demoText);
    v6.version = 6;
    v6.name = 'Roto, version 6';
    v6.reference = { kind: 'images', name: 'circle.png', offset: 0, opacity: 0.5, visible: true };
    await page.evaluate((text) => window.__flipbook3d!.app.openText(text, 'roto.flipbook3d'), JSON.stringify(v6));
    await expect.poll(async () => (await documentOf(page)).name).toBe('Roto, version 6');
    expect((await documentOf(page)).reference?.fit).toBe('stretch');
    await expect.poll(() => note().textContent()).toContain('stretched to the 1920×1080 sheet: it shows 3.16× wider than it is');
    const c = await circleOnSheet();
    expect(c.width / c.height).toBeCloseTo(3.16, 1);
  });
});
