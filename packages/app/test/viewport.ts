import type { CDPSession, Page } from 'playwright-core';
import type { WorldPoint } from '@flipbook3d/core';

/** Page position of a world point in 3D viewport `index` (0 perspective, 1 drawing camera, 2 front, 3 side). */
export async function viewPixel(page: Page, index: number, p: WorldPoint): Promise<{ x: number; y: number }> {
  const r = await page.evaluate(([i, q]) => window.__flipbook3d!.app.build.viewports[i as number].project(q as WorldPoint), [index, p] as const);
  if (!r) throw new Error(`viewPixel: ${p} is behind viewport ${index}'s camera`);
  return { x: r.pixel[0], y: r.pixel[1] };
}

/** A real mouse drag (CDP input events) from `a` to `b` in `steps` moves, left button. */
export async function mouseDrag(page: Page, a: { x: number; y: number }, b: { x: number; y: number }, steps = 12): Promise<void> {
  await page.mouse.move(a.x, a.y);
  await page.mouse.down();
  await page.mouse.move(b.x, b.y, { steps });
  await page.mouse.up();
}

/** A real click at `p`. */
export async function mouseClick(page: Page, p: { x: number; y: number }): Promise<void> {
  await page.mouse.move(p.x, p.y);
  await page.mouse.down();
  await page.mouse.up();
}

/** Waits until the 3D views have rendered at least once more. */
export async function rendered(page: Page): Promise<void> {
  const before = await page.evaluate(() => window.__flipbook3d!.app.build.renders);
  await page.evaluate(() => window.__flipbook3d!.app.build.invalidate());
  await page.waitForFunction((n) => window.__flipbook3d!.app.build.renders > n, before);
}

/** A touch gesture through CDP: each finger moves from its start to its end in `steps` moves. */
export async function touchGesture(cdp: CDPSession, fingers: { from: { x: number; y: number }; to: { x: number; y: number } }[], steps = 10): Promise<void> {
  const at = (u: number) => fingers.map((f, id) => ({ x: f.from.x + (f.to.x - f.from.x) * u, y: f.from.y + (f.to.y - f.from.y) * u, id }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: at(0) });
  for (let i = 1; i <= steps; i++) await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: at(i / steps) });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
}
