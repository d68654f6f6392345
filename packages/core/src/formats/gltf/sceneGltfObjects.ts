import { sceneSampler } from '../../animation/sceneSampler.ts';
import { primitiveMesh, isPrimitiveShape } from '../../costume/primitiveMesh.ts';
import type { SceneObject } from '../../document/objectSchema.ts';
import type { SceneMotion } from '../../document/sceneMotion.ts';
import type { ProjectDocument } from '../../document/schema.ts';
import type { Vec3 } from '../../math/vec3.ts';
import type { GltfObject } from './writeGltf.ts';

/** sRGB component (0..1) to linear light, the exact piecewise curve (glTF colours are linear). */
export function srgbToLinear(c: number): number {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}

/** The scene's objects baked for the glTF writer, and what could not be written. */
export interface SceneGltfObjects {
  objects: GltfObject[];
  /** Sentences about what was left out (ambient lights, images, text) or simplified (colour keys). */
  notes: string[];
}

/**
 * Every scene object sampled on each frame of `motion` (output frame k is at screen frame
 * k · sceneFps / fps), for {@link writeGlb}'s `objects`: solids and imported meshes as meshes,
 * flat polygons as one-sided fans, cameras and directional/point lights as themselves. Every node
 * carries its full world motion, so groups need no node of their own and are left out. An
 * object riding a segment (directly or through its groups) hangs under the segment's tip joint.
 * What glTF cannot carry is left out and noted: ambient lights (KHR_lights_punctual has none),
 * images and text (no texture or font export yet); colour keys are noted too (the colour on the
 * first frame is written).
 */
export function sceneGltfObjects(doc: ProjectDocument, motion: SceneMotion): SceneGltfObjects {
  const sampler = sceneSampler(doc);
  const times = motion.frames.length ? motion.frames.map((_, k) => (k * doc.scene.fps) / motion.fps) : [0];
  const samples = times.map((t) => sampler.sample(t));
  const byId = new Map(doc.scene.objects.map((o) => [o.id, o]));
  const meshes = new Map(doc.scene.meshes.map((m) => [m.id, m]));
  const jointOfSegment = (segmentId: string): number | null => {
    const s = sampler.skeleton.segmentOf.get(segmentId);
    return s === undefined || !sampler.motion ? null : sampler.motion.tip[s];
  };
  const rideJoint = (o: SceneObject): number | null => {
    for (let cur: SceneObject | undefined = o, n = 0; cur && n <= byId.size; n++) {
      if (cur.parent?.kind === 'segment') return jointOfSegment(cur.parent.id);
      cur = cur.parent?.kind === 'object' ? byId.get(cur.parent.id) : undefined;
    }
    return null;
  };
  const notes: string[] = [];
  const aspect = doc.scene.camera.width / doc.scene.camera.height;
  const objects = samples[0].objects.flatMap(({ object: o, color }): GltfObject[] => {
    const linear = color.map(srgbToLinear) as Vec3;
    const rgba: [number, number, number, number] = [linear[0], linear[1], linear[2], o.material.opacity];
    const shape = o.shape;
    let mesh: GltfObject['mesh'] = null;
    if (isPrimitiveShape(shape)) mesh = { ...primitiveMesh(shape), color: rgba };
    else if (shape.kind === 'mesh') {
      const m = meshes.get(shape.mesh);
      if (m) mesh = { positions: m.positions, normals: m.normals, indices: m.indices, color: rgba };
    } else if (shape.kind === 'polygon') {
      const positions = shape.points.flatMap(([x, y]) => [x, y, 0]);
      const indices = shape.points.slice(2).flatMap((_, i) => [0, i + 1, i + 2]);
      mesh = { positions, normals: shape.points.flatMap(() => [0, 0, 1]), indices, color: rgba };
    } else if (shape.kind === 'image' || shape.kind === 'text') notes.push(`"${o.name}" (${shape.kind}) was left out`);
    let camera: GltfObject['camera'] = null;
    let light: GltfObject['light'] = null;
    if (shape.kind === 'camera') {
      camera = shape.projection === 'perspective'
        ? { type: 'perspective', yfov: (shape.fovY * Math.PI) / 180, aspect, znear: shape.near, zfar: shape.far }
        : { type: 'orthographic', ymag: shape.viewHeight / 2, aspect, znear: shape.near, zfar: shape.far };
    }
    if (shape.kind === 'light') {
      if (shape.light === 'ambient') notes.push(`"${o.name}" is an ambient light, which glTF cannot hold; it was left out`);
      else light = { type: shape.light, color: linear, intensity: shape.intensity };
    }
    if (!mesh && !camera && !light) return [];
    if (o.tracks.color.length > 1) notes.push(`"${o.name}" has colour keys; glTF gets its colour on the first frame`);
    return [{
      name: o.name || o.id,
      joint: rideJoint(o),
      world: samples.map((s) => s.byId.get(o.id)!.world),
      visible: samples.map((s) => s.byId.get(o.id)!.visible),
      mesh,
      camera,
      light,
    }];
  });
  return { objects, notes };
}
