import { MAX_MESH_VERTICES } from '../document/objectProblems.ts';
import { plural } from '../text/plural.ts';
import type { TriangleMesh } from './primitiveMesh.ts';

/** Limits that keep a hostile or huge OBJ file from exhausting memory. */
export interface ObjLimits {
  /** Most characters of text read. */
  maxChars: number;
  /** Most output vertices (distinct position/uv/normal corners). */
  maxVertices: number;
  /** Most output triangles. */
  maxTriangles: number;
}
export const OBJ_LIMITS_DEFAULTS: ObjLimits = { maxChars: 64 * 1024 * 1024, maxVertices: MAX_MESH_VERTICES, maxTriangles: 2 * MAX_MESH_VERTICES };

/** A parsed OBJ: one mesh (every group and object merged), with uvs if every corner had one. */
export type ObjResult =
  | { ok: true; mesh: TriangleMesh & { uvs: number[] | null }; warnings: string[] }
  | { ok: false; error: string };

const IGNORED = new Set(['o', 'g', 's', 'usemtl', 'mtllib', 'l', 'p', 'vp']);

/**
 * Reads Wavefront OBJ text: `v`, `vt`, `vn` and `f` (any polygon, fan-triangulated; `v`,
 * `v/vt`, `v//vn`, `v/vt/vn`; negative indices count back from the latest). Groups, objects,
 * smoothing, materials, lines and points are skipped with one warning each. Missing normals are
 * computed (area-weighted face normals summed per position). Never throws: a malformed line or
 * a limit exceeded comes back as an error naming the line, e.g. `line 12: face index 9 is past
 * the 8 vertices so far`.
 */
export function parseObj(text: string, limits: Partial<ObjLimits> = {}): ObjResult {
  const lim = { ...OBJ_LIMITS_DEFAULTS, ...limits };
  if (text.length > lim.maxChars) return { ok: false, error: `the file has ${text.length} characters, more than the limit of ${lim.maxChars}` };
  const v: number[] = [];
  const vt: number[] = [];
  const vn: number[] = [];
  const out = { positions: [] as number[], normals: [] as number[], uvs: [] as number[], indices: [] as number[] };
  const corner = new Map<string, number>();
  let allUv = true;
  let allNormals = true;
  const skipped = new Map<string, number>();
  const lines = text.split(/\r?\n/);
  for (let ln = 0; ln < lines.length; ln++) {
    const line = lines[ln].replace(/#.*/, '').trim();
    if (line === '') continue;
    const parts = line.split(/\s+/);
    const tag = parts[0];
    const at = `line ${ln + 1}`;
    if (tag === 'v' || tag === 'vn' || tag === 'vt') {
      const need = tag === 'vt' ? 2 : 3;
      const nums = parts.slice(1, 1 + need).map(Number);
      if (nums.length < need || !nums.every(Number.isFinite) || nums.some((x) => Math.abs(x) > 1e15)) {
        return { ok: false, error: `${at}: "${tag}" needs ${need} finite numbers, got "${parts.slice(1).join(' ')}"` };
      }
      (tag === 'v' ? v : tag === 'vn' ? vn : vt).push(...nums);
    } else if (tag === 'f') {
      if (parts.length < 4) return { ok: false, error: `${at}: a face needs at least 3 corners` };
      const ids: number[] = [];
      for (const ref of parts.slice(1)) {
        const [ps, ts, ns] = ref.split('/');
        const pi = index(ps, v.length / 3);
        if (typeof pi === 'string') return { ok: false, error: `${at}: ${pi.replace('%', 'vertex')}` };
        const ti = ts ? index(ts, vt.length / 2) : -1;
        if (typeof ti === 'string') return { ok: false, error: `${at}: ${ti.replace('%', 'texture coordinate')}` };
        const ni = ns ? index(ns, vn.length / 3) : -1;
        if (typeof ni === 'string') return { ok: false, error: `${at}: ${ni.replace('%', 'normal')}` };
        if (ti < 0) allUv = false;
        if (ni < 0) allNormals = false;
        const key = `${pi}/${ti}/${ni}`;
        let id = corner.get(key);
        if (id === undefined) {
          id = out.positions.length / 3;
          if (id >= lim.maxVertices) return { ok: false, error: `${at}: more than ${lim.maxVertices} vertices` };
          corner.set(key, id);
          out.positions.push(v[3 * pi], v[3 * pi + 1], v[3 * pi + 2]);
          out.uvs.push(ti >= 0 ? vt[2 * ti] : 0, ti >= 0 ? vt[2 * ti + 1] : 0);
          out.normals.push(ni >= 0 ? vn[3 * ni] : 0, ni >= 0 ? vn[3 * ni + 1] : 0, ni >= 0 ? vn[3 * ni + 2] : 0);
        }
        ids.push(id);
      }
      for (let k = 1; k + 1 < ids.length; k++) out.indices.push(ids[0], ids[k], ids[k + 1]);
      if (out.indices.length / 3 > lim.maxTriangles) return { ok: false, error: `${at}: more than ${lim.maxTriangles} triangles` };
    } else if (IGNORED.has(tag)) {
      skipped.set(tag, (skipped.get(tag) ?? 0) + 1);
    } else {
      return { ok: false, error: `${at}: unknown statement "${tag.slice(0, 20)}" (this is not an OBJ file?)` };
    }
  }
  if (out.indices.length === 0) return { ok: false, error: 'the file has no faces' };
  const warnings = [...skipped].map(([tag, n]) => `skipped ${plural(n, `"${tag}" line`)}`);
  if (!allNormals) {
    computeNormals(out.positions, out.indices, out.normals);
    if (vn.length > 0) warnings.push('some corners had no normal, so all normals were computed');
  }
  return { ok: true, mesh: { positions: out.positions, normals: out.normals, indices: out.indices, uvs: allUv ? out.uvs : null }, warnings };
}

/** A 1-based (or negative, counting back) OBJ index as 0-based, or a message with % for the kind. */
function index(s: string, count: number): number | string {
  if (!/^-?\d+$/.test(s)) return `"${s.slice(0, 20)}" is not a % index`;
  const n = Number(s);
  const i = n < 0 ? count + n : n - 1;
  if (n === 0 || i < 0 || i >= count) return `% index ${s} is out of range (${count} so far)`;
  return i;
}

/** Area-weighted vertex normals; vertices sharing a position but not a corner key still each get their own. */
function computeNormals(p: number[], idx: number[], n: number[]): void {
  n.fill(0);
  for (let t = 0; t < idx.length; t += 3) {
    const [a, b, c] = [3 * idx[t], 3 * idx[t + 1], 3 * idx[t + 2]];
    const ux = p[b] - p[a], uy = p[b + 1] - p[a + 1], uz = p[b + 2] - p[a + 2];
    const vx = p[c] - p[a], vy = p[c + 1] - p[a + 1], vz = p[c + 2] - p[a + 2];
    const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    for (const k of [a, b, c]) {
      n[k] += nx;
      n[k + 1] += ny;
      n[k + 2] += nz;
    }
  }
  for (let k = 0; k < n.length; k += 3) {
    const l = Math.hypot(n[k], n[k + 1], n[k + 2]);
    if (l > 0) {
      n[k] /= l;
      n[k + 1] /= l;
      n[k + 2] /= l;
    } else n[k + 1] = 1;
  }
}
