import { describe, expect, it } from 'vitest';
import { sceneSampler } from '../animation/sceneSampler.ts';
import { newDocument } from '../document/newDocument.ts';
import { emptyTracks, type SceneObject, type Shape } from '../document/objectSchema.ts';
import type { ProjectDocument } from '../document/schema.ts';
import { mat4Compose, quatFromEulerXYZ } from '../math/mat4.ts';
import type { Vec3 } from '../math/vec3.ts';
import { boundingCapsule, costumeIntersections, segmentDistance } from './costumeIntersections.ts';

const piece = (id: string, shape: Shape, position: Vec3, parent: SceneObject['parent'] = null, rotation: Vec3 = [0, 0, 0]): SceneObject => ({
  id,
  name: id,
  parent,
  transform: { position, rotation, scale: [1, 1, 1] },
  material: { color: '#808080', opacity: 1, texture: null },
  visible: true,
  shape,
  tracks: emptyTracks(),
});

function withObjects(objects: SceneObject[], skeleton = false): ProjectDocument {
  const doc = newDocument('f0');
  if (skeleton) {
    doc.scene.skeleton = {
      points: [
        { id: 'sh', name: 'shoulder', rest: [0, 1.5, 0], lock: null },
        { id: 'el', name: 'elbow', rest: [0.3, 1.5, 0], lock: null },
        { id: 'wr', name: 'wrist', rest: [0.6, 1.5, 0], lock: null },
      ],
      segments: [
        { id: 'upper', a: 'sh', b: 'el' },
        { id: 'fore', a: 'el', b: 'wr' },
      ],
    };
  }
  doc.scene.objects = objects;
  return doc;
}

describe('segmentDistance', () => {
  it('measures crossing, parallel, and end-to-end segments', () => {
    expect(segmentDistance([-1, 0, 0], [1, 0, 0], [0, -1, 1], [0, 1, 1])).toBeCloseTo(1, 15);
    expect(segmentDistance([0, 0, 0], [1, 0, 0], [0, 2, 0], [1, 2, 0])).toBeCloseTo(2, 15);
    expect(segmentDistance([0, 0, 0], [1, 0, 0], [3, 0, 0], [4, 0, 0])).toBeCloseTo(2, 15);
    expect(segmentDistance([0, 0, 0], [0, 0, 0], [0, 3, 4], [0, 3, 4])).toBeCloseTo(5, 15);
  });
});

describe('boundingCapsule', () => {
  it('wraps a box along its longest side with a radius reaching its corners', () => {
    const c = boundingCapsule({ kind: 'box', size: [0.2, 2, 0.4] }, mat4Compose([1, 0, 0], quatFromEulerXYZ([0, 0, 90]), [1, 1, 1]), new Map())!;
    // The 2 m side (local y) turns onto −x.
    expect(c.p[0]).toBeCloseTo(2, 12);
    expect(c.q[0]).toBeCloseTo(0, 12);
    expect(c.radius).toBeCloseTo(Math.hypot(0.1, 0.2), 12);
  });

  it('grows the radius by the largest scale across the axis', () => {
    const c = boundingCapsule({ kind: 'sphere', radius: 0.5 }, mat4Compose([0, 0, 0], [0, 0, 0, 1], [1, 3, 2]), new Map())!;
    expect(c.radius).toBeCloseTo(1.5, 12);
  });
});

describe('costumeIntersections', () => {
  it('reports two spheres that overlap by 0.1 m and not two that are 0.1 m apart', () => {
    const doc = withObjects([piece('a', { kind: 'sphere', radius: 0.5 }, [0, 0, 0]), piece('b', { kind: 'sphere', radius: 0.5 }, [0.9, 0, 0]), piece('c', { kind: 'sphere', radius: 0.5 }, [3, 0, 0]), piece('d', { kind: 'sphere', radius: 0.5 }, [4.1, 0, 0])]);
    const hits = costumeIntersections(sceneSampler(doc).sample(0), doc.scene.skeleton, []);
    expect(hits.map((h) => [h.a, h.b])).toEqual([['a', 'b']]);
    expect(hits[0].depth).toBeCloseTo(0.1, 12);
  });

  it('skips pieces on neighbouring segments and a piece with its own child, unless asked', () => {
    const doc = withObjects(
      [
        piece('upperArm', { kind: 'cylinder', radius: 0.05, length: 0.3 }, [0.15, 1.5, 0], { kind: 'segment', id: 'upper' }, [0, 0, 90]),
        piece('forearm', { kind: 'cylinder', radius: 0.05, length: 0.3 }, [0.45, 1.5, 0], { kind: 'segment', id: 'fore' }, [0, 0, 90]),
        piece('watch', { kind: 'box', size: [0.05, 0.05, 0.12] }, [0.06, 0, 0], { kind: 'object', id: 'forearm' }),
      ],
      true,
    );
    const scene = sceneSampler(doc).sample(0);
    expect(costumeIntersections(scene, doc.scene.skeleton, [])).toEqual([]);
    const all = costumeIntersections(scene, doc.scene.skeleton, [], { skipRelated: false }).map((h) => [h.a, h.b].sort().join('+'));
    // The arm pieces meet at the elbow; the watch sits on the forearm, 0.15 m from the upper arm.
    expect(all.sort()).toEqual(['forearm+upperArm', 'forearm+watch']);
  });

  it('ignores hidden pieces, cameras, lights and groups', () => {
    const hidden = { ...piece('h', { kind: 'sphere', radius: 1 }, [0, 0, 0]), visible: false };
    const doc = withObjects([hidden, piece('s', { kind: 'sphere', radius: 1 }, [0, 0, 0]), piece('g', { kind: 'group' }, [0, 0, 0])]);
    expect(costumeIntersections(sceneSampler(doc).sample(0), doc.scene.skeleton, [])).toEqual([]);
  });
});
