/// <reference types="node" />
/// <reference path="../../core/src/formats/gltf/gltf-validator.d.ts" />
import { readFileSync } from 'node:fs';
import type { Mesh, MeshBasicMaterial } from 'three';
import { describe, expect, it } from 'vitest';
import { newDocument, serializeDocument, type ProjectDocument, type Stroke } from '@flipbook3d/core';
import { expectGltfValid, loadGltfThree } from '../../core/test-support/exportReaders.ts';
import { settle, useApp } from './browser.ts';
import { documentOf } from './sheet.ts';

const app = useApp();

const bar = (id: string, from: [number, number], to: [number, number]): Stroke => ({
  id,
  color: '#808080',
  size: 30,
  points: Array.from({ length: 9 }, (_, i) => [from[0] + ((to[0] - from[0]) * i) / 8, from[1] + ((to[1] - from[1]) * i) / 8, 0.5, 16 * i]),
});

/**
 * Two drawings on the 1920 x 1080 sheet, clean layer: a horizontal bar held two frames, then a
 * vertical bar. The 320 x 180 shot preview is the sheet at 1/6, so through the drawing camera the
 * first bar's middle is at (100, 50) and the second's at (233, 83).
 */
function twoDrawings(): ProjectDocument {
  const doc = newDocument('a', 'Cels');
  doc.frames = [
    { id: 'a', hold: 2, layers: { rough: { strokes: [] }, clean: { strokes: [bar('h', [300, 300], [900, 300])] } } },
    { id: 'b', hold: 1, layers: { rough: { strokes: [] }, clean: { strokes: [bar('v', [1400, 200], [1400, 800])] } } },
  ];
  return doc;
}
const H_BAR = { x: 100, y: 50 };
const V_BAR = { x: 233, y: 83 };

/** The shot preview's mean colour in a 3 x 3 square around `p`, at screen frame `t`. */
async function shotColour(t: number, p: { x: number; y: number }): Promise<[number, number, number]> {
  return app.page.evaluate(([time, x, y]) => {
    const shot = window.__flipbook3d!.app.costume.shot;
    shot.seek(time);
    const view = shot.element.querySelector('canvas.shot-view') as HTMLCanvasElement;
    const d = view.getContext('2d')!.getImageData(x - 1, y - 1, 3, 3).data;
    const sum = [0, 0, 0];
    for (let i = 0; i < d.length; i += 4) for (let c = 0; c < 3; c++) sum[c] += d[i + c] / 9;
    return sum as [number, number, number];
  }, [t, p.x, p.y] as const);
}
const isStroke = ([r, g, b]: number[]) => Math.abs(r - 128) < 24 && Math.abs(g - 128) < 24 && Math.abs(b - 128) < 24;
const isRedStroke = ([r, g, b]: number[]) => Math.abs(r - 128) < 24 && g < 30 && b < 30;

async function selected(): Promise<string> {
  return app.page.evaluate(() => window.__flipbook3d!.app.costume.session.state.selected!);
}
async function gotoFrame(i: number): Promise<void> {
  await app.page.evaluate((f) => window.__flipbook3d!.app.session.set({ frame: f }), i);
  await settle(app.page);
}

describe('cel layers', () => {
  it('adds a cel of the clean drawings where the drawing camera sees the sheet, and it plays the flipbook frame by frame in the shot', async () => {
    const { page } = app;
    await page.evaluate((text) => window.__flipbook3d!.app.openText(text, 'cels.flipbook3d'), serializeDocument(twoDrawings()));
    await settle(page);
    await page.locator('select.costume-kind').selectOption('cel');
    await page.locator('[data-action=add-object]').click();
    const id = await selected();
    const doc = await documentOf(page);
    const cel = doc.scene.objects.find((o) => o.id === id)!;
    // The default camera: 6 m from its target, 35° tall, 16:9.
    expect(cel.shape).toEqual({ kind: 'cel', layer: 'clean', width: expect.closeTo(((2 * 6 * Math.tan((17.5 * Math.PI) / 180)) * 16) / 9, 9), offset: 0, overlay: false });
    expect(cel.transform.position).toEqual([0, 1, 0]);
    expect(cel.transform.rotation.map((a) => a + 0)).toEqual([0, 0, 0]);

    // In the editor's views the plane's picture is the drawing on the current frame.
    const texel = (x: number, y: number) => page.evaluate(([oid, px, py]) => {
      const node = window.__flipbook3d!.app.costume.layer.nodeOf(oid as string) as unknown as { material: { map: { image: HTMLCanvasElement } } };
      return node.material.map.image.getContext('2d')!.getImageData(px as number, py as number, 1, 1).data[3];
    }, [id, x, y] as const);
    expect([await texel(600, 300), await texel(1400, 500)]).toEqual([255, 0]);
    await gotoFrame(1);
    expect([await texel(600, 300), await texel(1400, 500)]).toEqual([0, 255]);

    await page.locator('[data-action=open-shot]').click();
    await page.locator('select[data-field=shotSize]').selectOption('0'); // 320 x 180
    // Drawing a is held two screen frames, then b: the bars show and go exactly then.
    const seen = [];
    for (const t of [0, 1, 2]) seen.push([isStroke(await shotColour(t, H_BAR)), isStroke(await shotColour(t, V_BAR))]);
    expect(seen).toEqual([[true, false], [true, false], [false, true]]);
    await page.locator('[data-action=shot-close]').click();
  });

  it('keys the cel\'s colour like any object\'s: grey strokes on the first drawing turn red by the second', async () => {
    const { page } = app;
    await gotoFrame(0);
    await page.locator('[data-key=color]').click(); // a white key: the strokes' own colour
    await gotoFrame(1);
    await page.locator('input[data-field=color]').evaluate((el: HTMLInputElement) => {
      el.value = '#ff0000';
      el.dispatchEvent(new Event('change'));
    });
    const cel = (await documentOf(page)).scene.objects.find((o) => o.shape.kind === 'cel')!;
    expect(cel.tracks.color.map((k) => [k.time, k.value])).toEqual([[0, [1, 1, 1]], [2, [1, 0, 0]]]);
    await page.locator('[data-action=open-shot]').click();
    expect(isStroke(await shotColour(0, H_BAR))).toBe(true);
    expect(isRedStroke(await shotColour(2, V_BAR))).toBe(true);
    await page.locator('[data-action=shot-close]').click();
  });

  it('adds a cel as an overlay filling the shot: the drawings land on the same pixels, over the render, with the 3D cel hidden', async () => {
    const { page } = app;
    await gotoFrame(0);
    await page.locator('input[data-field=visible]').uncheck(); // the 3D cel (still selected)
    await page.locator('select.costume-kind').selectOption('cel-overlay');
    await page.locator('[data-action=add-object]').click();
    const overlay = (await documentOf(page)).scene.objects.find((o) => o.shape.kind === 'cel' && o.shape.overlay)!;
    expect(overlay.shape).toMatchObject({ width: 1920 / 1080, overlay: true });
    await page.locator('[data-action=open-shot]').click();
    const seen = [];
    for (const t of [0, 2]) seen.push([isStroke(await shotColour(t, H_BAR)), isStroke(await shotColour(t, V_BAR))]);
    expect(seen).toEqual([[true, false], [false, true]]);
    // Hiding the overlay too leaves the plain render there.
    await page.locator('[data-action=shot-close]').click();
    await page.locator('input[data-field=visible]').uncheck();
    await page.locator('[data-action=open-shot]').click();
    expect(isStroke(await shotColour(0, H_BAR))).toBe(false);
    await page.locator('[data-action=shot-close]').click();
  });

  it('exports a GLB from the app with the cel\'s drawings and a text label as pictures, which the validator passes and three.js reads back', async () => {
    const { page } = app;
    const demo = readFileSync(new URL('../../../examples/jump.flipbook3d', import.meta.url), 'utf8');
    await page.evaluate((text) => window.__flipbook3d!.app.openText(text, 'jump.flipbook3d'), demo);
    await settle(page);
    for (const kind of ['cel', 'text']) {
      await page.locator('select.costume-kind').selectOption(kind);
      await page.locator('[data-action=add-object]').click();
    }
    const doc = await documentOf(page);
    const [cel, text] = doc.scene.objects.slice(-2);
    if (await page.locator('.interchange').isHidden()) await page.click('button[aria-label="Import and export"]');
    await page.selectOption('.interchange select[name=format]', 'glb');
    const [file] = await Promise.all([page.waitForEvent('download'), page.click('.interchange button.primary')]);
    const bytes = new Uint8Array(readFileSync(await file.path()));
    await expectGltfValid(bytes, ['INCOMPLETE_EXTENSION_SUPPORT', 'IMAGE_NPOT_DIMENSIONS']);
    const gltf = await loadGltfThree(bytes);
    const pictures = new Map<string, { width: number; height: number }>();
    gltf.scene.traverse((o) => {
      const map = ((o as Mesh).material as MeshBasicMaterial | undefined)?.map;
      if (map) pictures.set(o.name, map.image as { width: number; height: number });
    });
    // One picture of the whole 1920 x 1080 sheet per drawing (each has clean strokes), and the label.
    const celName = cel.name.replace(/\s/g, '_');
    const sheets = [...pictures].filter(([name]) => name.startsWith(`${celName}_(drawing_`));
    expect(sheets.length).toBe(doc.frames.length);
    expect(sheets.every(([, p]) => p.width === 1920 && p.height === 1080)).toBe(true);
    const label = pictures.get(text.name.replace(/\s/g, '_'))!;
    expect(label.height).toBe(80); // 64 px text, 1.25 line height
    expect(label.width).toBeGreaterThan(label.height);
    // The toast names only what glTF cannot hold: here the demo's ambient fill light.
    const toast = await page.locator('.toast').last().textContent();
    expect(toast).toContain('"Fill light" is an ambient light');
    expect(toast).not.toMatch(/only the app can draw/);
  });
});
