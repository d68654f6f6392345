import { describe, expect, it } from 'vitest';
import { defaultCamera, newDocument } from './newDocument.ts';
import { setDrawingCamera, setGrid } from './sceneEdits.ts';

describe('scene edits', () => {
  it('move and turn the grid, keeping the fields not given', () => {
    const r = setGrid(newDocument('f'), { origin: [1, 0, 0], rotation: [-90, 0, 0] });
    expect(r.ok && r.document.scene.grid).toEqual({ origin: [1, 0, 0], rotation: [-90, 0, 0], width: 2, height: 2, divisions: 20 });
  });

  it('refuse a grid without size, with fractional divisions or non-finite numbers', () => {
    const doc = newDocument('f');
    expect(setGrid(doc, { width: 0 })).toEqual({ ok: false, message: 'The grid width and height must be more than 0.' });
    expect(setGrid(doc, { divisions: 2.5 })).toEqual({ ok: false, message: 'The grid divisions must be a whole number from 1 to 400.' });
    expect(setGrid(doc, { origin: [NaN, 0, 0] })).toEqual({ ok: false, message: 'The grid position and rotation must be numbers.' });
  });

  it('set the drawing camera, refusing one that looks along its up vector', () => {
    const doc = newDocument('f');
    const camera = { ...defaultCamera(), projection: 'orthographic' as const, viewHeight: 2.5 };
    const r = setDrawingCamera(doc, { projection: 'orthographic', position: camera.position, target: camera.target, up: camera.up, width: 1920, height: 1080, viewHeight: 2.5 });
    expect(r.ok && r.document.scene.camera.projection).toBe('orthographic');
    expect(setDrawingCamera(doc, { ...defaultCamera(), position: [0, 5, 0], target: [0, 0, 0] })).toEqual({ ok: false, message: 'That camera cannot be used (up parallel to view).' });
  });
});
