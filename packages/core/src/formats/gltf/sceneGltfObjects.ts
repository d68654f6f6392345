import { sceneSampler, type SampledCel } from '../../animation/sceneSampler.ts';
import { primitiveMesh } from '../../costume/primitiveMesh.ts';
import type { SceneObject } from '../../document/objectSchema.ts';
import type { SceneMotion } from '../../document/sceneMotion.ts';
import type { ProjectDocument } from '../../document/schema.ts';
import type { Vec3 } from '../../math/vec3.ts';
import { base64Decode } from './glbContainer.ts';
import type { GltfImage, GltfObject } from './writeGltf.ts';

/** sRGB component (0..1) to linear light, the exact piecewise curve (glTF colours are linear). */
export function srgbToLinear(c: number): number {
  return c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4;
}

/**
 * Pictures only a canvas can make, drawn by the caller (the app; core has no canvas or fonts) as
 * PNG bytes. Without a painter, text and cel layers are left out with a note.
 */
export interface GltfPainter {
  /** A text object's label (white, transparent around it) and its quad's size in the object's own units, centred on its origin. */
  text(text: string, size: number): { png: Uint8Array; width: number; height: number };
  /** A cel layer's drawing: the whole sheet, its strokes in their own colours on a transparent ground. */
  cel(cel: SampledCel): Uint8Array;
}

/** The scene's objects baked for the glTF writer, and what could not be written. */
export interface SceneGltfObjects {
  objects: GltfObject[];
  /** Sentences about what was left out (ambient lights, overlays, pictures nobody drew). */
  notes: string[];
}

type Rgba = [number, number, number, number];

/** A `data:image/png` or `data:image/jpeg` base64 URL's image, or null for any other. */
export function dataUrlImage(url: string): GltfImage | null {
  const m = /^data:(image\/(?:png|jpeg));base64,(.*)$/s.exec(url);
  const bytes = m ? base64Decode(m[2]) : null;
  return m && bytes ? { bytes, mimeType: m[1] as GltfImage['mimeType'] } : null;
}

/** A `width` x `height` quad centred on the origin in the XY plane, facing +Z, mapped to a whole picture. */
function pictureQuad(width: number, height: number, texture: GltfImage, color: Rgba): NonNullable<GltfObject['mesh']> {
  const [x, y] = [width / 2, height / 2];
  return {
    positions: [-x, -y, 0, x, -y, 0, x, y, 0, -x, y, 0],
    normals: [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1],
    uvs: [0, 1, 1, 1, 1, 0, 0, 0],
    indices: [0, 1, 2, 0, 2, 3],
    color,
    texture,
    unlit: true,
    blend: true,
    doubleSided: true,
  };
}

/**
 * Every scene object sampled on each frame of `motion` (output frame k is at screen frame
 * k · sceneFps / fps), for {@link writeGlb}'s `objects`: solids and imported meshes as meshes
 * (with the imported base-colour texture where the mesh has uvs), flat polygons as two-sided
 * fans, images, text and cel layers as unlit two-sided textured quads (a cel as one quad per
 * drawing it shows, each seen only while its drawing is), cameras and directional/point lights as
 * themselves. Keyed colours are written per frame (KHR_animation_pointer). Every node carries its
 * full world motion, so groups need no node of their own and are left out. An object riding a
 * segment (directly or through its groups) hangs under the segment's tip joint. What glTF cannot
 * carry is left out and noted: ambient lights (KHR_lights_punctual has none), overlays (glTF has no
 * screen space), images that are neither PNG nor JPEG, and text and cels when there is no painter.
 */
export function sceneGltfObjects(doc: ProjectDocument, motion: SceneMotion, painter: GltfPainter | null = null): SceneGltfObjects {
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
  // One decoded image per data URL, so a picture shared by several objects is embedded once.
  const decoded = new Map<string, GltfImage | null>();
  const image = (url: string) => {
    if (!decoded.has(url)) decoded.set(url, dataUrlImage(url));
    return decoded.get(url)!;
  };
  const notes: string[] = [];
  const aspect = doc.scene.camera.width / doc.scene.camera.height;
  const objects = samples[0].objects.flatMap(({ object: o }): GltfObject[] => {
    const shape = o.shape;
    const label = `"${o.name || o.id}"`;
    const rgbaAt = (k: number): Rgba => {
      const c = samples[k].byId.get(o.id)!.color.map(srgbToLinear);
      return [c[0], c[1], c[2], o.material.opacity];
    };
    const rgba = rgbaAt(0);
    const colors = samples.map((_, k) => rgbaAt(k));
    const keyed = colors.some((c) => c.some((v, i) => v !== rgba[i]));
    const node = (name: string, mesh: GltfObject['mesh'], shown: (k: number) => boolean = () => true): GltfObject => ({
      name,
      joint: rideJoint(o),
      world: samples.map((s) => s.byId.get(o.id)!.world),
      visible: samples.map((s, k) => s.byId.get(o.id)!.visible && shown(k)),
      mesh,
      camera: null,
      light: null,
      ...(keyed ? { colors } : {}),
    });
    if ('overlay' in shape && shape.overlay) {
      notes.push(`${label} (${shape.kind}) is an overlay on the shot's screen, which glTF has no place for; it was left out`);
      return [];
    }
    switch (shape.kind) {
      case 'mesh': {
        const m = meshes.get(shape.mesh);
        if (!m) return [];
        const mesh: NonNullable<GltfObject['mesh']> = { positions: m.positions, normals: m.normals, indices: m.indices, color: rgba };
        const texture = o.material.texture ? image(o.material.texture) : null;
        if (o.material.texture && !(texture && m.uvs)) notes.push(`${label}'s texture was left out (${texture ? 'the mesh has no uvs' : 'it is neither PNG nor JPEG'})`);
        else if (texture && m.uvs) Object.assign(mesh, { uvs: m.uvs, texture });
        return [node(o.name || o.id, mesh)];
      }
      case 'polygon': {
        const positions = shape.points.flatMap(([x, y]) => [x, y, 0]);
        const indices = shape.points.slice(2).flatMap((_, i) => [0, i + 1, i + 2]);
        return [node(o.name || o.id, { positions, normals: shape.points.flatMap(() => [0, 0, 1]), indices, color: rgba, doubleSided: true })];
      }
      case 'image': {
        const texture = image(shape.image);
        if (!texture) {
          notes.push(`${label} (image) was left out: its picture is neither PNG nor JPEG`);
          return [];
        }
        return [node(o.name || o.id, pictureQuad(shape.width, shape.height, texture, rgba))];
      }
      case 'text': {
        if (!painter) {
          notes.push(`${label} (text) was left out: only the app can draw text`);
          return [];
        }
        const drawn = painter.text(shape.text, shape.size);
        return [node(o.name || o.id, pictureQuad(drawn.width, drawn.height, { bytes: drawn.png, mimeType: 'image/png' }, rgba))];
      }
      case 'cel': {
        if (!painter) {
          notes.push(`${label} (cel layer) was left out: only the app can draw its drawings`);
          return [];
        }
        // One quad per drawing shown during the motion (blank ones need none), each seen while its drawing is.
        const cels = samples.map((s) => s.byId.get(o.id)!.cel!);
        const shown = [...new Set(cels.map((c) => c.drawing))].filter((d) => doc.frames[d].layers[shape.layer].strokes.length > 0);
        return shown.map((d) => {
          const cel = cels.find((c) => c.drawing === d)!;
          const quad = pictureQuad(cel.size.width, cel.size.height, { bytes: painter.cel(cel), mimeType: 'image/png' }, rgba);
          return node(`${o.name || o.id} (drawing ${d + 1})`, quad, (k) => cels[k].drawing === d);
        });
      }
      case 'camera': {
        const camera: GltfObject['camera'] = shape.projection === 'perspective'
          ? { type: 'perspective', yfov: (shape.fovY * Math.PI) / 180, aspect, znear: shape.near, zfar: shape.far }
          : { type: 'orthographic', ymag: shape.viewHeight / 2, aspect, znear: shape.near, zfar: shape.far };
        return [{ ...node(o.name || o.id, null), camera, colors: undefined }];
      }
      case 'light': {
        if (shape.light === 'ambient') {
          notes.push(`${label} is an ambient light, which glTF cannot hold (KHR_lights_punctual has directional, point and spot lights only); it was left out`);
          return [];
        }
        const light: GltfObject['light'] = { type: shape.light, color: [rgba[0], rgba[1], rgba[2]], intensity: shape.intensity };
        return [{ ...node(o.name || o.id, null), light }];
      }
      case 'group':
        return [];
      default:
        return [node(o.name || o.id, { ...primitiveMesh(shape), color: rgba })];
    }
  });
  return { objects, notes };
}
