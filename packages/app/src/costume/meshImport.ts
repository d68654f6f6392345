import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { MAX_MESH_VERTICES, parseObj, type SceneMesh } from '@flipbook3d/core';

/** An imported mesh, the colour its file gave it (sRGB hex) and its base-colour texture (a PNG data URL), if any. */
export type MeshImport = { ok: true; mesh: Omit<SceneMesh, 'id'>; color: string | null; texture: string | null; notes: string[] } | { ok: false; error: string };

/** Largest texture side kept (pixels); bigger ones are scaled down so the project stays small. */
const MAX_TEXTURE = 1024;

/** A texture's image as a PNG data URL, at most {@link MAX_TEXTURE} pixels a side. */
function textureDataUrl(tex: THREE.Texture): string | null {
  const img = tex.image as CanvasImageSource & { width: number; height: number };
  if (!img?.width || !img.height) return null;
  const k = Math.min(1, MAX_TEXTURE / Math.max(img.width, img.height));
  const c = document.createElement('canvas');
  c.width = Math.round(img.width * k);
  c.height = Math.round(img.height * k);
  c.getContext('2d')!.drawImage(img, 0, 0, c.width, c.height);
  return c.toDataURL('image/png');
}

/** Largest mesh file read (bytes). */
export const MAX_MESH_FILE = 64 * 1024 * 1024;

/**
 * Reads an OBJ, glTF or GLB file into one mesh in metres (every glTF mesh merged with its node
 * transforms applied; OBJ through core's reader). From glTF the first material's base colour
 * and base-colour texture are kept (the texture as a data URL inside the project, applied with
 * the mesh's uvs); other materials of a multi-material file are noted as dropped.
 */
export async function importMeshFile(file: File): Promise<MeshImport> {
  if (file.size > MAX_MESH_FILE) return { ok: false, error: `"${file.name}" is ${Math.round(file.size / 1e6)} MB; meshes up to ${MAX_MESH_FILE / 1e6} MB can be imported.` };
  const name = file.name;
  if (/\.obj$/i.test(name)) {
    const r = parseObj(await file.text());
    if (!r.ok) return { ok: false, error: `"${name}" could not be read: ${r.error}.` };
    return { ok: true, mesh: { name, ...r.mesh }, color: null, texture: null, notes: r.warnings };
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
  let texture: string | null = null;
  const materials = new Set<THREE.Material>();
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
    if (m) materials.add(m);
    if (color === null && m && 'color' in m && m.color instanceof THREE.Color) color = `#${m.color.getHexString(THREE.SRGBColorSpace)}`;
    if (texture === null && m && 'map' in m && m.map instanceof THREE.Texture) texture = textureDataUrl(m.map);
    g.dispose();
  });
  if (indices.length === 0) return { ok: false, error: `"${name}" has no triangle meshes.` };
  if (positions.length / 3 > MAX_MESH_VERTICES) return { ok: false, error: `"${name}" has ${positions.length / 3} vertices; at most ${MAX_MESH_VERTICES} can be imported.` };
  const notes = materials.size > 1 ? [`"${name}" has ${materials.size} materials; the first one's colour and texture are used for the whole mesh`] : [];
  if (texture && !allUv) {
    notes.push(`"${name}" has a texture but not every part has texture coordinates, so the texture is left off`);
    texture = null;
  }
  return { ok: true, mesh: { name, positions, normals, uvs: allUv ? uvs : null, indices }, color, texture, notes };
}
