import { describe, expect, it } from 'vitest';
import { makeSkeleton, type Skeleton } from './skeleton.ts';
import { spanningTree } from './spanningTree.ts';

const chain = (names: string[]): Skeleton =>
  makeSkeleton({
    joints: names.map((name, i) => ({ name, rest: [i, 0, 0] })),
    segments: names.slice(1).map((n, i) => [names[i], n]),
  });

describe('spanningTree', () => {
  it('roots a chain at its middle joint by default', () => {
    const t = spanningTree(chain(['a', 'b', 'c', 'd', 'e']));
    expect(t.roots).toEqual([2]);
    expect(t.parent).toEqual([1, 2, -1, 2, 3]);
    expect(t.brokenSegments).toEqual([]);
  });

  it('roots where asked and lists every joint parents-first', () => {
    const t = spanningTree(chain(['a', 'b', 'c']), 0);
    expect(t.roots).toEqual([0]);
    expect(t.order).toEqual([0, 1, 2]);
    expect(t.parentSegment).toEqual([-1, 0, 1]);
  });

  it('breaks a closed quad at the segment farthest from the root and reports it by key', () => {
    const quad = makeSkeleton({
      joints: ['a', 'b', 'c', 'd'].map((name, i) => ({ name, rest: [i, 0, 0] })),
      segments: [
        ['a', 'b'],
        ['b', 'c'],
        ['c', 'd'],
        ['d', 'a'],
      ],
    });
    const t = spanningTree(quad, 0);
    // a reaches b and d first; c is reached through b, so the last link c–d closes the loop.
    expect(t.brokenSegments).toEqual(['c>d']);
    expect(t.brokenSegmentIds).toEqual([2]);
    expect(t.parent).toEqual([-1, 0, 1, 0]);
  });

  it('puts the child with the largest subtree first', () => {
    const s = makeSkeleton({
      joints: ['hips', 'leg', 'spine', 'chest', 'head'].map((name, i) => ({ name, rest: [0, i, 0] })),
      segments: [
        ['hips', 'leg'],
        ['hips', 'spine'],
        ['spine', 'chest'],
        ['chest', 'head'],
      ],
    });
    expect(spanningTree(s, 0).children[0]).toEqual([2, 1]);
  });

  it('gives each disconnected part its own root, the chosen one first', () => {
    const s = makeSkeleton({
      joints: ['a', 'b', 'c', 'x', 'y'].map((name, i) => ({ name, rest: [i, 0, 0] })),
      segments: [
        ['a', 'b'],
        ['b', 'c'],
        ['x', 'y'],
      ],
    });
    const t = spanningTree(s, 4);
    expect(t.roots).toEqual([4, 1]);
    expect(t.parent).toEqual([1, -1, 1, 4, -1]);
    expect(t.order).toEqual([4, 3, 1, 0, 2]);
  });

  it('refuses a root that is not a joint', () => {
    expect(() => spanningTree(chain(['a', 'b']), 2)).toThrow('spanningTree: root 2 is not a joint id (the skeleton has 2 joints)');
  });
});
