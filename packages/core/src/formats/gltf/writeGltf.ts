import { mat4Compose, mat4Decompose, mat4InvertAffine, mat4Multiply, type Mat4 } from '../../math/mat4.ts';
import { quatConjugate, quatIdentity, quatMultiply, quatNearest, quatRotate, type Quat } from '../../math/quat.ts';
import { scale, sub, type Vec3, type WorldPoint } from '../../math/vec3.ts';
import { segmentFrames } from '../../skeleton/segmentFrames.ts';
import type { JointId, Skeleton } from '../../skeleton/skeleton.ts';
import { spanningTree } from '../../skeleton/spanningTree.ts';
import { checkMotion, figureHeight, type JointMotion } from '../checkMotion.ts';
import { exportJointNames, exportRoot, uniqueToken, type JointNaming } from '../jointNames.ts';
import { align4, base64Encode, packGlb } from './glbContainer.ts';
import { stickFigure, type RigidMesh } from './stickFigure.ts';

/** Options for {@link writeGlb} and {@link writeGltf}; defaults in {@link GLTF_WRITE_DEFAULTS}. */
export interface GltfWriteOptions {
  /** Root of the joint hierarchy; default `hips` under the Mixamo naming, else the skeleton's most central joint. */
  root: JointId | undefined;
  /** Node names: the skeleton's own, or Mixamo names (`mixamorig:Hips`…) for biped points. */
  naming: JointNaming;
  /** Metres per scene unit (glTF is in metres). */
  unitScale: number;
  /** Add a box per segment bound to its joint (the skin needs some mesh; turn off when `meshes` has one). */
  stickFigure: boolean;
  /** The boxes' side, as a fraction of the figure height. */
  stickWidth: number;
  /** Extra meshes (costume pieces), each bound rigidly to one joint. */
  meshes: RigidMesh[];
  /** Name of the single animation. */
  animationName: string;
  /** Scene objects (costume, props, cameras, lights) as their own animated nodes; see {@link GltfObject}. */
  objects: GltfObject[];
}

/** An image embedded in the file (a bufferView), e.g. a texture. */
export interface GltfImage {
  bytes: Uint8Array;
  mimeType: 'image/png' | 'image/jpeg';
}

/**
 * A scene object baked for export: its world matrix (scene units) and visibility on every motion
 * frame — one entry for a motion with no frames — written as a node with translation, rotation
 * and scale keys. With a `joint` the node hangs under that joint's node (so in Blender a costume
 * piece is parented to its bone) and its keys are relative to it; otherwise under the scene root.
 * A hidden frame is written as scale 0, and the scale of an object that is ever hidden is keyed
 * STEP, so it vanishes on the frame and does not shrink into it: the visibility extension
 * (KHR_node_visibility) is neither checked by the Khronos validator nor read by three.js, while
 * scale 0 is shown by every reader. Shear, which only a non-uniformly scaled group with rotated
 * children produces, cannot be written and is dropped.
 */
export interface GltfObject {
  name: string;
  joint: JointId | null;
  world: Mat4[];
  visible: boolean[];
  /**
   * A triangle mesh in the object's own frame, with a linear RGBA colour; optionally a base-colour
   * `texture` (multiplied by the colour) mapped by `uvs` (u, v per vertex, glTF's top-left origin),
   * `unlit` (KHR_materials_unlit: drawn without lighting, as the editor draws pictures), `blend`
   * (alpha-blended, for pictures transparent around their content; a colour alpha below 1 blends
   * too) and `doubleSided` (flat 2D objects).
   */
  mesh: {
    positions: number[];
    normals: number[];
    indices: number[];
    color: [number, number, number, number];
    uvs?: number[];
    texture?: GltfImage;
    unlit?: boolean;
    blend?: boolean;
    doubleSided?: boolean;
  } | null;
  /**
   * The colour on every frame, linear RGBA, when it is keyed: written as a KHR_animation_pointer
   * track of the object's own material's `baseColorFactor` (of its light's `color`, RGB, for a light).
   */
  colors?: [number, number, number, number][];
  /** A camera looking down the node's −Z; `aspect` is width / height; `yfov` radians; `ymag` half the view height. */
  camera: { type: 'perspective'; yfov: number; aspect: number; znear: number; zfar: number } | { type: 'orthographic'; ymag: number; aspect: number; znear: number; zfar: number } | null;
  /** A KHR_lights_punctual light shining down the node's −Z; linear RGB colour. */
  light: { type: 'directional' | 'point'; color: [number, number, number]; intensity: number } | null;
}

export const GLTF_WRITE_DEFAULTS: GltfWriteOptions = {
  root: undefined,
  naming: 'skeleton',
  unitScale: 1,
  stickFigure: true,
  stickWidth: 0.02,
  meshes: [],
  animationName: 'flipbook',
  objects: [],
};

/** What was written, besides the bytes. */
export interface GltfWriteReport {
  /** Segments left out of the hierarchy to break cycles, as `"a>b"` keys. */
  brokenSegments: string[];
  /** By joint id: that joint's node name. */
  jointNames: string[];
}

/** A binary glTF (.glb). */
export function writeGlb(skeleton: Skeleton, motion: JointMotion, options: Partial<GltfWriteOptions> = {}): GltfWriteReport & { bytes: Uint8Array } {
  const { json, bin, report } = buildGltf(skeleton, motion, options);
  json.buffers = [{ byteLength: bin.length }];
  return { ...report, bytes: packGlb(json, bin) };
}

/** A text glTF (.gltf) with its buffer embedded as a base64 data URI. */
export function writeGltf(skeleton: Skeleton, motion: JointMotion, options: Partial<GltfWriteOptions> = {}): GltfWriteReport & { text: string } {
  const { json, bin, report } = buildGltf(skeleton, motion, options);
  json.buffers = [{ byteLength: bin.length, uri: `data:application/octet-stream;base64,${base64Encode(bin)}` }];
  return { ...report, text: JSON.stringify(json) };
}

type Json = Record<string, unknown> & { buffers?: unknown[] };

const FLOAT = 5126;
const UNSIGNED_BYTE = 5121;
const UNSIGNED_SHORT = 5123;
const UNSIGNED_INT = 5125;
const ARRAY_BUFFER = 34962;
const ELEMENT_ARRAY_BUFFER = 34963;

/** Collects typed arrays into one 4-byte-aligned buffer, one bufferView and accessor each. */
class BufferBuilder {
  private chunks: Uint8Array[] = [];
  private size = 0;
  readonly bufferViews: Record<string, unknown>[] = [];
  readonly accessors: Record<string, unknown>[] = [];

  /** Adds an accessor over `data`; returns its index. */
  add(
    data: Float32Array | Uint8Array | Uint16Array | Uint32Array,
    type: 'SCALAR' | 'VEC2' | 'VEC3' | 'VEC4' | 'MAT4',
    target?: number,
    bounds = false,
  ): number {
    const componentType =
      data instanceof Float32Array ? FLOAT : data instanceof Uint8Array ? UNSIGNED_BYTE : data instanceof Uint16Array ? UNSIGNED_SHORT : UNSIGNED_INT;
    const width = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT4: 16 }[type];
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    const view = this.addView(bytes);
    if (target !== undefined) this.bufferViews[view].target = target;
    const accessor: Record<string, unknown> = {
      bufferView: view,
      componentType,
      count: data.length / width,
      type,
    };
    if (bounds) {
      const min = new Array<number>(width).fill(Infinity);
      const max = new Array<number>(width).fill(-Infinity);
      for (let i = 0; i < data.length; i++) {
        min[i % width] = Math.min(min[i % width], data[i]);
        max[i % width] = Math.max(max[i % width], data[i]);
      }
      accessor.min = min;
      accessor.max = max;
    }
    this.accessors.push(accessor);
    return this.accessors.length - 1;
  }

  /** Adds a bufferView over `bytes` (an embedded image, or an accessor's data); returns its index. */
  addView(bytes: Uint8Array): number {
    this.bufferViews.push({ buffer: 0, byteOffset: this.size, byteLength: bytes.length });
    this.chunks.push(bytes);
    const padded = align4(bytes.length);
    if (padded > bytes.length) this.chunks.push(new Uint8Array(padded - bytes.length));
    this.size += padded;
    return this.bufferViews.length - 1;
  }

  bytes(): Uint8Array {
    const out = new Uint8Array(this.size);
    let at = 0;
    for (const c of this.chunks) {
      out.set(c, at);
      at += c.length;
    }
    return out;
  }
}

/**
 * The glTF document for a point skeleton's motion.
 *
 * Nodes: one per joint (node i = joint i), arranged as the {@link spanningTree} (cycles broken and
 * reported); several connected parts hang under a still node `flipbook_root`. All joint nodes
 * form one skin whose inverse bind matrices undo the rest pose (rest rotations are the identity,
 * so each is a translation). Each joint node's world rotation is its {@link segmentFrames}
 * twist-minimising bone frame and its world position the joint's position; the one animation
 * keys every joint's local translation and rotation per frame at `fps` (LINEAR), so the joints
 * land exactly on the input positions even where the motion stretches a segment. The skinned
 * mesh node sits at the scene root with no transform, as the spec asks.
 */
function buildGltf(skeleton: Skeleton, motion: JointMotion, options: Partial<GltfWriteOptions>): { json: Json; bin: Uint8Array; report: GltfWriteReport } {
  const opts = { ...GLTF_WRITE_DEFAULTS, ...options };
  checkMotion('writeGltf', skeleton, motion);
  const n = skeleton.joints.length;
  if (n === 0) throw new Error('writeGltf: the skeleton has no joints');
  if (!(Number.isFinite(opts.unitScale) && opts.unitScale > 0)) throw new Error(`writeGltf: unitScale must be a positive number, got ${opts.unitScale}`);
  opts.meshes.forEach((m, i) => checkMesh(m, i, n));
  opts.objects.forEach((o, i) => checkObject(o, i, n, Math.max(1, motion.frames.length)));

  const k = opts.unitScale;
  const toMetres = (p: WorldPoint): WorldPoint => scale(p, k);
  const rest = skeleton.joints.map((j) => toMetres(j.rest));
  const frames = motion.frames.map((pos) => pos.map(toMetres));
  const tree = spanningTree(skeleton, exportRoot(skeleton, opts.naming, opts.root));
  const q = segmentFrames(skeleton, tree, motion.frames);

  const taken = new Set<string>();
  const multiPart = tree.roots.length > 1;
  const virtualName = multiPart ? uniqueToken('flipbook_root', taken) : '';
  const names = exportJointNames(skeleton, opts.naming, taken);
  const virtualNode = multiPart ? n : -1;
  const jointNodes = multiPart ? [...Array(n).keys(), virtualNode] : [...Array(n).keys()];

  const nodes: Record<string, unknown>[] = skeleton.joints.map((_, j) => {
    const p = tree.parent[j];
    const node: Record<string, unknown> = { name: names[j], translation: p >= 0 ? sub(rest[j], rest[p]) : rest[j] };
    if (tree.children[j].length) node.children = tree.children[j];
    return node;
  });
  if (multiPart) nodes.push({ name: virtualName, children: tree.roots });
  const sceneRoot = multiPart ? virtualNode : tree.roots[0];

  const buf = new BufferBuilder();
  // Inverse bind matrices: column-major translate(-rest world position).
  const ibm = new Float32Array(16 * jointNodes.length);
  jointNodes.forEach((node, i) => {
    const p = node === virtualNode ? ([0, 0, 0] as Vec3) : rest[node];
    ibm.set([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -p[0], -p[1], -p[2], 1], 16 * i);
  });
  const skin = { joints: jointNodes, inverseBindMatrices: buf.add(ibm, 'MAT4'), skeleton: sceneRoot };

  const meshes = opts.stickFigure ? [...stickFigure(skeleton, tree, opts.stickWidth * Math.max(figureHeight(skeleton), 1e-6)), ...opts.meshes] : opts.meshes;
  if (meshes.length === 0) throw new Error('writeGltf: nothing to skin — turn on stickFigure or pass meshes');
  const skinIndex = (joint: JointId) => jointNodes.indexOf(joint);
  const json: Json = { asset: { version: '2.0', generator: 'Flipbook3D' }, scene: 0 };
  const useExtension = (name: string) => {
    const used = ((json.extensionsUsed as string[] | undefined) ??= []);
    if (!used.includes(name)) used.push(name);
  };
  const materials: Record<string, unknown>[] = [];
  const materialFor = new Map<string, number>();
  const textureFor = new Map<Uint8Array, number>();
  const textureOf = (image: GltfImage): number => {
    let t = textureFor.get(image.bytes);
    if (t === undefined) {
      // One sampler for every picture: smooth, clamped at the edges as the editor shows them.
      json.samplers ??= [{ magFilter: 9729, minFilter: 9987, wrapS: 33071, wrapT: 33071 }];
      const images = ((json.images as unknown[] | undefined) ??= []);
      const textures = ((json.textures as unknown[] | undefined) ??= []);
      images.push({ bufferView: buf.addView(image.bytes), mimeType: image.mimeType });
      textures.push({ sampler: 0, source: images.length - 1 });
      t = textures.length - 1;
      textureFor.set(image.bytes, t);
    }
    return t;
  };
  const ownNames = new Set<string>();
  /**
   * The material for a look. `own` (the name of an object whose colour is animated) gets a
   * material nobody shares, named uniquely after it: readers bind a pointer track to a material
   * by its name (three.js's plugin does), and unnamed materials would all look alike.
   */
  const material = (color: [number, number, number, number], look: Pick<NonNullable<GltfObject['mesh']>, 'texture' | 'unlit' | 'blend' | 'doubleSided'> = {}, own: string | null = null) => {
    const pbr: Record<string, unknown> = { baseColorFactor: color, metallicFactor: 0, roughnessFactor: 0.8 };
    if (look.texture) pbr.baseColorTexture = { index: textureOf(look.texture) };
    const m: Record<string, unknown> = { pbrMetallicRoughness: pbr };
    if (look.blend || color[3] < 1) m.alphaMode = 'BLEND';
    if (look.doubleSided) m.doubleSided = true;
    if (look.unlit) {
      useExtension('KHR_materials_unlit');
      m.extensions = { KHR_materials_unlit: {} };
    }
    if (own !== null) {
      let name = own;
      for (let i = 2; ownNames.has(name); i++) name = `${own} ${i}`;
      ownNames.add(name);
      materials.push({ name, ...m });
      return materials.length - 1;
    }
    const key = JSON.stringify(m);
    if (!materialFor.has(key)) {
      materialFor.set(key, materials.length);
      materials.push(m);
    }
    return materialFor.get(key)!;
  };
  // The stick figure's boxes share one primitive; each extra mesh is its own primitive.
  const groups: RigidMesh[][] = opts.stickFigure ? [meshes.slice(0, meshes.length - opts.meshes.length), ...opts.meshes.map((m) => [m])] : opts.meshes.map((m) => [m]);
  const jointCount = jointNodes.length;
  const primitives = groups.map((group) => primitive(group, buf, skinIndex, jointCount, k, material));

  const nodeCount = nodes.length;
  nodes.push({ name: 'skinned mesh', mesh: 0, skin: 0 });

  Object.assign(json, { scenes: [{ nodes: [sceneRoot, nodeCount] }], nodes, skins: [skin], meshes: [{ name: 'figure', primitives }], materials });
  // Scene objects: each frame's transform relative to its parent node — the joint node's world
  // transform is T(position) · R(bone frame), the same as the animation below writes.
  const jointWorld = (f: number, j: JointId): Mat4 => (frames.length ? mat4Compose(frames[f][j], q[f][j], [1, 1, 1]) : mat4Compose(rest[j], quatIdentity(), [1, 1, 1]));
  const objectTracks = opts.objects.map((o) => {
    const node: Record<string, unknown> = { name: o.name };
    const index = nodes.length;
    nodes.push(node);
    if (o.joint === null) (json.scenes as { nodes: number[] }[])[0].nodes.push(index);
    else {
      const parent = nodes[o.joint];
      parent.children = [...((parent.children as number[] | undefined) ?? []), index];
    }
    let color: { pointer: string; values: number[][]; type: 'VEC3' | 'VEC4' } | null = null;
    if (o.mesh) {
      const gltfMeshes = json.meshes as Record<string, unknown>[];
      node.mesh = gltfMeshes.length;
      const { texture, unlit, blend, doubleSided } = o.mesh;
      const m = material(o.mesh.color, { texture, unlit, blend, doubleSided }, o.colors ? `${o.name} colour` : null);
      gltfMeshes.push({ name: o.name, primitives: [plainPrimitive(o.mesh, buf, k, m)] });
      if (o.colors) color = { pointer: `/materials/${m}/pbrMetallicRoughness/baseColorFactor`, values: o.colors, type: 'VEC4' };
    }
    if (o.camera) {
      const cameras = ((json.cameras as Record<string, unknown>[] | undefined) ??= []);
      node.camera = cameras.length;
      const c = o.camera;
      cameras.push(
        c.type === 'perspective'
          ? { type: 'perspective', perspective: { yfov: c.yfov, aspectRatio: c.aspect, znear: c.znear * k, zfar: c.zfar * k } }
          : { type: 'orthographic', orthographic: { xmag: c.ymag * c.aspect * k, ymag: c.ymag * k, znear: c.znear * k, zfar: c.zfar * k } },
      );
    }
    if (o.light) {
      useExtension('KHR_lights_punctual');
      const ext = ((json.extensions as { KHR_lights_punctual: { lights: unknown[] } } | undefined) ??= { KHR_lights_punctual: { lights: [] } });
      const light = ext.KHR_lights_punctual.lights.length;
      node.extensions = { KHR_lights_punctual: { light } };
      ext.KHR_lights_punctual.lights.push({ name: o.name, type: o.light.type, color: o.light.color, intensity: o.light.intensity });
      if (o.colors) color = { pointer: `/extensions/KHR_lights_punctual/lights/${light}/color`, values: o.colors.map((c) => c.slice(0, 3)), type: 'VEC3' };
    }
    const trs = o.world.map((w, f) => {
      const scaled = [...w];
      scaled[12] *= k;
      scaled[13] *= k;
      scaled[14] *= k;
      const local = o.joint === null ? scaled : mat4Multiply(mat4InvertAffine(jointWorld(f, o.joint)), scaled);
      const d = mat4Decompose(local);
      return { ...d, scale: o.visible[f] ? d.scale : ([0, 0, 0] as Vec3) };
    });
    for (let f = 1; f < trs.length; f++) trs[f].rotation = quatNearest(trs[f].rotation, trs[f - 1].rotation);
    node.translation = trs[0].translation;
    node.rotation = trs[0].rotation;
    node.scale = trs[0].scale;
    return { index, trs, hides: o.visible.includes(false), color };
  });

  if (frames.length > 0) {
    const times = new Float32Array(frames.map((_, f) => f / motion.fps));
    const input = buf.add(times, 'SCALAR', undefined, true);
    const samplers: Record<string, unknown>[] = [];
    const channels: Record<string, unknown>[] = [];
    for (let j = 0; j < n; j++) {
      const p = tree.parent[j];
      const t = new Float32Array(3 * frames.length);
      const r = new Float32Array(4 * frames.length);
      let prev: Quat | null = null;
      frames.forEach((pos, f) => {
        const parentRot = p >= 0 ? q[f][p] : quatIdentity();
        const inv = quatConjugate(parentRot);
        const local = quatMultiply(inv, q[f][j]);
        const rot: Quat = prev ? quatNearest(local, prev) : local;
        prev = rot;
        t.set(p >= 0 ? quatRotate(inv, sub(pos[j], pos[p])) : pos[j], 3 * f);
        r.set(rot, 4 * f);
      });
      samplers.push({ input, output: buf.add(t, 'VEC3'), interpolation: 'LINEAR' });
      channels.push({ sampler: samplers.length - 1, target: { node: j, path: 'translation' } });
      samplers.push({ input, output: buf.add(r, 'VEC4'), interpolation: 'LINEAR' });
      channels.push({ sampler: samplers.length - 1, target: { node: j, path: 'rotation' } });
    }
    for (const { index, trs, hides, color } of objectTracks) {
      const paths = [
        ['translation', 'VEC3', (x: (typeof trs)[number]) => x.translation],
        ['rotation', 'VEC4', (x: (typeof trs)[number]) => x.rotation],
        ['scale', 'VEC3', (x: (typeof trs)[number]) => x.scale],
      ] as const;
      for (const [path, type, get] of paths) {
        const interpolation = path === 'scale' && hides ? 'STEP' : 'LINEAR';
        samplers.push({ input, output: buf.add(new Float32Array(trs.flatMap(get)), type), interpolation });
        channels.push({ sampler: samplers.length - 1, target: { node: index, path } });
      }
      if (color) {
        useExtension('KHR_animation_pointer');
        samplers.push({ input, output: buf.add(new Float32Array(color.values.flat()), color.type), interpolation: 'LINEAR' });
        channels.push({ sampler: samplers.length - 1, target: { path: 'pointer', extensions: { KHR_animation_pointer: { pointer: color.pointer } } } });
      }
    }
    json.animations = [{ name: opts.animationName, samplers, channels }];
  }
  json.accessors = buf.accessors;
  json.bufferViews = buf.bufferViews;
  return { json, bin: buf.bytes(), report: { brokenSegments: tree.brokenSegments, jointNames: names } };
}

/** One skinned primitive from rigid meshes: JOINTS_0 = (joint, 0, 0, 0), WEIGHTS_0 = (1, 0, 0, 0). */
function primitive(
  group: RigidMesh[],
  buf: BufferBuilder,
  skinIndex: (j: JointId) => number,
  jointCount: number,
  unitScale: number,
  material: (c: [number, number, number, number]) => number,
): Record<string, unknown> {
  const vertexCount = group.reduce((s, m) => s + m.positions.length / 3, 0);
  const positions = new Float32Array(3 * vertexCount);
  const normals = new Float32Array(3 * vertexCount);
  const joints = jointCount <= 256 ? new Uint8Array(4 * vertexCount) : new Uint16Array(4 * vertexCount);
  const weights = new Float32Array(4 * vertexCount);
  const indexList: number[] = [];
  const hasNormals = group.every((m) => m.normals);
  let base = 0;
  for (const m of group) {
    const count = m.positions.length / 3;
    for (let i = 0; i < m.positions.length; i++) positions[3 * base + i] = m.positions[i] * unitScale;
    if (hasNormals) normals.set(m.normals!, 3 * base);
    for (let v = 0; v < count; v++) {
      joints[4 * (base + v)] = skinIndex(m.joint);
      weights[4 * (base + v)] = 1;
    }
    for (const i of m.indices) indexList.push(base + i);
    base += count;
  }
  const attributes: Record<string, number> = { POSITION: buf.add(positions, 'VEC3', ARRAY_BUFFER, true) };
  if (hasNormals) attributes.NORMAL = buf.add(normals, 'VEC3', ARRAY_BUFFER);
  attributes.JOINTS_0 = buf.add(joints, 'VEC4', ARRAY_BUFFER);
  attributes.WEIGHTS_0 = buf.add(weights, 'VEC4', ARRAY_BUFFER);
  const indices = vertexCount <= 65535 ? new Uint16Array(indexList) : new Uint32Array(indexList);
  return {
    attributes,
    indices: buf.add(indices, 'SCALAR', ELEMENT_ARRAY_BUFFER),
    material: material(group[0].color ?? [0.8, 0.8, 0.8, 1]),
  };
}

/** A plain (not skinned) primitive for a scene object's mesh, positions scaled to metres. */
function plainPrimitive(mesh: NonNullable<GltfObject['mesh']>, buf: BufferBuilder, unitScale: number, material: number): Record<string, unknown> {
  const positions = new Float32Array(mesh.positions.map((p) => p * unitScale));
  const count = mesh.positions.length / 3;
  const attributes: Record<string, number> = { POSITION: buf.add(positions, 'VEC3', ARRAY_BUFFER, true), NORMAL: buf.add(new Float32Array(mesh.normals), 'VEC3', ARRAY_BUFFER) };
  if (mesh.uvs) attributes.TEXCOORD_0 = buf.add(new Float32Array(mesh.uvs), 'VEC2', ARRAY_BUFFER);
  return {
    attributes,
    indices: buf.add(count <= 65535 ? new Uint16Array(mesh.indices) : new Uint32Array(mesh.indices), 'SCALAR', ELEMENT_ARRAY_BUFFER),
    material,
  };
}

/** Throws a sentence naming the first problem in a scene object (its fields come from the app). */
function checkObject(o: GltfObject, i: number, jointCount: number, frameCount: number): void {
  const at = `writeGltf: objects[${i}] ("${o.name}")`;
  if (o.joint !== null && !(Number.isInteger(o.joint) && o.joint >= 0 && o.joint < jointCount)) throw new Error(`${at}: joint ${o.joint} is not a joint id`);
  if (o.world.length !== frameCount || o.visible.length !== frameCount) throw new Error(`${at}: expected ${frameCount} world matrices and visibilities, one per frame`);
  if (!o.world.every((m) => m.length === 16 && m.every(Number.isFinite))) throw new Error(`${at}: world matrices must be 16 finite numbers`);
  if (o.mesh) {
    checkMesh({ name: o.name, joint: 0, positions: o.mesh.positions, normals: o.mesh.normals, indices: o.mesh.indices }, i, jointCount);
    const count = o.mesh.positions.length / 3;
    if (o.mesh.uvs && (o.mesh.uvs.length !== 2 * count || !o.mesh.uvs.every(Number.isFinite))) throw new Error(`${at}: uvs must be two finite numbers per vertex`);
    if (o.mesh.texture && !o.mesh.uvs) throw new Error(`${at}: a texture needs uvs`);
  }
  if (o.colors && (o.colors.length !== frameCount || !o.colors.every((c) => c.length === 4 && c.every(Number.isFinite)))) {
    throw new Error(`${at}: colors must be ${frameCount} finite RGBA quadruples, one per frame`);
  }
}

/** Throws a sentence naming the first problem in an extra mesh (its fields come from the app). */
function checkMesh(m: RigidMesh, i: number, jointCount: number): void {
  const at = `writeGltf: meshes[${i}] ("${m.name}")`;
  if (!(Number.isInteger(m.joint) && m.joint >= 0 && m.joint < jointCount)) throw new Error(`${at}: joint ${m.joint} is not a joint id`);
  if (m.positions.length === 0 || m.positions.length % 3 !== 0 || !m.positions.every(Number.isFinite)) {
    throw new Error(`${at}: positions must be a non-empty list of finite x, y, z triples`);
  }
  const count = m.positions.length / 3;
  if (m.normals && (m.normals.length !== m.positions.length || !m.normals.every(Number.isFinite))) {
    throw new Error(`${at}: normals must match positions, three finite numbers per vertex`);
  }
  if (m.indices.length === 0 || m.indices.length % 3 !== 0 || !m.indices.every((x) => Number.isInteger(x) && x >= 0 && x < count)) {
    throw new Error(`${at}: indices must be triangles of vertex indices below ${count}`);
  }
}
