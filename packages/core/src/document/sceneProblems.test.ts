import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { loadDocument, parseDocument } from './loadDocument.ts';
import { serializeDocument } from './serializeDocument.ts';

/** The version 3 fixture as the current version writes it, so these checks follow later versions. */
const v3 = () => {
  const r = parseDocument(readFileSync(new URL('./fixtures/v3.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  return JSON.parse(serializeDocument(r.document));
};

function refusal(doc: unknown) {
  const r = loadDocument(doc);
  if (r.ok) throw new Error('expected the document to be refused');
  return r.error;
}

describe('loading refuses an invalid skeleton, naming where', () => {
  it('refuses a zero-length segment', () => {
    const doc = v3();
    doc.scene.skeleton.points[1].rest = [0, 0, 0];
    const e = refusal(doc);
    expect(e.path).toBe('scene.skeleton.segments.1');
    expect(e.message).toBe('The project is damaged: scene.skeleton.segments.1: zero-length segment: points "p2" and "p3" are at the same place (length 0 m).');
  });

  it('refuses a segment naming an unknown point or joining a point to itself', () => {
    const unknown = v3();
    unknown.scene.skeleton.segments[0].b = 'p9';
    expect(refusal(unknown).message).toBe('The project is damaged: scene.skeleton.segments.0.b: unknown point id "p9".');
    const self = v3();
    self.scene.skeleton.segments[1].b = 'p2';
    expect(refusal(self).message).toBe('The project is damaged: scene.skeleton.segments.1.b: segment joins point "p2" to itself.');
  });

  it('refuses duplicate point ids, point names, segment ids and segments', () => {
    const id = v3();
    id.scene.skeleton.points[2].id = 'p1';
    expect(refusal(id).message).toContain('scene.skeleton.points.2.id: duplicate point id "p1" (also point 0)');
    const name = v3();
    name.scene.skeleton.points[1].name = 'hip';
    expect(refusal(name).message).toBe('The project is damaged: scene.skeleton.points.1.name: duplicate point name "hip" (also point 0).');
    const seg = v3();
    seg.scene.skeleton.segments[1].id = 's1';
    expect(refusal(seg).message).toBe('The project is damaged: scene.skeleton.segments.1.id: duplicate segment id "s1" (also segment 0).');
    const pair = v3();
    pair.scene.skeleton.segments.push({ id: 's3', a: 'p2', b: 'p1' });
    expect(refusal(pair).message).toBe('The project is damaged: scene.skeleton.segments.2: segment joins the same points as segment 0.');
  });

  it('refuses an empty name, a zero lock normal and a bad grid', () => {
    const name = v3();
    name.scene.skeleton.points[0].name = '  ';
    expect(refusal(name).message).toBe('The project is damaged: scene.skeleton.points.0.name: expected a non-empty name.');
    const lock = v3();
    lock.scene.skeleton.points[2].lock.normal = [0, 0, 0];
    expect(refusal(lock).message).toBe('The project is damaged: scene.skeleton.points.2.lock.normal: expected a non-zero normal.');
    const grid = v3();
    grid.scene.grid.divisions = 0;
    expect(refusal(grid).path).toBe('scene.grid.divisions');
    grid.scene.grid.divisions = 4;
    grid.scene.grid.width = -1;
    expect(refusal(grid).message).toBe('The project is damaged: scene.grid.width: expected a positive number.');
  });

  it('refuses poses of unknown frames, points and segments', () => {
    const frame = v3();
    frame.scene.poses.zz = frame.scene.poses.a;
    expect(refusal(frame).message).toBe('The project is damaged: scene.poses.zz: no frame has id "zz".');
    const point = v3();
    point.scene.poses.a.pins.p7 = [0, 0, 0];
    expect(refusal(point).message).toBe('The project is damaged: scene.poses.a.pins.p7: unknown point id "p7".');
    const seg = v3();
    seg.scene.poses.a.flips.s9 = 'away';
    expect(refusal(seg).message).toBe('The project is damaged: scene.poses.a.flips.s9: unknown segment id "s9".');
    const flip = v3();
    flip.scene.poses.a.flips.s1 = 'sideways';
    expect(refusal(flip).path).toBe('scene.poses.a.flips.s1');
  });
});
