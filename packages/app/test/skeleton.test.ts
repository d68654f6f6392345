/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { BIPED_JOINTS, BIPED_SEGMENTS, cameraFrame, gridFrame, parseDocument, planeDistance, projectPoint, serializeDocument, worldToGrid, type ProjectDocument, type WorldPoint } from '@flipbook3d/core';
import { screenshotPixels, settle, useApp, type Pixels } from './browser.ts';
import { documentOf, placement, setSession, toastTexts, toClient } from './sheet.ts';
import { mouseClick, mouseDrag, rendered, touchGesture, viewPixel } from './viewport.ts';

const app = useApp();

const DRAWING = 1;
const PERSPECTIVE = 0;

const skeletonOf = async () => (await documentOf(app.page)).scene.skeleton;
const pointAt = (doc: ProjectDocument['scene']['skeleton'], p: WorldPoint) =>
  doc.points.find((q) => q.rest.every((v, i) => Math.abs(v - p[i]) < 1e-9));

/** Orange (point), near-white (segment), accent-blue (selected) or green (plane-locked) pixels: the skeleton's own colours. */
const isSkeleton = ([r, g, b]: [number, number, number]) =>
  (r > 200 && g > 120 && b < 140) || (r > 200 && g > 200 && b > 200) || (r < 120 && g > 100 && b > 200) || (g > 170 && g > r + 80 && b < 170);

function countIn(p: Pixels, box: { x: number; y: number; w: number; h: number }, test: (c: [number, number, number]) => boolean): number {
  let n = 0;
  for (let y = Math.round(box.y); y < box.y + box.h; y++) {
    for (let x = Math.round(box.x); x < box.x + box.w; x++) {
      const i = (y * p.width + x) * 4;
      if (test([p.data[i], p.data[i + 1], p.data[i + 2]])) n++;
    }
  }
  return n;
}

const toastText = () => toastTexts(app.page);

async function setField(name: string, value: number): Promise<void> {
  const input = app.page.locator(`input[data-grid="${name}"]`);
  await input.fill(String(value));
  await input.press('Enter');
  await input.blur();
}

describe('building a skeleton in the 3D viewports', () => {
  it('opens the demo with the jump clip\'s biped and shows it in two viewports', async () => {
    const { page } = app;
    await page.getByRole('button', { name: '2 views' }).click();
    await rendered(page);
    const doc = await documentOf(page);
    expect(doc.scene.skeleton.points.map((p) => p.name).sort()).toEqual([...BIPED_JOINTS].sort());
    expect(doc.scene.skeleton.segments.length).toBe(BIPED_SEGMENTS.length);
    const shot = await screenshotPixels(page, 'test-output/skeleton-demo.png');
    // Not blank: the drawing camera's view has a figure in it (later features dress it, so any non-background colour counts).
    const rect = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[1].canvas.getBoundingClientRect().toJSON());
    const hips = await viewPixel(page, DRAWING, doc.scene.skeleton.points.find((p) => p.name === 'hips')!.rest);
    expect(hips.x).toBeGreaterThan(rect.left);
    expect(hips.x).toBeLessThan(rect.right);
    const figure = countIn(shot, { x: hips.x - 30, y: hips.y - 60, w: 60, h: 120 }, ([r, g, b]) => Math.max(r, g, b) > 120);
    expect(figure).toBeGreaterThan(150);
  });

  it('builds a small skeleton by dragging grid point to grid point, point gravity joining the segments', async () => {
    const { page } = app;
    await page.getByRole('button', { name: 'New project' }).click();
    // Building happens outside pose mode, which a new project (nothing to pose) leaves, so the views show the skeleton as built.
    expect(await page.evaluate(() => window.__flipbook3d!.app.pose.state.enabled)).toBe(false);
    await rendered(page);
    expect((await skeletonOf()).points).toEqual([]);
    // The default grid: the world XY plane, 2 m square around (0, 1, 0), 10 cm cells, facing the drawing camera.
    const at = (p: WorldPoint) => viewPixel(page, DRAWING, p);
    await page.mouse.move((await at([0, 1, 0])).x, (await at([0, 1, 0])).y);
    await page.keyboard.press('s');
    // Slightly off the grid intersections: the ends snap to them.
    const a = await at([0.012, 1.508, 0]);
    const b = await at([-0.01, 1.0, 0]);
    await mouseDrag(page, a, b);
    let sk = await skeletonOf();
    expect(sk.points.map((p) => p.rest)).toEqual([[0, 1.5, 0], [0, 1, 0]]);
    expect(sk.segments.length).toBe(1);

    // Start 6 px away from the node at (0, 1, 0): gravity starts the segment on that node.
    const nearB = await at([0, 1, 0]);
    await mouseDrag(page, { x: nearB.x + 6, y: nearB.y + 3 }, await at([0.3, 0.6, 0]));
    // End 5 px away from the top node: gravity ends it there, closing a triangle.
    const top = await at([0, 1.5, 0]);
    await mouseDrag(page, await at([0.3, 0.6, 0]), { x: top.x - 5, y: top.y + 4 });
    sk = await skeletonOf();
    expect(sk.points.length).toBe(3);
    expect(sk.segments.length).toBe(3);
    const [hi, mid, low] = [[0, 1.5, 0], [0, 1, 0], [0.3, 0.6, 0]].map((p) => pointAt(sk, p as WorldPoint)!.id);
    expect(sk.segments.map((s) => [s.a, s.b])).toEqual([[hi, mid], [mid, low], [low, hi]]);
    expect(sk.points.map((p) => p.name)).toEqual(['point 1', 'point 2', 'point 3']);
  });

  it('refuses to move a node onto its neighbour, with a message, and keeps the skeleton valid', async () => {
    const { page } = app;
    await page.keyboard.press('m');
    const at = (p: WorldPoint) => viewPixel(page, DRAWING, p);
    const before = await skeletonOf();
    await mouseDrag(page, await at([0.3, 0.6, 0]), await at([0, 1, 0]), 20);
    const after = await skeletonOf();
    expect(await toastText()).toContain('A segment needs two different places');
    for (const s of after.segments) {
      const [p, q] = [s.a, s.b].map((id) => after.points.find((x) => x.id === id)!.rest);
      expect(Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2])).toBeGreaterThan(0.05);
    }
    // A real move: the node follows the pointer across the grid and snaps to it.
    await mouseDrag(page, await at(after.points[2].rest), await at([0.4, 0.7, 0]), 10);
    expect((await skeletonOf()).points[2].rest).toEqual([0.4, 0.7, 0]);
    expect(before.points[2].rest).toEqual([0.3, 0.6, 0]);
  });

  it('moves the grid with its numeric fields and builds off-axis on it in the perspective view', async () => {
    const { page } = app;
    await setField('rotation.1', 40);
    await setField('origin.2', 0.2);
    await setField('divisions', 10);
    const grid = (await documentOf(page)).scene.grid;
    expect(grid).toEqual({ origin: [0, 1, 0.2], rotation: [0, 40, 0], width: 2, height: 2, divisions: 10 });
    await rendered(page);
    await page.keyboard.press('s');
    const mid = (await skeletonOf()).points[1];
    const from = await viewPixel(page, PERSPECTIVE, mid.rest);
    // A point on the turned grid: 0.6 m along its width, 0.4 m below its centre.
    const f = gridFrame(grid);
    const target: WorldPoint = [0, 1, 0.2].map((o, i) => o + f.u[i] * 0.6 - f.v[i] * 0.4) as WorldPoint;
    const to = await viewPixel(page, PERSPECTIVE, target);
    await mouseDrag(page, from, { x: to.x + 2, y: to.y - 2 });
    const sk = await skeletonOf();
    expect(sk.points.length).toBe(4);
    const made = sk.points[3];
    expect(planeDistance({ point: grid.origin, normal: f.normal }, made.rest)).toBeCloseTo(0, 9);
    const g = worldToGrid(f, made.rest);
    expect(g[0]).toBeCloseTo(0.6, 9);
    expect(g[1]).toBeCloseTo(-0.4, 9);
    // Off-axis: the new point is not in the world XY plane the first ones were drawn in.
    expect(Math.abs(made.rest[2])).toBeGreaterThan(0.1);
    expect(sk.segments.at(-1)).toMatchObject({ a: mid.id, b: made.id });
  });

  it("plane-locks a point to the grid's current plane from the skeleton panel", async () => {
    const { page } = app;
    const sk = await skeletonOf();
    await page.locator(`li[data-point="${sk.points[3].id}"]`).click();
    await page.locator('button[data-action=lock]').click();
    const locked = (await skeletonOf()).points[3];
    const grid = (await documentOf(page)).scene.grid;
    const f = gridFrame(grid);
    expect(locked.lock!.point).toEqual(grid.origin);
    locked.lock!.normal.forEach((v, i) => expect(v).toBeCloseTo(f.normal[i], 12));
    expect(await page.locator(`li[data-point="${locked.id}"] .badge`).textContent()).toBe('locked');
  });

  it('shows a clear cursor for each mode', async () => {
    const { page } = app;
    const cursor = () => page.evaluate(() => getComputedStyle(window.__flipbook3d!.app.build.viewports[0].canvas).cursor);
    const expected: [string, RegExp][] = [['q', /^grab$/], ['s', /^crosshair$/], ['m', /^move$/], ['x', /^url\(.*\) 10 10, not-allowed$/], ['t', /^default$/]];
    for (const [key, want] of expected) {
      await page.keyboard.press(key);
      expect(await cursor()).toMatch(want);
    }
    await page.keyboard.press('s');
  });

  it('lists the skeleton shortcuts in the help panel', async () => {
    const { page } = app;
    await page.mouse.move(5, 400);
    await page.keyboard.press('?');
    const text = await page.locator('.help').textContent();
    for (const s of ['Skeleton', 'Draw mode: drag grid point to grid point', 'Move mode', 'Delete mode', 'Grid gizmo', 'Cycle the 3D views']) expect(text).toContain(s);
    await page.keyboard.press('Escape');
  });

  it('highlights a point in the views while the pointer is over its row in the panel', async () => {
    const { page } = app;
    const sk = await skeletonOf();
    await page.locator(`li[data-point="${sk.points[1].id}"]`).hover();
    expect(await page.evaluate(() => window.__flipbook3d!.app.build.tool.highlight.hoverPoint)).toBe(sk.points[1].id);
    await page.locator(`li[data-segment="${sk.segments[0].id}"]`).hover();
    expect(await page.evaluate(() => window.__flipbook3d!.app.build.tool.highlight)).toMatchObject({ hoverPoint: null, hoverSegment: sk.segments[0].id });
    await rendered(page);
    const shot = await screenshotPixels(page);
    const [a, b] = [sk.segments[0].a, sk.segments[0].b].map((id) => sk.points.find((p) => p.id === id)!.rest);
    const mid = await viewPixel(page, DRAWING, [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2]);
    const yellow = ([r, g, bl]: [number, number, number]) => r > 200 && g > 180 && bl < 120;
    expect(countIn(shot, { x: mid.x - 4, y: mid.y - 4, w: 9, h: 9 }, yellow)).toBeGreaterThan(5);
    await page.mouse.move(5, 400);
  });

  it('renames a point from the panel, refusing a name another point has', async () => {
    const { page } = app;
    const sk = await skeletonOf();
    await page.locator(`li[data-point="${sk.points[0].id}"]`).click();
    const name = page.locator('input[aria-label="Point name"]');
    await name.fill('head');
    await name.press('Enter');
    expect((await skeletonOf()).points[0].name).toBe('head');
    expect(await page.locator(`li[data-point="${sk.points[0].id}"]`).textContent()).toBe('1head');
    await name.fill('point 2');
    await name.press('Enter');
    expect((await skeletonOf()).points[0].name).toBe('head');
    expect(await toastText()).toContain('Another point is already called "point 2".');
    await name.blur();
  });

  it('deletes a segment in delete mode and brings it back with undo', async () => {
    const { page } = app;
    const before = await skeletonOf();
    await page.mouse.move(100, 100);
    await page.keyboard.press('x');
    const seg = before.segments[0];
    const [p, q] = [seg.a, seg.b].map((id) => before.points.find((x) => x.id === id)!.rest);
    const midpoint: WorldPoint = [(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2];
    await mouseClick(page, await viewPixel(page, DRAWING, midpoint));
    const after = await skeletonOf();
    expect(after.segments.map((s) => s.id)).toEqual(before.segments.slice(1).map((s) => s.id));
    expect(after.points).toEqual(before.points);
    await page.keyboard.press('Control+z');
    expect(await skeletonOf()).toEqual(before);
  });

  it('draws the skeleton where it is in both views (screenshot)', async () => {
    const { page } = app;
    await rendered(page);
    const shot = await screenshotPixels(page, 'test-output/skeleton-built.png');
    const sk = await skeletonOf();
    for (const view of [DRAWING, PERSPECTIVE]) {
      for (const p of sk.points) {
        const px = await viewPixel(page, view, p.rest);
        expect(countIn(shot, { x: px.x - 4, y: px.y - 4, w: 9, h: 9 }, isSkeleton), `point ${p.name} in view ${view}`).toBeGreaterThan(10);
      }
    }
    // Each node carries its number from the skeleton panel's list, beside it.
    const labels = page.locator('.view3d').first().locator('.view3d-labels span');
    expect(await labels.allTextContents()).toEqual(sk.points.map((_, i) => String(i + 1)));
    const first = await labels.first().boundingBox();
    // The first view in the page is the drawing camera's.
    const p0 = await viewPixel(page, DRAWING, sk.points[0].rest);
    expect(Math.hypot(first!.x - p0.x, first!.y + first!.height - p0.y)).toBeLessThan(20);
    // Away from the skeleton the views are not painted over: the corner of each view is background.
    const rect = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].canvas.getBoundingClientRect().toJSON());
    expect(countIn(shot, { x: rect.right - 40, y: rect.bottom - 40, w: 30, h: 30 }, isSkeleton)).toBe(0);
  });

  it('restores the skeleton, its lock and the grid after a reload', async () => {
    const { page } = app;
    const before = await documentOf(page);
    await page.evaluate(() => window.__flipbook3d!.app.autosave.flush());
    await page.reload();
    await page.waitForFunction(() => !!window.__flipbook3d);
    await settle(page);
    const after = await documentOf(page);
    expect(after.scene.skeleton).toEqual(before.scene.skeleton);
    expect(after.scene.grid).toEqual(before.scene.grid);
    expect(after.scene.skeleton.points[3].lock).not.toBeNull();
  });
});

describe('the grid gizmo, the drawing camera, mirroring and templates', () => {
  it('moves the grid by dragging the gizmo, as one undo step', async () => {
    const { page } = app;
    await page.getByRole('button', { name: '2 views' }).click();
    const grid0 = (await documentOf(page)).scene.grid;
    const o = await viewPixel(page, PERSPECTIVE, grid0.origin);
    await page.mouse.move(o.x, o.y);
    await page.keyboard.press('t');
    await rendered(page);
    // Find the gizmo's X arrow by hovering along the world X axis's image, as a user would.
    const ex = await viewPixel(page, PERSPECTIVE, [grid0.origin[0] + 1, grid0.origin[1], grid0.origin[2]]);
    const len = Math.hypot(ex.x - o.x, ex.y - o.y);
    const dir = { x: (ex.x - o.x) / len, y: (ex.y - o.y) / len };
    let grip: { x: number; y: number } | null = null;
    for (let d = 20; d < 200 && !grip; d += 4) {
      const p = { x: o.x + dir.x * d, y: o.y + dir.y * d };
      await page.mouse.move(p.x, p.y);
      if ((await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].gizmo.axis)) === 'X') grip = p;
    }
    if (!grip) throw new Error('no X arrow found along the x axis');
    await mouseDrag(page, grip, { x: grip.x + dir.x * 60, y: grip.y + dir.y * 60 }, 10);
    const grid1 = (await documentOf(page)).scene.grid;
    expect(grid1.origin[0]).toBeGreaterThan(grid0.origin[0] + 0.05);
    expect(grid1.origin[1]).toBeCloseTo(grid0.origin[1], 6);
    expect(grid1.origin[2]).toBeCloseTo(grid0.origin[2], 6);
    expect(grid1.rotation).toEqual(grid0.rotation);
    expect(await page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Move grid');
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).scene.grid).toEqual(grid0);
  });

  it('turns the grid with the gizmo (T again switches to turning), as one undo step', async () => {
    const { page } = app;
    const grid0 = (await documentOf(page)).scene.grid;
    const o = await viewPixel(page, PERSPECTIVE, grid0.origin);
    await page.mouse.move(o.x, o.y);
    await page.keyboard.press('t');
    expect(await page.evaluate(() => window.__flipbook3d!.app.build.skel.state.gizmo)).toBe('rotate');
    await rendered(page);
    // Find a rotation ring by hovering around the grid's origin.
    let grip: { x: number; y: number; axis: string } | null = null;
    for (let r = 30; r < 160 && !grip; r += 6) {
      for (let k = 0; k < 16 && !grip; k++) {
        const p = { x: o.x + r * Math.cos((k * Math.PI) / 8), y: o.y + r * Math.sin((k * Math.PI) / 8) };
        await page.mouse.move(p.x, p.y);
        const axis = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].gizmo.axis);
        if (axis === 'X' || axis === 'Y' || axis === 'Z') grip = { ...p, axis };
      }
    }
    if (!grip) throw new Error('no rotation ring found');
    // Drag across the ring, perpendicular to the line from the centre.
    const dx = grip.x - o.x;
    const dy = grip.y - o.y;
    const l = Math.hypot(dx, dy);
    await mouseDrag(page, grip, { x: grip.x - (dy / l) * 50, y: grip.y + (dx / l) * 50 }, 10);
    const grid1 = (await documentOf(page)).scene.grid;
    expect(grid1.origin).toEqual(grid0.origin);
    expect(Math.max(...grid1.rotation.map((v, i) => Math.abs(v - grid0.rotation[i])))).toBeGreaterThan(5);
    expect(await page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Turn grid');
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).scene.grid).toEqual(grid0);
    await page.keyboard.press('t');
  });

  it('snaps the grid to the world axes with one click', async () => {
    const { page } = app;
    await page.locator('button[data-snap=XZ]').click();
    expect((await documentOf(page)).scene.grid.rotation).toEqual([-90, 0, 0]);
    await page.locator('button[data-snap=XY]').click();
    expect((await documentOf(page)).scene.grid.rotation).toEqual([0, 0, 0]);
  });

  it('orbits the perspective view with the right button and saves it as the drawing camera with a lens', async () => {
    const { page } = app;
    await page.keyboard.press('s');
    const rect = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].canvas.getBoundingClientRect().toJSON());
    const before = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].pose());
    const c = { x: rect.left + rect.width / 2, y: rect.top + rect.height / 2 };
    await page.mouse.move(c.x, c.y);
    await page.mouse.down({ button: 'right' });
    await page.mouse.move(c.x + 120, c.y + 30, { steps: 10 });
    await page.mouse.up({ button: 'right' });
    const after = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].pose());
    expect(Math.hypot(...after.position.map((v, i) => v - before.position[i]))).toBeGreaterThan(0.5);
    // The orbit keeps the distance to the target.
    const dist = (p: typeof before) => Math.hypot(...p.position.map((v, i) => v - p.target[i]));
    expect(dist(after)).toBeCloseTo(dist(before), 6);

    await page.locator('select[aria-label=Lens]').selectOption('35');
    await page.locator('.view3d').nth(1).getByRole('button', { name: 'Use as drawing camera' }).click();
    const cam = (await documentOf(page)).scene.camera;
    expect(cam.projection).toBe('perspective');
    if (cam.projection !== 'perspective') return;
    expect(cam.fovY).toBeCloseTo((2 * Math.atan(12 / 35) * 180) / Math.PI, 2);
    cam.position.forEach((v, i) => expect(v).toBeCloseTo(after.position[i], 3));
    expect([cam.width, cam.height]).toEqual([1920, 1080]);
    // The drawing-camera view now looks from there: the grid's origin projects to the same place in both.
    await rendered(page);
    expect(await page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Set drawing camera');

    await page.locator('select[aria-label="Drawing camera projection"]').selectOption('orthographic');
    await page.locator('.view3d').nth(1).getByRole('button', { name: 'Use as drawing camera' }).click();
    const ortho = (await documentOf(page)).scene.camera;
    expect(ortho.projection).toBe('orthographic');
    // Pressing the view's buttons never reaches the skeleton tool.
    expect(await toastText()).not.toContain('Start a segment');
    await page.keyboard.press('Control+z');
    await page.keyboard.press('Control+z');
    expect((await documentOf(page)).scene.camera.position).toEqual([0, 1, 6]);
  });

  it('mirrors selected points across x = 0, copying their segments', async () => {
    const { page } = app;
    const sk = await skeletonOf();
    const low = pointAt(sk, [0.4, 0.7, 0])!;
    await page.locator(`li[data-point="${low.id}"]`).click();
    await page.locator('button[data-action=mirror]').click();
    const after = await skeletonOf();
    expect(after.points.length).toBe(sk.points.length + 1);
    const copy = after.points.at(-1)!;
    expect(copy.rest).toEqual([-0.4, 0.7, 0]);
    // The low point's segments to points on the plane x = 0 are mirrored too.
    const onPlane = sk.segments.filter((s) => [s.a, s.b].includes(low.id)).filter((s) => {
      const other = sk.points.find((p) => p.id === (s.a === low.id ? s.b : s.a))!;
      return other.rest[0] === 0;
    });
    expect(after.segments.length).toBe(sk.segments.length + onPlane.length);
  });

  it('loads the desk lamp template, replacing the skeleton after asking, then the biped with its pelvis as one rigid body, and undo brings the old one back', async () => {
    const { page } = app;
    const before = await skeletonOf();
    page.once('dialog', (d) => void d.accept());
    await page.locator('select[aria-label="Skeleton template"]').selectOption('lamp');
    await page.getByRole('button', { name: 'Load', exact: true }).click();
    const lamp = await skeletonOf();
    expect(lamp.points.map((p) => p.name)).toEqual(['baseBack', 'baseFront', 'pivot', 'elbow', 'headHinge', 'shade']);
    expect(lamp.segments.length).toBe(6);
    expect(await page.locator('ol[data-list=points] li').count()).toBe(6);
    // Loading frames the views on the new skeleton: every point is in view, and it fills a fair part of it.
    const rect = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].canvas.getBoundingClientRect().toJSON());
    const xs: number[] = [];
    for (const p of lamp.points) {
      const px = await viewPixel(page, PERSPECTIVE, p.rest);
      expect(px.x).toBeGreaterThan(rect.left);
      expect(px.x).toBeLessThan(rect.right);
      expect(px.y).toBeGreaterThan(rect.top);
      expect(px.y).toBeLessThan(rect.bottom);
      xs.push(px.x);
    }
    expect(Math.max(...xs) - Math.min(...xs)).toBeGreaterThan(rect.width / 6);
    expect(lamp.rigidGroups ?? []).toEqual([]);
    // The human biped comes with its pelvis as one rigid body, for the sequence solve.
    page.once('dialog', (d) => void d.accept());
    await page.locator('select[aria-label="Skeleton template"]').selectOption('biped');
    await page.getByRole('button', { name: 'Load', exact: true }).click();
    const biped = await skeletonOf();
    const id = (name: string) => biped.points.find((p) => p.name === name)!.id;
    expect(biped.rigidGroups).toEqual([{ joint: id('hips'), segments: [[id('hips'), id('leftHip')], [id('hips'), id('rightHip')]] }]);
    await page.keyboard.press('Control+z');
    await page.keyboard.press('Control+z');
    expect(await skeletonOf()).toEqual(before);
  });

  it('lists the rigid bodies, makes one of segments meeting at a point, removes one, each an undo step', async () => {
    const { page } = app;
    page.once('dialog', (d) => void d.accept());
    await page.locator('select[aria-label="Skeleton template"]').selectOption('biped');
    await page.getByRole('button', { name: 'Load', exact: true }).click();
    const biped = await skeletonOf();
    const id = (name: string) => biped.points.find((p) => p.name === name)!.id;
    const seg = (a: string, b: string) => biped.segments.find((x) => (x.a === id(a) && x.b === id(b)) || (x.a === id(b) && x.b === id(a)))!.id;
    const rows = page.locator('ol[data-list=bodies] li');
    await expect.poll(() => rows.count()).toBe(1);
    expect(await rows.first().textContent()).toContain('at hips:');
    // A row selects its body's segments.
    await rows.first().click();
    expect(await page.locator('ol[data-list=segments] li.selected').count()).toBe(2);
    // Both collar bones, meeting at the chest, become a body.
    await page.locator(`li[data-segment="${seg('chest', 'leftShoulder')}"]`).click();
    await page.locator(`li[data-segment="${seg('chest', 'rightShoulder')}"]`).click({ modifiers: ['Shift'] });
    await page.locator('button[data-action=rigid-body]').click();
    const made = await skeletonOf();
    expect(made.rigidGroups?.[1]).toEqual({ joint: id('chest'), segments: [[id('chest'), id('leftShoulder')], [id('chest'), id('rightShoulder')]] });
    await expect.poll(() => rows.count()).toBe(2);
    expect(await page.evaluate(() => window.__flipbook3d!.app.store.undoLabel)).toBe('Make rigid body');
    // A shin and a forearm do not meet: refused, with a message, and nothing changes.
    await page.locator(`li[data-segment="${seg('leftKnee', 'leftAnkle')}"]`).click();
    await page.locator(`li[data-segment="${seg('leftElbow', 'leftWrist')}"]`).click({ modifiers: ['Shift'] });
    await page.locator('button[data-action=rigid-body]').click();
    expect(await toastText()).toContain('Select two or more segments that meet at one point');
    expect(await skeletonOf()).toEqual(made);
    await page.getByRole('button', { name: 'Remove rigid body 1' }).click();
    expect((await skeletonOf()).rigidGroups).toEqual([made.rigidGroups![1]]);
    await expect.poll(() => rows.count()).toBe(1);
    await page.keyboard.press('Control+z');
    expect(await skeletonOf()).toEqual(made);
  });

  it('shows the skeleton behind the drawing on the light table, through the drawing camera', async () => {
    const { page } = app;
    await page.getByRole('button', { name: 'Light table' }).click();
    await setSession(page, { showScene: true });
    await page.keyboard.press('0');
    await settle(page);
    const doc = await documentOf(page);
    const shot = await screenshotPixels(page, 'test-output/skeleton-light-table.png');
    const pl = await placement(page);
    const frame = cameraFrame(doc.scene.camera);
    // Orange points, green for the plane-locked one.
    const orange = ([r, g, b]: [number, number, number]) => (r > 180 && g > 100 && g < 190 && b < 120) || (g > 140 && g > r + 60 && g > b + 30);
    let seen = 0;
    for (const p of doc.scene.skeleton.points) {
      const px = projectPoint(frame, p.rest)!;
      const c = toClient(pl, px[0], px[1]);
      if (countIn(shot, { x: c.x - 3, y: c.y - 3, w: 7, h: 7 }, orange) > 3) seen++;
    }
    expect(seen).toBe(doc.scene.skeleton.points.length);
  });

  it('draws with one finger and pinch-zooms with two on a touch screen', async () => {
    const { page, cdp } = app;
    await page.getByRole('button', { name: '2 views' }).click();
    await page.locator('button[data-snap=XY]').click();
    await setField('origin.2', 0);
    await page.keyboard.press('s');
    await rendered(page);
    const before = await skeletonOf();
    const a = await viewPixel(page, DRAWING, [-0.6, 1.6, 0]);
    const b = await viewPixel(page, DRAWING, [-0.6, 1.2, 0]);
    await touchGesture(cdp, [{ from: a, to: b }]);
    const drawn = await skeletonOf();
    expect(drawn.segments.length).toBe(before.segments.length + 1);
    expect(drawn.points.slice(-2).map((p) => p.rest.map((v) => Math.round(v * 10) / 10))).toEqual([[-0.6, 1.6, 0], [-0.6, 1.2, 0]]);

    const pose0 = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].pose());
    const rect = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].canvas.getBoundingClientRect().toJSON());
    const c = { x: rect.left + rect.width / 2, y: rect.top + rect.height / 2 };
    await touchGesture(cdp, [
      { from: { x: c.x - 30, y: c.y }, to: { x: c.x - 120, y: c.y } },
      { from: { x: c.x + 30, y: c.y }, to: { x: c.x + 120, y: c.y } },
    ]);
    const pose1 = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].pose());
    const dist = (p: typeof pose0) => Math.hypot(...p.position.map((v, i) => v - p.target[i]));
    expect(dist(pose1)).toBeLessThan(dist(pose0) * 0.8);
    expect((await skeletonOf()).segments.length).toBe(drawn.segments.length);
  });

  it('deletes the selected point with the Delete key over a 3D view, and Escape clears the selection', async () => {
    const { page } = app;
    const before = await skeletonOf();
    const last = before.points.at(-1)!;
    await page.locator(`li[data-point="${last.id}"]`).click();
    const rect = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].canvas.getBoundingClientRect().toJSON());
    const c = { x: rect.left + rect.width - 20, y: rect.top + rect.height - 20 };
    await page.mouse.move(c.x, c.y);
    await page.keyboard.press('Delete');
    const after = await skeletonOf();
    expect(after.points.map((p) => p.id)).toEqual(before.points.slice(0, -1).map((p) => p.id));
    expect(after.segments.length).toBe(before.segments.length - 1);
    await page.keyboard.press('Control+z');
    expect(await skeletonOf()).toEqual(before);
    await page.locator(`li[data-point="${last.id}"]`).click();
    await page.mouse.move(c.x, c.y);
    await page.keyboard.press('Escape');
    expect(await page.evaluate(() => window.__flipbook3d!.app.build.skel.state.points.size)).toBe(0);
  });

  it('lets go of the costume on a deleted point\'s segments, saying so, and the project still opens', async () => {
    // Left on the removed segments, the pieces made the project one that could not be opened
    // again: the autosave was refused at the next reload, and the next edit overwrote it.
    const { page } = app;
    await page.evaluate((text) => window.__flipbook3d!.app.openText(text, 'jump.flipbook3d'), readFileSync(new URL('../../../examples/jump.flipbook3d', import.meta.url), 'utf8'));
    const beforeDoc = await documentOf(page);
    const wrist = beforeDoc.scene.skeleton.points.find((p) => p.name === 'rightWrist')!;
    const gone = beforeDoc.scene.skeleton.segments.filter((seg) => seg.a === wrist.id || seg.b === wrist.id).map((seg) => seg.id);
    const pieces = beforeDoc.scene.objects.filter((o) => o.parent?.kind === 'segment' && gone.includes(o.parent.id));
    expect(pieces.length).toBeGreaterThan(1);
    await page.locator(`li[data-point="${wrist.id}"]`).click();
    const rect = await page.evaluate(() => window.__flipbook3d!.app.build.viewports[0].canvas.getBoundingClientRect().toJSON());
    await page.mouse.move(rect.left + rect.width - 20, rect.top + rect.height - 20);
    await page.keyboard.press('Delete');
    await expect.poll(toastText).toContain(`${pieces.length} costume pieces ${pieces.map((o) => `"${o.name}"`).slice(0, 3).join(', ')}`);
    expect(await toastText()).toContain('were on a segment that is gone and now stand in the world where they were at rest');
    const after = await documentOf(page);
    expect(after.scene.objects.filter((o) => pieces.some((p) => p.id === o.id)).map((o) => o.parent)).toEqual(pieces.map(() => null));
    expect(parseDocument(serializeDocument(after)).ok).toBe(true);
    await page.keyboard.press('Control+z');
    expect(await documentOf(page)).toEqual(beforeDoc);
  });
});
