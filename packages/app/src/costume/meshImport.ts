import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MAX_MESH_VERTICES, parseObj, type SceneMesh } from '@flipbook3d/core';

/** An imported mesh and the colour its file gave it (sRGB hex), if any. */
export type MeshImport = { ok: true; mesh: Omit<SceneMesh, 'id'>; color: string | null; notes: string[] } | { ok: false; error: string };

/** Largest mesh file read (bytes). */
export const MAX_MESH_FILE = 64 * 1024 * 1024;

/**
 * Reads an OBJ, glTF or GLB file into one mesh in metres (every glTF mesh merged with its node
 * transforms applied; OBJ through core's reader). Textures are not imported yet: the first
 * material's base colour is kept and the loss is noted.
 */
export async function importMeshFile(file: File): Promise<MeshImport> {
  if (file.size > MAX_MESH_FILE) return { ok: false, error: `"${file.name}" is ${Math.round(file.size / 1e6)} MB; meshes up to ${MAX_MESH_FILE / 1e6} MB can be imported.` };
  const name = file.name;
  if (/\.obj$/i.test(name)) {
    const r = parseObj(await file.text());
    if (!r.ok) return { ok: false, error: `"${name}" could not be read: ${r.error}.` };
    return { ok: true, mesh: { name, ...r.mesh }, color: null, notes: r.warnings };
  }
  if (!/\.(glb|gltf)$/i.test(name)) return { ok: false, error: `"${name}" is not an OBJ, glTF or GLB file.` };
  let gltf;
  try {
    const data = /\.glb$/i.test(name) ? await file.arrayBuffer() : await file.text();
    gltf = await new GLTFLoader().parseAsync(data, '');
  } catch (e) {
    return { ok: false, error: `"${name}" could not be read: ${e instanceof Error ? e.message : String(e)}.` };
  }
  const positions: number[] = [];
  const normals: number[] = [];
  const uvs: number[] = [];
  const indices: number[] = [];
  let allUv = true;
  let color: string | null = null;
  let textured = false;
  gltf.scene.updateMatrixWorld(true);
  const v = new THREE.Vector3();
  const normalMatrix = new THREE.Matrix3();
  gltf.scene.traverse((o) => {
    if (!(o instanceof THREE.Mesh)) return;
    const g = (o.geometry as THREE.BufferGeometry).clone();
    if (!g.getAttribute('normal')) g.computeVertexNormals();
    const pos = g.getAttribute('position');
    const nor = g.getAttribute('normal');
    const uv = g.getAttribute('uv');
    const base = positions.length / 3;
    normalMatrix.getNormalMatrix(o.matrixWorld);
    for (let i = 0; i < pos.count; i++) {
      v.fromBufferAttribute(pos, i).applyMatrix4(o.matrixWorld);
      positions.push(v.x, v.y, v.z);
      v.fromBufferAttribute(nor, i).applyMatrix3(normalMatrix).normalize();
      normals.push(v.x, v.y, v.z);
      if (uv) uvs.push(uv.getX(i), uv.getY(i));
    }
    if (!uv) allUv = false;
    const index = g.getIndex();
    if (index) for (let i = 0; i < index.count; i++) indices.push(base + index.getX(i));
    else for (let i = 0; i < pos.count; i++) indices.push(base + i);
    const m = Array.isArray(o.material) ? o.material[0] : o.material;
    if (color === null && m && 'color' in m && m.color instanceof THREE.Color) color = `#${m.color.getHexString(THREE.SRGBColorSpace)}`;
    if (m && 'map' in m && m.map) textured = true;
    g.dispose();
  });
  if (indices.length === 0) return { ok: false, error: `"${name}" has no triangle meshes.` };
  if (positions.length / 3 > MAX_MESH_VERTICES) return { ok: false, error: `"${name}" has ${positions.length / 3} vertices; at most ${MAX_MESH_VERTICES} can be imported.` };
  const notes = textured ? [`"${name}" has textures, which are not imported yet; its base colour is used`] : [];
  return { ok: true, mesh: { name, positions, normals, uvs: allUv ? uvs : null, indices }, color, notes };
}
