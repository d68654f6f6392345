import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { parseObj } from './parseObj.ts';

const quad = `# a unit square in the XY plane, split from a quad
o square
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
`;

function mustParse(text: string) {
  const r = parseObj(text);
  if (!r.ok) throw new Error(r.error);
  return r;
}
function mustFail(text: string, limits = {}) {
  const r = parseObj(text, limits);
  if (r.ok) throw new Error('expected the file to be refused');
  return r.error;
}

describe('parseObj', () => {
  it('reads a textured quad as two triangles sharing a diagonal, with its uvs and normals', () => {
    const r = mustParse(quad);
    expect(r.mesh.positions).toEqual([0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0]);
    expect(r.mesh.indices).toEqual([0, 1, 2, 0, 2, 3]);
    expect(r.mesh.uvs).toEqual([0, 0, 1, 0, 1, 1, 0, 1]);
    expect(r.mesh.normals).toEqual([0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1]);
    expect(r.warnings).toEqual(['skipped 1 "o" line', 'skipped 1 "usemtl" line']);
  });

  it('counts negative indices back from the latest vertex and computes missing normals', () => {
    const r = mustParse('v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n');
    expect(r.mesh.indices).toEqual([0, 1, 2]);
    expect(r.mesh.normals).toEqual([0, 0, 1, 0, 0, 1, 0, 0, 1]);
    expect(r.mesh.uvs).toBeNull();
  });

  it('shares a corner used again with the same normal, and splits one used with another normal', () => {
    const r = mustParse('v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 0 0 1\nvn 0 1 0\nf 1//1 2//1 3//1\nf 1//2 4//2 2//2\nf 1//1 3//1 4//1\n');
    // 3 corners, then 3 new ones (new normal), then only 4//1 is new.
    expect(r.mesh.positions.length / 3).toBe(7);
    expect(r.mesh.indices.slice(6)).toEqual([0, 2, 6]);
  });

  it('refuses bad input with the line number', () => {
    expect(mustFail('v 0 0 0\nv 1 0\n')).toBe('line 2: "v" needs 3 finite numbers, got "1 0"');
    expect(mustFail('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n')).toBe('line 4: vertex index 9 is out of range (3 so far)');
    expect(mustFail('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n')).toBe('line 4: vertex index 0 is out of range (3 so far)');
    expect(mustFail('v 0 0 0\nf 1 2\n')).toBe('line 2: a face needs at least 3 corners');
    expect(mustFail('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/x 2 3\n')).toBe('line 4: "x" is not a texture coordinate index');
    expect(mustFail('v nan 0 0\n')).toMatch(/^line 1: "v" needs 3 finite numbers/);
    expect(mustFail('v 1e300 0 0\n')).toMatch(/^line 1: /);
    expect(mustFail('\u0089PNG\r\n')).toMatch(/^line 1: unknown statement/);
    expect(mustFail('v 0 0 0\n')).toBe('the file has no faces');
  });

  it('stops at its size limits instead of exhausting memory', () => {
    expect(mustFail(quad, { maxChars: 10 })).toMatch(/more than the limit of 10/);
    expect(mustFail(quad, { maxVertices: 3 })).toBe('line 13: more than 3 vertices');
    expect(mustFail(quad, { maxTriangles: 1 })).toBe('line 13: more than 1 triangles');
  });

  it('never throws on arbitrary text, and every index it returns is in range (seeded fuzz)', () => {
    const line = fc.oneof(
      fc.string({ maxLength: 20 }),
      fc.tuple(fc.constantFrom('v', 'vn', 'vt'), fc.array(fc.oneof(fc.double(), fc.constant('x')), { maxLength: 4 })).map(([t, xs]) => `${t} ${xs.join(' ')}`),
      fc.array(fc.oneof(fc.integer({ min: -5, max: 6 }), fc.constant('1/2/3'), fc.constant('2//1')), { maxLength: 5 }).map((xs) => `f ${xs.join(' ')}`),
    );
    fc.assert(
      fc.property(fc.array(line, { maxLength: 30 }), (lines) => {
        const r = parseObj(lines.join('\n'));
        if (r.ok) {
          const n = r.mesh.positions.length / 3;
          expect(r.mesh.indices.every((i) => i >= 0 && i < n)).toBe(true);
          expect(r.mesh.normals.every(Number.isFinite)).toBe(true);
        } else expect(r.error.length).toBeGreaterThan(0);
      }),
      { seed: 42, numRuns: 500 },
    );
  });
});
