import { describe, expect, it } from 'vitest';
import { primitiveMesh, type PrimitiveShape, type TriangleMesh } from './primitiveMesh.ts';

/** Enclosed volume by the divergence theorem: positive only if every triangle faces outward. */
function volume(m: TriangleMesh): number {
  let v = 0;
  const p = (i: number) => [m.positions[3 * i], m.positions[3 * i + 1], m.positions[3 * i + 2]];
  for (let t = 0; t < m.indices.length; t += 3) {
    const [a, b, c] = [p(m.indices[t]), p(m.indices[t + 1]), p(m.indices[t + 2])];
    v += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
  }
  return v;
}

/** Every edge used once in each direction: the surface is closed and consistently wound. */
function isClosed(m: TriangleMesh): boolean {
  // Seam and pole vertices are repeated, so match edges by position.
  const key = (i: number) => [0, 1, 2].map((k) => String(Math.round(m.positions[3 * i + k] * 1e9) / 1e9 + 0)).join(',');
  const edges = new Map<string, number>();
  for (let t = 0; t < m.indices.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const a = key(m.indices[t + e]);
      const b = key(m.indices[t + ((e + 1) % 3)]);
      if (a === b) continue;
      edges.set(`${a}>${b}`, (edges.get(`${a}>${b}`) ?? 0) + 1);
    }
  }
  for (const [k, n] of edges) {
    const [a, b] = k.split('>');
    if (n !== 1 || edges.get(`${b}>${a}`) !== 1) return false;
  }
  return true;
}

const shapes: [PrimitiveShape, number][] = [
  [{ kind: 'sphere', radius: 0.5 }, (4 / 3) * Math.PI * 0.125],
  [{ kind: 'cylinder', radius: 0.2, length: 1 }, Math.PI * 0.04],
  [{ kind: 'capsule', radius: 0.2, length: 1 }, Math.PI * 0.04 + (4 / 3) * Math.PI * 0.008],
  [{ kind: 'cone', radius: 0.3, length: 0.6 }, (Math.PI * 0.09 * 0.6) / 3],
  [{ kind: 'box', size: [1, 2, 3] }, 6],
];

describe('primitiveMesh', () => {
  for (const [shape, exact] of shapes) {
    it(`builds a closed, outward-facing ${shape.kind} whose volume approaches the exact one as detail grows`, () => {
      const coarse = primitiveMesh(shape, { radial: 16 });
      const fine = primitiveMesh(shape, { radial: 96 });
      expect(isClosed(coarse)).toBe(true);
      expect(volume(coarse)).toBeGreaterThan(0);
      const errCoarse = Math.abs(volume(coarse) - exact) / exact;
      const errFine = Math.abs(volume(fine) - exact) / exact;
      if (shape.kind === 'box') expect(errCoarse).toBeLessThan(1e-12);
      else {
        expect(errFine).toBeLessThan(errCoarse);
        expect(errFine).toBeLessThan(0.005);
      }
      for (let i = 0; i < fine.normals.length; i += 3) expect(Math.hypot(fine.normals[i], fine.normals[i + 1], fine.normals[i + 2])).toBeCloseTo(1, 12);
      expect(fine.normals.length).toBe(fine.positions.length);
      expect(Math.max(...fine.indices)).toBeLessThan(fine.positions.length / 3);
    });
  }

  it('spans its length along +Y, centred on the origin, with a cone\'s apex at the top', () => {
    const ys = (m: TriangleMesh) => m.positions.filter((_, i) => i % 3 === 1);
    expect(Math.min(...ys(primitiveMesh({ kind: 'cylinder', radius: 0.1, length: 2 })))).toBeCloseTo(-1, 15);
    expect(Math.max(...ys(primitiveMesh({ kind: 'capsule', radius: 0.1, length: 2 })))).toBeCloseTo(1.1, 15);
    const cone = primitiveMesh({ kind: 'cone', radius: 0.1, length: 2 });
    const top = cone.positions.findIndex((v, i) => i % 3 === 1 && v === 1);
    expect([cone.positions[top - 1], cone.positions[top + 1]]).toEqual([0, 0]);
  });
});
