/**
 * Test helper: independent readers for exported files — our BVH reader, three.js's BVHLoader
 * and GLTFLoader, the Khronos glTF-Validator — each returning joint positions per frame by name
 * (or by joint id), so exporter tests can compare against the motion they wrote.
 */
import validator from 'gltf-validator';
import { AnimationMixer, Bone, LoopOnce, Object3D, Quaternion, Vector3 } from 'three';
import { BVHLoader } from 'three/examples/jsm/loaders/BVHLoader.js';
import { GLTFLoader, type GLTF } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { GLTFAnimationPointerExtension } from '@needle-tools/three-animation-pointer';
import { expect } from 'vitest';
import { bvhClipPositions, bvhPositionAt } from '../src/formats/bvh/bvhForwardKinematics.ts';
import { parseBvh } from '../src/formats/bvh/parseBvh.ts';
import type { WorldPoint } from '../src/math/vec3.ts';

/** Positions by joint name per frame, from our own reader's forward kinematics. */
export function readBvhOurs(text: string): Map<string, WorldPoint[]> {
  const r = parseBvh(text);
  if (!r.ok) throw new Error(r.error);
  const clip = r.clip;
  const pos = bvhClipPositions(clip);
  const out = new Map<string, WorldPoint[]>();
  clip.joints.forEach((j, i) => {
    out.set(j.name, Array.from({ length: clip.frameCount }, (_, f) => bvhPositionAt(pos, f, i)));
  });
  return out;
}

/** Positions by joint name per frame, from three.js's BVHLoader (bones posed from its tracks). */
export function readBvhThree(text: string): Map<string, WorldPoint[]> {
  const { skeleton, clip } = new BVHLoader().parse(text);
  const byName = new Map<string, Bone>(skeleton.bones.map((b) => [b.name, b]));
  const frameCount = clip.tracks[0].times.length;
  const out = new Map<string, WorldPoint[]>();
  for (const b of skeleton.bones) if (b.name !== 'ENDSITE') out.set(b.name, []);
  const v = new Vector3();
  const qt = new Quaternion();
  for (let f = 0; f < frameCount; f++) {
    for (const track of clip.tracks) {
      const dot = track.name.lastIndexOf('.');
      const bone = byName.get(track.name.slice(0, dot))!;
      const vals = track.values;
      if (track.name.endsWith('.position')) bone.position.set(vals[f * 3], vals[f * 3 + 1], vals[f * 3 + 2]);
      else bone.quaternion.copy(qt.set(vals[f * 4], vals[f * 4 + 1], vals[f * 4 + 2], vals[f * 4 + 3]));
    }
    skeleton.bones[0].updateMatrixWorld(true);
    for (const b of skeleton.bones) {
      if (b.name === 'ENDSITE') continue;
      b.getWorldPosition(v);
      out.get(b.name)!.push([v.x, v.y, v.z]);
    }
  }
  return out;
}

/**
 * Largest distance, over frames and joints, between the motion written (`frames`, joints named
 * `names`) and the positions a reader found; `map` takes a written point into the file's space.
 */
export function worstNamedError(
  names: string[],
  frames: WorldPoint[][],
  read: Map<string, WorldPoint[]>,
  map: (p: WorldPoint) => WorldPoint = (p) => p,
): number {
  let worst = 0;
  names.forEach((name, j) => {
    const got = read.get(name);
    if (!got) throw new Error(`joint "${name}" is missing from the re-read file`);
    expect(got.length, `frames of "${name}"`).toBe(frames.length);
    frames.forEach((pos, f) => {
      const e = map(pos[j]);
      worst = Math.max(worst, Math.hypot(got[f][0] - e[0], got[f][1] - e[1], got[f][2] - e[2]));
    });
  });
  return worst;
}

/** Largest distance between two motions indexed the same way. */
export function worstError(a: WorldPoint[][], b: WorldPoint[][]): number {
  expect(a.length).toBe(b.length);
  let worst = 0;
  a.forEach((frame, f) =>
    frame.forEach((p, j) => {
      worst = Math.max(worst, Math.hypot(p[0] - b[f][j][0], p[1] - b[f][j][1], p[2] - b[f][j][2]));
    }),
  );
  return worst;
}

/**
 * Runs the Khronos validator and expects no errors, warnings, infos or hints — except infos whose
 * code is in `allowedInfos` (e.g. `INCOMPLETE_EXTENSION_SUPPORT`, which it reports for every use
 * of an extension it checks only in part, such as KHR_animation_pointer).
 */
export async function expectGltfValid(data: Uint8Array | string, allowedInfos: string[] = []): Promise<void> {
  const report = typeof data === 'string' ? await validator.validateString(data) : await validator.validateBytes(data);
  const messages = report.issues.messages.filter((m) => !(m.severity === 2 && allowedInfos.includes(m.code))).map((m) => `${m.code} ${m.pointer ?? ''}: ${m.message}`);
  expect(messages).toEqual([]);
}

// three's FileLoader (which fetches a .gltf's data: URI) reports progress with ProgressEvent,
// a browser class Node lacks; a minimal stand-in is enough.
const g = globalThis as { ProgressEvent?: unknown };
g.ProgressEvent ??= class extends Event {
  readonly lengthComputable: boolean;
  readonly loaded: number;
  readonly total: number;
  constructor(type: string, init: { lengthComputable?: boolean; loaded?: number; total?: number } = {}) {
    super(type);
    this.lengthComputable = init.lengthComputable ?? false;
    this.loaded = init.loaded ?? 0;
    this.total = init.total ?? 0;
  }
};

// GLTFLoader decodes embedded images as a browser does (a blob: URL, fetch, createImageBitmap).
// Node has the first two; the stand-in "decodes" PNG and JPEG to their size and keeps the bytes,
// so a test can check the picture a texture was made from.
(g as { self?: unknown }).self ??= globalThis;
const imageGlobals = globalThis as { createImageBitmap?: unknown };
imageGlobals.createImageBitmap ??= async (blob: Blob) => {
  const bytes = new Uint8Array(await blob.arrayBuffer());
  return { ...imageSize(bytes), bytes, close() {} };
};

/** Width and height of PNG or JPEG bytes (from the IHDR chunk or the first SOF marker). */
export function imageSize(bytes: Uint8Array): { width: number; height: number } {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  if (bytes[0] === 0x89 && bytes[1] === 0x50) return { width: view.getUint32(16), height: view.getUint32(20) };
  for (let at = 2; at + 9 < bytes.length; at += 2 + view.getUint16(at + 2)) {
    const marker = bytes[at + 1];
    if (marker >= 0xc0 && marker <= 0xcf && marker !== 0xc4 && marker !== 0xc8 && marker !== 0xcc) return { width: view.getUint16(at + 7), height: view.getUint16(at + 5) };
  }
  throw new Error('imageSize: not a PNG or JPEG');
}

/**
 * Loads with three.js's GLTFLoader, as a browser would (an ArrayBuffer, or the JSON text); with
 * `animationPointer` also KHR_animation_pointer channels (the needle-tools plugin three.js points to).
 */
export function loadGltfThree(data: Uint8Array | string, options: { animationPointer?: boolean } = {}): Promise<GLTF> {
  const input = typeof data === 'string' ? data : data.slice().buffer;
  const loader = new GLTFLoader();
  if (options.animationPointer) loader.register((parser) => new GLTFAnimationPointerExtension(parser));
  return new Promise((resolve, reject) => loader.parse(input, '', resolve, reject));
}

/**
 * World position of every joint node (node index = joint id, as our writer lays them out) at
 * each key time of the first animation, played by three's AnimationMixer.
 */
export function gltfJointPositions(gltf: GLTF, jointCount: number): WorldPoint[][] {
  const byIndex = new Map<number, Object3D>();
  gltf.scene.traverse((o) => {
    const nodes = gltf.parser.associations.get(o)?.nodes;
    if (nodes !== undefined && nodes < jointCount) byIndex.set(nodes, o);
  });
  const clip = gltf.animations[0];
  const mixer = new AnimationMixer(gltf.scene);
  const action = mixer.clipAction(clip);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const v = new Vector3();
  return Array.from(clip.tracks[0].times, (t) => {
    mixer.setTime(t);
    gltf.scene.updateMatrixWorld(true);
    return Array.from({ length: jointCount }, (_, j) => {
      byIndex.get(j)!.getWorldPosition(v);
      return [v.x, v.y, v.z] as WorldPoint;
    });
  });
}
