import { describe, expect, it } from 'vitest';
import { line, penStroke, useApp } from './browser.ts';
import { documentOf, placement, sessionOf, toastTexts, toClient } from './sheet.ts';

const app = useApp();

const toasts = () => toastTexts(app.page);
const posing = () => app.page.evaluate(() => window.__flipbook3d!.app.pose.state.enabled);
const strokes = async () => {
  const doc = await documentOf(app.page);
  const f = doc.frames[(await sessionOf(app.page)).frame];
  return f.layers.rough.strokes.length + f.layers.clean.strokes.length;
};

async function drawAcross(): Promise<void> {
  const pl = await placement(app.page);
  const a = toClient(pl, 200, 200);
  const b = toClient(pl, 700, 260);
  await penStroke(app.cdp, line(a.x, a.y, b.x, b.y, 16, () => 0.6));
}

describe('the editor\'s controls in Chromium, as an animator meets them in the first hour', () => {
  it('hands the keys back once a 3D view\'s camera is picked: → flips the page, not the view again', async () => {
    const { page } = app;
    // The demo opens posed beside one 3D view.
    const picker = page.locator('.view3d-kind').first();
    // Pressed, then an option picked (headless Chromium's popup takes no clicks, so the pick is
    // made as a script would).
    const box = (await picker.boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.up();
    await page.keyboard.press('Escape');
    await picker.selectOption('front');
    const before = (await sessionOf(page)).frame;
    await page.keyboard.press('ArrowRight');
    expect((await sessionOf(page)).frame).toBe(before + 1);
    expect(await picker.inputValue()).toBe('front');
    await page.keyboard.press('ArrowLeft');
    // Worked from the keyboard it keeps the focus, and the arrows step on through its options.
    await picker.focus();
    await page.keyboard.press('ArrowDown');
    const once = await picker.inputValue();
    await page.keyboard.press('ArrowDown');
    expect(await picker.inputValue()).not.toBe(once);
    expect((await sessionOf(page)).frame).toBe(before);
  });

  it('asks before a 3D view becomes the drawing camera over posed drawings, and says what it did', async () => {
    const { page } = app;
    const camera = (await documentOf(page)).scene.camera;
    const use = page.locator('.view3d').first().getByRole('button', { name: 'Use as drawing camera' });
    let asked = '';
    page.once('dialog', (d) => {
      asked = d.message();
      void d.dismiss();
    });
    await use.click();
    expect(asked).toContain('19 drawings are posed through the current drawing camera');
    expect((await documentOf(page)).scene.camera).toEqual(camera);
    page.once('dialog', (d) => void d.accept());
    await use.click();
    expect((await documentOf(page)).scene.camera).not.toEqual(camera);
    expect(await toasts()).toContain('The 19 posed drawings no longer line up with their poses');
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).scene.camera).toEqual(camera);
  });

  it('shows the frame rate in force after refusing one', async () => {
    const { page } = app;
    const field = page.locator('.side-panel label.field', { hasText: 'Frame rate' }).locator('input');
    await field.fill('0');
    await field.press('Tab');
    expect(await toasts()).toContain('The frame rate must be from 1 to 120 fps.');
    expect(await field.inputValue()).toBe(String((await documentOf(page)).scene.fps));
  });

  it('refuses an exposure the project could then not export, saying how long it may be, and takes that one', async () => {
    const { page } = app;
    await page.evaluate(() => window.__flipbook3d!.app.session.set({ frame: 0 }));
    const field = page.locator('.side-panel label.field', { hasText: 'Exposure' }).locator('input');
    const before = await documentOf(page);
    const others = before.frames.slice(1).reduce((n, f) => n + f.hold, 0);
    await field.fill('1000000000');
    await field.press('Enter');
    expect(await toasts()).toContain(`Exposure: at most ${1_000_000 - others} frames here; longer, the animation would run past the 1000000 frames an export can hold.`);
    expect((await documentOf(page)).frames[0].hold).toBe(before.frames[0].hold);
    expect(await field.inputValue()).toBe(String(before.frames[0].hold));
    await field.fill(String(1_000_000 - others));
    await field.press('Enter');
    expect((await documentOf(page)).frames[0].hold).toBe(1_000_000 - others);
    await field.blur();
    // H holds it a frame longer, but not past that either.
    await page.keyboard.press('h');
    expect((await documentOf(page)).frames[0].hold).toBe(1_000_000 - others);
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).frames[0].hold).toBe(before.frames[0].hold);
  });

  it('shows the construction grid in force after refusing a size for it', async () => {
    const { page } = app;
    const field = page.locator('input[data-grid="divisions"]');
    await field.fill('0');
    await field.press('Tab');
    // Refused: a grid needs at least one division.
    expect((await documentOf(page)).scene.grid.divisions).toBeGreaterThan(0);
    expect(await field.inputValue()).toBe(String((await documentOf(page)).scene.grid.divisions));
  });

  it('leaves pose mode when a drawing tool is picked, so the pen draws again', async () => {
    const { page } = app;
    expect(await posing()).toBe(true);
    const before = await strokes();
    // Drawn in pose mode, the pen only poses: nothing is drawn.
    await drawAcross();
    expect(await strokes()).toBe(before);
    await page.keyboard.press('b');
    expect(await posing()).toBe(false);
    expect(await toasts()).toContain('Pose mode is off, so the pen draws again');
    await drawAcross();
    expect(await strokes()).toBe(before + 1);
    await page.keyboard.press('Control+z');
  });

  it('keeps the shortcuts from the project behind an open dialog, and Escape closes each', async () => {
    const { page } = app;
    const frames = async () => (await documentOf(page)).frames.length;
    const n = await frames();
    const dialogs: [string, () => Promise<void>][] = [
      ['.shot-dialog', () => page.locator('button[data-action="open-shot"]').click()],
      ['.interchange', () => page.click('button[aria-label="Import and export"]')],
      ['.help', () => page.keyboard.press('?')],
    ];
    for (const [selector, open] of dialogs) {
      await open();
      expect(await page.locator(selector).isVisible()).toBe(true);
      // N used to add a frame under the Shot dialog.
      await page.keyboard.press('n');
      expect(await frames()).toBe(n);
      await page.keyboard.press('Escape');
      expect(await page.locator(selector).isHidden()).toBe(true);
    }
  });

  it('refuses Ctrl+Z halfway through an erase, and the erase ends as one undo step', async () => {
    const { page } = app;
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.keyboard.press('b');
    await drawAcross();
    const drawn = await strokes();
    await page.keyboard.press('e');
    const pl = await placement(page);
    const a = toClient(pl, 450, 120), b = toClient(pl, 450, 340);
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    await page.mouse.move((a.x + b.x) / 2, (a.y + b.y) / 2, { steps: 4 });
    await page.keyboard.press('Control+z');
    expect(await toasts()).toContain('Let go first');
    await page.mouse.move(b.x, b.y, { steps: 4 });
    await page.mouse.up();
    // Cut in two by the eraser, the half-erase never an undo step of its own, and nothing thrown.
    expect(await strokes()).toBe(drawn + 1);
    expect(errors).toEqual([]);
    await page.keyboard.press('Control+z');
    expect(await strokes()).toBe(drawn);
    await page.keyboard.press('Control+z');
    expect(await strokes()).toBe(drawn - 1);
    await page.keyboard.press('b');
  });

  it('starts a new project as one undo step, out of pose mode, and its pose panel follows the skeleton that comes', async () => {
    const { page } = app;
    await page.keyboard.press('a');
    expect(await posing()).toBe(true);
    await page.getByRole('button', { name: 'New project' }).click();
    expect((await documentOf(page)).frames.length).toBe(1);
    // Nothing to pose in a blank project, and pose mode kept the pen from drawing.
    expect(await posing()).toBe(false);
    expect(await toasts()).toContain('Undo brings the previous one back');
    const status = page.locator('.pose-panel');
    await expect.poll(() => status.textContent()).toContain('No skeleton yet');
    await page.locator('select[aria-label="Skeleton template"]').selectOption('biped');
    await page.getByRole('button', { name: 'Load', exact: true }).click();
    await page.keyboard.press('a');
    expect(await posing()).toBe(true);
    await expect.poll(() => status.textContent()).toContain('Frame 1:');
    expect(await status.textContent()).not.toContain('No skeleton yet');
    // Undo: the template, then the new project, which brings the demo back.
    await page.keyboard.press('Control+z');
    await page.keyboard.press('Control+z');
    const doc = await documentOf(page);
    expect([doc.name, doc.frames.length]).toEqual(['Jump (demo)', 19]);
  });

  it('sets the exposure of the drawing it was typed on when the frame changes before it is committed, then shows the new drawing\'s', async () => {
    const { page } = app;
    await page.evaluate(() => window.__flipbook3d!.app.session.set({ frame: 0 }));
    const field = page.locator('.side-panel label.field', { hasText: 'Exposure' }).locator('input');
    const holds = async () => (await documentOf(page)).frames.slice(0, 4).map((f) => f.hold);
    const [h0, h1, h2, h3] = await holds();
    // The strip takes the frame on the press, before the field is let go and commits: the
    // exposure typed for drawing 1 used to go to drawing 3.
    await field.fill(String(h0 + 1));
    await page.locator('.strip-cell').nth(2).click();
    expect(await holds()).toEqual([h0 + 1, h1, h2, h3]);
    expect(await field.inputValue()).toBe(String(h2));
    // Committed with Enter, which keeps the focus, then typed again after a flip to the next
    // drawing (as the → key does when no field has the focus): each drawing gets its own.
    await field.fill(String(h2 + 2));
    await field.press('Enter');
    await page.evaluate(() => {
      const { player } = window.__flipbook3d!.app;
      player.startScan(1);
      player.stopScan();
    });
    expect(await field.evaluate((el) => el === document.activeElement)).toBe(true);
    expect(await field.inputValue()).toBe(String(h3));
    await field.fill(String(h3 + 3));
    await field.press('Enter');
    expect(await holds()).toEqual([h0 + 1, h1, h2 + 2, h3 + 3]);
  });
});
