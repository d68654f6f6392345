import { CHANNEL_NAMES, CHANNELS, type SceneMesh, type SceneObject } from './objectSchema.ts';

/** Most vertices an imported mesh may have (keeps a project file and the GPU sane). */
export const MAX_MESH_VERTICES = 200_000;

/** One problem in the objects section; the path is relative to the scene. */
export interface ObjectProblem {
  path: (string | number)[];
  message: string;
}

/** What {@link objectProblems} checks objects against. */
export interface ObjectContext {
  objects: readonly SceneObject[];
  meshes: readonly SceneMesh[];
  renderCamera: string | null;
  segmentIds: ReadonlySet<string>;
}

/**
 * Checks what the objects' schema alone cannot: unique object and mesh ids; parents that exist
 * and form no loop; mesh references; the render camera naming a camera; keys in strictly
 * increasing time with the channel's count of numbers (visibility 0 or 1, colours 0 to 1); and
 * meshes whose lists fit together. Paths start at `objects`, `meshes` or `renderCamera`.
 */
export function objectProblems(ctx: ObjectContext): ObjectProblem[] {
  const problems: ObjectProblem[] = [];
  const add = (path: (string | number)[], message: string) => problems.push({ path, message });
  const byId = new Map<string, number>();
  ctx.objects.forEach((o, i) => {
    const first = byId.get(o.id);
    if (first !== undefined) add(['objects', i, 'id'], `duplicate object id "${o.id}" (also object ${first})`);
    else byId.set(o.id, i);
  });
  const meshIds = new Map<string, number>();
  ctx.meshes.forEach((m, i) => {
    const first = meshIds.get(m.id);
    if (first !== undefined) add(['meshes', i, 'id'], `duplicate mesh id "${m.id}" (also mesh ${first})`);
    else meshIds.set(m.id, i);
    const count = m.positions.length / 3;
    if (m.positions.length === 0 || !Number.isInteger(count)) add(['meshes', i, 'positions'], 'expected a non-empty list of x, y, z triples');
    else if (count > MAX_MESH_VERTICES) add(['meshes', i, 'positions'], `a mesh may have at most ${MAX_MESH_VERTICES} vertices, this one has ${count}`);
    if (m.normals.length !== m.positions.length) add(['meshes', i, 'normals'], 'expected one normal per vertex');
    if (m.uvs && m.uvs.length !== (m.positions.length / 3) * 2) add(['meshes', i, 'uvs'], 'expected one u, v pair per vertex');
    if (m.indices.length === 0 || m.indices.length % 3 !== 0) add(['meshes', i, 'indices'], 'expected a non-empty list of triangles');
    const bad = m.indices.findIndex((x) => x >= count);
    if (bad >= 0) add(['meshes', i, 'indices', bad], `vertex index ${m.indices[bad]} is past the last vertex (${count - 1})`);
  });

  ctx.objects.forEach((o, i) => {
    const at = (...rest: (string | number)[]) => ['objects', i, ...rest];
    if (o.parent?.kind === 'object') {
      if (!byId.has(o.parent.id)) add(at('parent', 'id'), `unknown object id "${o.parent.id}"`);
      else if (o.parent.id === o.id) add(at('parent', 'id'), 'an object cannot be its own parent');
    }
    if (o.parent?.kind === 'segment' && !ctx.segmentIds.has(o.parent.id)) add(at('parent', 'id'), `unknown segment id "${o.parent.id}"`);
    if (o.shape.kind === 'mesh' && !meshIds.has(o.shape.mesh)) add(at('shape', 'mesh'), `unknown mesh id "${o.shape.mesh}"`);
    for (const channel of CHANNEL_NAMES) {
      const keys = o.tracks[channel];
      keys.forEach((k, j) => {
        const kat = (...rest: (string | number)[]) => at('tracks', channel, j, ...rest);
        if (j > 0 && !(k.time > keys[j - 1].time)) add(kat('time'), `keys must be in increasing time (key ${j - 1} is at ${keys[j - 1].time})`);
        if (k.value.length !== CHANNELS[channel]) add(kat('value'), `a ${channel} key holds ${CHANNELS[channel]} number${CHANNELS[channel] > 1 ? 's' : ''}, got ${k.value.length}`);
        if (channel === 'visible' && k.value[0] !== 0 && k.value[0] !== 1) add(kat('value', 0), 'expected 1 (shown) or 0 (hidden)');
        if (channel === 'color') k.value.forEach((c, m) => (c < 0 || c > 1) && add(kat('value', m), 'expected a colour component from 0 to 1'));
      });
    }
  });

  // Parent loops: walk up from each object; a walk longer than the object count is a loop.
  ctx.objects.forEach((o, i) => {
    let cur: SceneObject | undefined = o;
    for (let steps = 0; cur?.parent?.kind === 'object'; steps++) {
      if (steps >= ctx.objects.length) {
        add(['objects', i, 'parent', 'id'], `parents form a loop through object "${o.id}"`);
        return;
      }
      const next = byId.get(cur.parent.id);
      cur = next === undefined ? undefined : ctx.objects[next];
    }
  });

  if (ctx.renderCamera !== null) {
    const i = byId.get(ctx.renderCamera);
    if (i === undefined) add(['renderCamera'], `unknown object id "${ctx.renderCamera}"`);
    else if (ctx.objects[i].shape.kind !== 'camera') add(['renderCamera'], `object "${ctx.renderCamera}" is not a camera`);
  }
  return problems;
}
