/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { loadDocument, parseDocument } from './loadDocument.ts';
import { checkMigrationChain, MIGRATIONS } from './migrations.ts';
import { CURRENT_VERSION } from './schema.ts';
import { serializeDocument } from './serializeDocument.ts';
import { newDocument } from './newDocument.ts';

const fixture = (name: string) => readFileSync(new URL(`./fixtures/${name}`, import.meta.url), 'utf8');

function mustLoad(text: string) {
  const r = parseDocument(text);
  if (!r.ok) throw new Error(r.error.message);
  return r;
}
function mustFail(input: string | unknown) {
  const r = typeof input === 'string' ? parseDocument(input) : loadDocument(input);
  if (r.ok) throw new Error('expected the document to be refused');
  return r.error;
}

describe('migrations', () => {
  it('form one unbroken chain from version 1 to the current version', () => {
    expect(() => checkMigrationChain(MIGRATIONS)).not.toThrow();
    expect(MIGRATIONS.length).toBe(CURRENT_VERSION - 1);
  });

  it('refuse a chain with a gap or one that stops short', () => {
    expect(() => checkMigrationChain([{ ...MIGRATIONS[0], from: 2 }], 2)).toThrow(/starts at version 2, expected 1/);
    expect(() => checkMigrationChain([], 2)).toThrow(/current version is 2/);
  });

  it('cel-layers-and-scene turns a version 1 file into exactly this version 2 document', () => {
    const r = mustLoad(fixture('v1.flipbook3d'));
    expect(r.migrated).toEqual(['cel-layers-and-scene', 'skeleton-and-poses', 'costume-and-animation', 'cel-layer-objects', 'rigid-groups', 'reference-fit']);
    const [celLayers] = MIGRATIONS;
    expect(celLayers.migrate(celLayers.schema.parse(JSON.parse(fixture('v1.flipbook3d'))) as never)).toEqual({
      format: 'flipbook3d',
      version: 2,
      name: 'Two frames, version 1',
      scene: {
        fps: 12,
        camera: { projection: 'perspective', position: [0, 1, 6], target: [0, 1, 0], up: [0, 1, 0], fovY: 35, width: 640, height: 480 },
      },
      layerSettings: { rough: { visible: true, locked: false }, clean: { visible: true, locked: false } },
      reference: null,
      frames: [
        {
          id: 'f0',
          hold: 1,
          layers: {
            rough: { strokes: [{ id: 'f0s0', color: '#202020', size: 4, points: [[10, 20, 0.5, 0], [30, 40, 0.75, 16]] }] },
            clean: { strokes: [] },
          },
        },
        { id: 'f1', hold: 1, layers: { rough: { strokes: [] }, clean: { strokes: [] } } },
      ],
    });
  });

  it('skeleton-and-poses turns the version 2 fixture into exactly this version 3 document', () => {
    const r = mustLoad(fixture('v2.flipbook3d'));
    expect(r.migrated).toEqual(['skeleton-and-poses', 'costume-and-animation', 'cel-layer-objects', 'rigid-groups', 'reference-fit']);
    const skeletonAndPoses = MIGRATIONS[1];
    expect(skeletonAndPoses.migrate(skeletonAndPoses.schema.parse(JSON.parse(fixture('v2.flipbook3d'))) as never)).toEqual({
      format: 'flipbook3d',
      version: 3,
      name: 'Two frames, version 2',
      scene: {
        fps: 12,
        camera: { projection: 'perspective', position: [0, 1, 6], target: [0, 1, 0], up: [0, 1, 0], fovY: 35, width: 640, height: 480 },
        skeleton: { points: [], segments: [] },
        grid: { origin: [0, 1, 0], rotation: [0, 0, 0], width: 2, height: 2, divisions: 20 },
        poses: {},
      },
      layerSettings: { rough: { visible: true, locked: false }, clean: { visible: false, locked: true } },
      reference: { kind: 'video', name: 'jump.webm', offset: 2, opacity: 0.5, visible: true },
      frames: [
        {
          id: 'a',
          hold: 2,
          layers: {
            rough: { strokes: [{ id: 's1', color: '#202020', size: 4, points: [[10, 20, 0.5, 0], [30, 40, 0.75, 16]] }] },
            clean: { strokes: [{ id: 's2', color: '#0000ff', size: 2.5, points: [[12, 22, 1, 0]] }] },
          },
        },
        { id: 'b', hold: 1, layers: { rough: { strokes: [] }, clean: { strokes: [] } } },
      ],
    });
  });

  it('costume-and-animation turns the version 3 fixture into exactly this version 4 document', () => {
    const r = mustLoad(fixture('v3.flipbook3d'));
    expect(r.migrated).toEqual(['costume-and-animation', 'cel-layer-objects', 'rigid-groups', 'reference-fit']);
    const v3 = JSON.parse(fixture('v3.flipbook3d'));
    const costumeAndAnimation = MIGRATIONS[2];
    expect(costumeAndAnimation.migrate(costumeAndAnimation.schema.parse(v3) as never)).toEqual({
      ...v3,
      version: 4,
      scene: {
        ...v3.scene,
        poses: { a: { ...v3.scene.poses.a, easeIn: 0, easeOut: 0, hold: false } },
        objects: [],
        meshes: [],
        renderCamera: null,
      },
    });
  });

  it('cel-layer-objects turns the version 4 fixture into exactly the same document at version 5', () => {
    const r = mustLoad(fixture('v4.flipbook3d'));
    expect(r.migrated).toEqual(['cel-layer-objects', 'rigid-groups', 'reference-fit']);
    expect(r.document).toEqual({ ...JSON.parse(fixture('v4.flipbook3d')), version: 7 });
  });

  it('cel-layer-objects keeps every drawing, pose and object of the real version 4 demo file', () => {
    const v4 = JSON.parse(fixture('v4-jump.flipbook3d'));
    expect(v4.version).toBe(4);
    const r = loadDocument(v4);
    if (!r.ok) throw new Error(r.error.message);
    expect(r.migrated).toEqual(['cel-layer-objects', 'rigid-groups', 'reference-fit']);
    expect(r.document).toEqual({ ...v4, version: 7 });
    expect(r.document.scene.objects.length).toBeGreaterThan(0);
  });

  it('rigid-groups turns the version 5 fixture into exactly the same document at version 6, with no rigid groups', () => {
    const r = mustLoad(fixture('v5.flipbook3d'));
    expect(r.migrated).toEqual(['rigid-groups', 'reference-fit']);
    expect(r.document).toEqual({ ...JSON.parse(fixture('v5.flipbook3d')), version: 7 });
    expect(r.document.scene.skeleton.rigidGroups).toBeUndefined();
  });

  it('reference-fit turns the version 6 fixture into the same document at version 7, a reference still stretched to the sheet as it was drawn over', () => {
    const v6 = JSON.parse(fixture('v6.flipbook3d'));
    expect(v6.reference).toBeNull();
    expect(mustLoad(fixture('v6.flipbook3d'))).toMatchObject({ migrated: ['reference-fit'], document: { ...v6, version: 7 } });
    v6.reference = { kind: 'images', name: 'ref_001.png (+9)', offset: -2, opacity: 0.4, visible: false };
    const r = loadDocument(v6);
    if (!r.ok) throw new Error(r.error.message);
    expect(r.document).toEqual({ ...v6, version: 7, reference: { kind: 'images', name: 'ref_001.png (+9)', offset: -2, opacity: 0.4, visible: false, fit: 'stretch' } });
  });

  it('drops rigid groups written into a version 5 file, which had no place for them, like any unknown field', () => {
    const v5 = JSON.parse(fixture('v5.flipbook3d'));
    v5.scene.skeleton.rigidGroups = [{ joint: 'p2', segments: [['p2', 'p1'], ['p2', 'p3']] }];
    expect(mustLoad(JSON.stringify(v5)).document.scene.skeleton.rigidGroups).toBeUndefined();
  });

  it('refuses a version 4 file holding a cel layer, naming the path in the file as written', () => {
    const v4 = JSON.parse(fixture('v4.flipbook3d'));
    v4.scene.objects[0].shape = { kind: 'cel', layer: 'clean', width: 1, offset: 0, overlay: false };
    const e = mustFail(v4);
    expect(e.path).toBe('scene.objects.0.shape.kind');
    expect(e.message).toContain('[version 4 file]');
  });

  it('keeps a version 3 pose\'s eases and hold through costume-and-animation', () => {
    const v3 = JSON.parse(fixture('v3.flipbook3d'));
    Object.assign(v3.scene.poses.a, { easeIn: 0.25, easeOut: 1, hold: true });
    const r = loadDocument(v3);
    if (!r.ok) throw new Error(r.error.message);
    expect(r.document.scene.poses.a).toMatchObject({ easeIn: 0.25, easeOut: 1, hold: true });
  });
});

describe('loading a file of every version', () => {
  it('reads the version 7 fixture without migrating, keeps its rigid groups and reference fit and writes them back', () => {
    const r = mustLoad(fixture('v7.flipbook3d'));
    expect(r.migrated).toEqual([]);
    expect(r.document.scene.skeleton.rigidGroups).toEqual([{ joint: 'c', segments: [['c', 'n'], ['c', 'l'], ['c', 'r']] }]);
    expect(r.document.reference).toEqual({ kind: 'video', name: 'take1.webm', offset: 0, opacity: 0.5, visible: true, fit: 'contain' });
    const again = mustLoad(serializeDocument(r.document)).document;
    expect(again).toEqual(r.document);
    // Byte for byte, with each group's segments on one line.
    expect(serializeDocument(again)).toBe(fixture('v7.flipbook3d'));
    expect(fixture('v7.flipbook3d')).toContain('"segments": [["c","n"],["c","l"],["c","r"]]');
  });

  it('names the fit of a reference that is neither contain nor stretch', () => {
    const v7 = JSON.parse(fixture('v7.flipbook3d'));
    v7.reference.fit = 'cover';
    expect(mustFail(v7).path).toBe('reference.fit');
  });

  it('names the path of a rigid group segment that is not a pair of point ids', () => {
    const v7 = JSON.parse(fixture('v7.flipbook3d'));
    v7.scene.skeleton.rigidGroups[0].segments[1] = ['c'];
    expect(mustFail(v7).path).toBe('scene.skeleton.rigidGroups.0.segments.1');
    v7.scene.skeleton.rigidGroups[0].segments[1] = ['c', ''];
    expect(mustFail(v7).path).toBe('scene.skeleton.rigidGroups.0.segments.1.1');
  });

  it('reads the version 5 fixture and keeps its cel layer', () => {
    const r = mustLoad(fixture('v5.flipbook3d'));
    expect(r.migrated).toEqual(['rigid-groups', 'reference-fit']);
    const cel = r.document.scene.objects.find((o) => o.id === 'cel')!;
    expect(cel.shape).toEqual({ kind: 'cel', layer: 'clean', width: 1.6, offset: 1, overlay: false });
    expect(cel.tracks.color.map((k) => k.value)).toEqual([[1, 1, 1], [1, 0, 0]]);
    expect(mustLoad(serializeDocument(r.document)).document).toEqual(r.document);
  });

  it('names the path of a cel layer with a layer that does not exist or a fractional offset', () => {
    const v5 = JSON.parse(fixture('v5.flipbook3d'));
    const i = v5.scene.objects.findIndex((o: { id: string }) => o.id === 'cel');
    v5.scene.objects[i].shape.layer = 'ink';
    expect(mustFail(v5).path).toBe(`scene.objects.${i}.shape.layer`);
    v5.scene.objects[i].shape.layer = 'rough';
    v5.scene.objects[i].shape.offset = 0.5;
    expect(mustFail(v5).path).toBe(`scene.objects.${i}.shape.offset`);
  });

  it('reads the version 4 fixture and keeps its objects, meshes and render camera', () => {
    const r = mustLoad(fixture('v4.flipbook3d'));
    expect(r.migrated).toEqual(['cel-layer-objects', 'rigid-groups', 'reference-fit']);
    const { objects, meshes, renderCamera } = r.document.scene;
    expect(objects.map((o) => `${o.id}:${o.shape.kind}`)).toEqual(['thigh:cylinder', 'eye:sphere', 'shotcam:camera', 'sun:light', 'rock:mesh', 'title:text']);
    expect(objects[0].parent).toEqual({ kind: 'segment', id: 's1' });
    expect(objects[1].tracks.visible.map((k) => [k.time, k.value[0], k.interpolation])).toEqual([[0, 1, 'step'], [1.5, 0, 'step']]);
    expect(meshes[0].indices).toEqual([0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]);
    expect(renderCamera).toBe('shotcam');
    expect(mustLoad(serializeDocument(r.document)).document).toEqual(r.document);
  });

  it('reads the version 3 fixture and keeps its skeleton, grid and poses', () => {
    const r = mustLoad(fixture('v3.flipbook3d'));
    const { skeleton, grid, poses } = r.document.scene;
    expect(skeleton.points.map((p) => p.name)).toEqual(['hip', 'knee', 'foot']);
    expect(skeleton.points[2].lock).toEqual({ point: [0, 0, 0], normal: [0, 1, 0] });
    expect(skeleton.segments).toEqual([{ id: 's1', a: 'p1', b: 'p2' }, { id: 's2', a: 'p2', b: 'p3' }]);
    expect(grid).toEqual({ origin: [0, 0.5, 0], rotation: [0, 90, 0], width: 2, height: 1.5, divisions: 8 });
    expect(poses.a).toMatchObject({
      targets: { p1: [320, 120], p2: [330, 240] },
      pins: { p3: [0, 0, 0] },
      flips: { s1: 'toward' },
      key: true,
      positions: { p1: [0, 1, 0], p2: [0, 0.5, 0.1], p3: [0, 0, 0] },
    });
    expect(mustLoad(serializeDocument(r.document)).document).toEqual(r.document);
  });

  it('reads the version 2 fixture and keeps every field', () => {
    const r = mustLoad(fixture('v2.flipbook3d'));
    expect(r.document.frames.map((f) => f.hold)).toEqual([2, 1]);
    expect(r.document.layerSettings.clean).toEqual({ visible: false, locked: true });
    expect(r.document.reference).toEqual({ kind: 'video', name: 'jump.webm', offset: 2, opacity: 0.5, visible: true, fit: 'stretch' });
    expect(r.document.frames[0].layers.clean.strokes[0].points).toEqual([[12, 22, 1, 0]]);
  });

  it('writes what it reads: serialize then parse gives the same document', () => {
    const doc = mustLoad(fixture('v2.flipbook3d')).document;
    expect(mustLoad(serializeDocument(doc)).document).toEqual(doc);
    const blank = newDocument('only');
    expect(mustLoad(serializeDocument(blank)).document).toEqual(blank);
  });

  it('keeps each stroke\'s points on one line so files stay small', () => {
    const text = serializeDocument(mustLoad(fixture('v2.flipbook3d')).document);
    expect(text).toContain('"points": [[10,20,0.5,0],[30,40,0.75,16]]');
    expect(text).toContain('"position": [0,1,6]');
  });

  it('leaves brackets and spaces inside strings alone', () => {
    const doc = { ...newDocument('x'), name: 'Take [1, 2]  "final"' };
    const text = serializeDocument(doc);
    expect(JSON.parse(text)).toEqual(doc);
    expect(text).toContain('"name": "Take [1, 2]  \\"final\\""');
  });
});

describe('refusing bad files', () => {
  const good = () => JSON.parse(fixture('v2.flipbook3d'));

  it('refuses a truncated file as not valid JSON', () => {
    const text = fixture('v2.flipbook3d');
    const e = mustFail(text.slice(0, Math.floor(text.length / 2)));
    expect(e.kind).toBe('not-json');
    expect(e.message).toMatch(/corrupt or truncated/);
  });

  it('refuses binary garbage as not valid JSON', () => {
    expect(mustFail('\u0089PNG\r\n\u001a\n\u0000\u0000').kind).toBe('not-json');
  });

  it('refuses JSON that is not a project', () => {
    for (const v of [null, 42, [], { format: 'gltf' }, { frames: [] }]) {
      const e = mustFail(v);
      expect(e.kind).toBe('not-a-project');
      expect(e.message).toBe('This is not a Flipbook3D project: it has no "format": "flipbook3d" field.');
    }
  });

  it('refuses a file from a newer version and says which', () => {
    const e = mustFail({ ...good(), version: CURRENT_VERSION + 5 });
    expect(e.kind).toBe('newer-version');
    expect(e.message).toContain(`document version ${CURRENT_VERSION + 5}`);
    expect(e.message).toContain(`up to ${CURRENT_VERSION}`);
  });

  it('refuses a version that is not a whole number', () => {
    const e = mustFail({ ...good(), version: '2' });
    expect(e).toMatchObject({ kind: 'invalid', path: 'version' });
  });

  it('names the path of a bad stroke point', () => {
    const doc = good();
    doc.frames[1].layers.rough.strokes = [{ id: 'x', color: '#000000', size: 3, points: [[1, 2, 0.5, 0], [1, null, 0.5, 4]] }];
    const e = mustFail(doc);
    expect(e.kind).toBe('invalid');
    expect(e.path).toBe('frames.1.layers.rough.strokes.0.points.1.1');
    expect(e.message).toMatch(/^The project is damaged: frames\.1\.layers\.rough\.strokes\.0\.points\.1\.1: /);
  });

  it('names the path of an out-of-range pressure, an empty stroke and a bad colour', () => {
    const doc = good();
    doc.frames[0].layers.clean.strokes[0].points[0][2] = 1.5;
    expect(mustFail(doc).message).toContain('frames.0.layers.clean.strokes.0.points.0.2: expected a pressure between 0 and 1');
    const empty = good();
    empty.frames[0].layers.rough.strokes[0].points = [];
    expect(mustFail(empty).path).toBe('frames.0.layers.rough.strokes.0.points');
    const colour = good();
    colour.frames[0].layers.rough.strokes[0].color = 'red';
    expect(mustFail(colour).message).toContain('frames.0.layers.rough.strokes.0.color: expected a colour like #1a2b3c');
  });

  it('refuses duplicate frame ids and a project without frames', () => {
    const dup = good();
    dup.frames[1].id = 'a';
    expect(mustFail(dup).message).toContain('frames.1.id: duplicate frame id "a" (also frame 0)');
    expect(mustFail({ ...good(), frames: [] }).path).toBe('frames');
  });

  it('refuses a drawing camera that every render would stop on, naming the field', () => {
    // Such a file was opened, and every render then threw; the autosave kept it, so the app
    // never started again.
    const current = () => JSON.parse(fixture('v7.flipbook3d'));
    const withCamera = (fields: object) => {
      const doc = current();
      doc.scene.camera = { ...doc.scene.camera, ...fields };
      return doc;
    };
    expect(mustFail(withCamera({ target: current().scene.camera.position })).message).toBe('The project is damaged: scene.camera.target: equals camera.position, so the camera looks nowhere.');
    expect(mustFail(withCamera({ fovY: 200 })).message).toBe('The project is damaged: scene.camera.fovY: expected degrees strictly between 0 and 180, got 200.');
    expect(mustFail(withCamera({ up: [0, 0, 0] })).path).toBe('scene.camera.up');
    expect(mustFail(withCamera({ position: [2e9, 0, 0] })).message).toBe('The project is damaged: scene.camera.position.0: expected a coordinate of at most 1e9 in size, got 2000000000.');
  });

  it('refuses skeleton points and lock planes beyond the coordinates the solver takes', () => {
    // A point at 1e308 opened; lift then stopped on a NaN and export wrote an invalid glTF.
    const far = JSON.parse(fixture('v7.flipbook3d'));
    far.scene.skeleton.points[0].rest = [1e308, 0, 0];
    expect(mustFail(far).message).toBe('The project is damaged: scene.skeleton.points.0.rest.0: expected a coordinate of at most 1e9 in size, got 1e+308.');
    const locked = JSON.parse(fixture('v7.flipbook3d'));
    locked.scene.skeleton.points[0].lock = { point: [0, -3e9, 0], normal: [0, 1, 0] };
    expect(mustFail(locked).path).toBe('scene.skeleton.points.0.lock.point.1');
  });

  it('names paths in the old file when a version 1 file is damaged', () => {
    const v1 = JSON.parse(fixture('v1.flipbook3d'));
    v1.frames[0].strokes[0].size = -1;
    const e = mustFail(v1);
    expect(e.path).toBe('frames.0.strokes.0.size');
    expect(e.message).toContain('[version 1 file]');
  });
});
