/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { loadDocument } from './loadDocument.ts';

const v4 = () => JSON.parse(readFileSync(new URL('./fixtures/v4.flipbook3d', import.meta.url), 'utf8'));

function refusal(mutate: (doc: ReturnType<typeof v4>) => void): string {
  const doc = v4();
  mutate(doc);
  const r = loadDocument(doc);
  if (r.ok) throw new Error('expected the document to be refused');
  return r.error.message;
}

describe('scene objects in a version 4 file', () => {
  it('accept the fixture as it is', () => {
    expect(loadDocument(v4()).ok).toBe(true);
  });

  it('refuse a duplicate object id, naming both objects', () => {
    expect(refusal((d) => (d.scene.objects[1].id = 'thigh'))).toContain('scene.objects.1.id: duplicate object id "thigh" (also object 0)');
  });

  it('refuse a parent that does not exist, a segment that does not exist, and a parent loop', () => {
    expect(refusal((d) => (d.scene.objects[1].parent.id = 'nobody'))).toContain('scene.objects.1.parent.id: unknown object id "nobody"');
    expect(refusal((d) => (d.scene.objects[0].parent.id = 's9'))).toContain('scene.objects.0.parent.id: unknown segment id "s9"');
    expect(refusal((d) => (d.scene.objects[0].parent = { kind: 'object', id: 'eye' }))).toMatch(/scene\.objects\.\d\.parent\.id: parents form a loop/);
    expect(refusal((d) => (d.scene.objects[1].parent = { kind: 'object', id: 'eye' }))).toContain('an object cannot be its own parent');
  });

  it('refuse keys out of time order, with the wrong count of numbers, or out of range', () => {
    expect(refusal((d) => (d.scene.objects[0].tracks.twist[1].time = 0))).toContain('scene.objects.0.tracks.twist.1.time: keys must be in increasing time (key 0 is at 0)');
    expect(refusal((d) => (d.scene.objects[2].tracks.position[0].value = [1, 2]))).toContain('scene.objects.2.tracks.position.0.value: a position key holds 3 numbers, got 2');
    expect(refusal((d) => (d.scene.objects[1].tracks.visible[0].value = [0.5]))).toContain('scene.objects.1.tracks.visible.0.value.0: expected 1 (shown) or 0 (hidden)');
    expect(refusal((d) => (d.scene.objects[1].tracks.scale[0].easeOut = 2))).toContain('scene.objects.1.tracks.scale.0.easeOut: expected a number from 0 to 1');
    expect(refusal((d) => (d.scene.objects[1].tracks.scale[0].interpolation = 'bouncy'))).toContain('scene.objects.1.tracks.scale.0.interpolation');
  });

  it('refuse a render camera that is missing or not a camera', () => {
    expect(refusal((d) => (d.scene.renderCamera = 'gone'))).toContain('scene.renderCamera: unknown object id "gone"');
    expect(refusal((d) => (d.scene.renderCamera = 'sun'))).toContain('scene.renderCamera: object "sun" is not a camera');
  });

  it('refuse an unknown mesh and a mesh whose lists do not fit', () => {
    expect(refusal((d) => (d.scene.objects[4].shape.mesh = 'cube'))).toContain('scene.objects.4.shape.mesh: unknown mesh id "cube"');
    expect(refusal((d) => d.scene.meshes[0].indices.push(4, 0, 1))).toContain('scene.meshes.0.indices.12: vertex index 4 is past the last vertex (3)');
    expect(refusal((d) => d.scene.meshes[0].normals.pop())).toContain('scene.meshes.0.normals: expected one normal per vertex');
  });

  it('refuse a non-positive size and an unknown shape kind', () => {
    expect(refusal((d) => (d.scene.objects[0].shape.radius = 0))).toContain('scene.objects.0.shape.radius: expected a positive number');
    expect(refusal((d) => (d.scene.objects[0].shape = { kind: 'torus' }))).toContain('scene.objects.0.shape.kind');
  });
});
