/// <reference types="node" />
import { readFileSync } from 'node:fs';
import { AnimationMixer, Color, LoopOnce, Mesh, MeshBasicMaterial, MeshStandardMaterial, Vector3, type DirectionalLight, type Object3D } from 'three';
import { describe, expect, it } from 'vitest';
import { expectGltfValid, loadGltfThree } from '../../../test-support/exportReaders.ts';
import { encodePng, pngDataUrl } from '../../../test-support/pngImage.ts';
import { sceneSampler } from '../../animation/sceneSampler.ts';
import { makeKey } from '../../animation/sampleTrack.ts';
import { emptyTracks, type SceneObject } from '../../document/objectSchema.ts';
import { parseDocument } from '../../document/loadDocument.ts';
import type { ProjectDocument } from '../../document/schema.ts';
import { exportScene } from '../exportScene.ts';
import { dataUrlImage, srgbToLinear, type GltfPainter } from './sceneGltfObjects.ts';

const POSTER = encodePng(2, 2, (x, y) => [x * 255, y * 255, 128, 255]);
const PHOTO = encodePng(4, 2, (x) => [40 * x, 200, 90, 255]);
const LABEL = encodePng(8, 4, () => [255, 255, 255, 255]);
const CEL_PNGS = [encodePng(16, 12, () => [255, 0, 0, 255]), encodePng(16, 12, () => [0, 0, 255, 255])];

/** The app's part, standing in: a text label twice as wide as tall, and one picture per drawing. */
const painter: GltfPainter = {
  text: (_text, size) => ({ png: LABEL, width: 2 * size, height: size }),
  cel: (cel) => CEL_PNGS[cel.drawing],
};

const object = (id: string, name: string, shape: SceneObject['shape'], patch: Partial<SceneObject> = {}): SceneObject => ({
  id,
  name,
  parent: null,
  transform: { position: [0, 1, 0], rotation: [0, 0, 0], scale: [1, 1, 1] },
  material: { color: '#ffffff', opacity: 1, texture: null },
  visible: true,
  shape,
  tracks: emptyTracks(),
  ...patch,
});

/**
 * The version 5 fixture (a cel of the clean drawings with colour keys, shown a frame late; an eye
 * hidden from frame 2; an overlay title) plus a textured mesh, a photo in 3D and one as an overlay,
 * a GIF, 3D text, colour keys on the rock and on the sun, and an ambient fill light.
 */
function scene(): ProjectDocument {
  const r = parseDocument(readFileSync(new URL('../../document/fixtures/v5.flipbook3d', import.meta.url), 'utf8'));
  if (!r.ok) throw new Error(r.error.message);
  const doc = r.document;
  const red = [makeKey(0, [0.5, 0.5, 0.5], { interpolation: 'linear' }), makeKey(2, [1, 0, 0], { interpolation: 'linear' })];
  const objects = doc.scene.objects.map((o) => (o.id === 'rock' || o.id === 'sun' ? { ...o, tracks: { ...o.tracks, color: red } } : o));
  objects.push(
    object('poster', 'Poster', { kind: 'mesh', mesh: 'card' }, { material: { color: '#ffffff', opacity: 1, texture: pngDataUrl(POSTER) } }),
    object('photo', 'Photo', { kind: 'image', image: pngDataUrl(PHOTO), width: 0.8, height: 0.4, overlay: false }),
    object('logo', 'Logo', { kind: 'image', image: pngDataUrl(PHOTO), width: 0.2, height: 0.1, overlay: true }),
    object('gif', 'Animated GIF', { kind: 'image', image: 'data:image/gif;base64,R0lGODlhAQABAAAAACw=', width: 1, height: 1, overlay: false }),
    object('sign', 'Sign', { kind: 'text', text: 'Leg day', size: 0.2, overlay: false }),
    object('fill', 'Fill', { kind: 'light', light: 'ambient', intensity: 0.4, castShadow: false }),
  );
  const card = { id: 'card', name: 'card.glb', positions: [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0], normals: [0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1], uvs: [0, 1, 1, 1, 1, 0, 0, 0], indices: [0, 1, 2, 0, 2, 3] };
  return { ...doc, scene: { ...doc.scene, objects, meshes: [...doc.scene.meshes, card] } };
}

function exported(doc: ProjectDocument, withPainter = true) {
  const r = exportScene(doc, { format: 'glb', painter: withPainter ? painter : null });
  if (!r.ok) throw new Error(r.error);
  return r.value;
}

/** The file's nodes by name, and a mixer that plays its animation (pointer channels too) at its own key times. */
async function played(bytes: Uint8Array) {
  const gltf = await loadGltfThree(bytes, { animationPointer: true });
  const byName = new Map<string, Object3D>();
  gltf.scene.traverse((o) => byName.set(o.name, o));
  const mixer = new AnimationMixer(gltf.scene);
  const action = mixer.clipAction(gltf.animations[0]);
  action.setLoop(LoopOnce, 1);
  action.clampWhenFinished = true;
  action.play();
  const times = Array.from(gltf.animations[0].tracks[0].times);
  const at = (t: number) => {
    action.paused = false; // a finished clamped action pauses, and would ignore seeking back
    mixer.setTime(t);
    gltf.scene.updateMatrixWorld(true);
  };
  return { gltf, byName, times, at };
}

/** Length of the world matrix's x column (three's getWorldScale reports 1 for a matrix scaled to 0). */
const worldScale = (o: Object3D) => +new Vector3().setFromMatrixColumn(o.matrixWorld, 0).length().toFixed(6);
const linear = (rgb: number[]) => rgb.map(srgbToLinear);

describe('glTF export of pictures, colour keys and visibility', () => {
  const doc = scene();
  const file = exported(doc);
  const bytes = file.data as Uint8Array;

  it('passes the Khronos validator with no errors, warnings or hints (its only infos: it checks KHR_animation_pointer in part, and the cels\' pictures are not powers of two)', async () => {
    await expectGltfValid(bytes, ['INCOMPLETE_EXTENSION_SUPPORT', 'IMAGE_NPOT_DIMENSIONS']);
    const { gltf } = await played(bytes);
    expect((gltf.parser.json as { extensionsUsed: string[] }).extensionsUsed.sort()).toEqual(['KHR_animation_pointer', 'KHR_lights_punctual', 'KHR_materials_unlit']);
  });

  it('embeds the imported mesh\'s texture, mapped by its uvs, and three.js loads it from the file', async () => {
    const { byName } = await played(bytes);
    const poster = byName.get('Poster') as Mesh;
    const material = poster.material as MeshStandardMaterial;
    expect((material.map!.image as { bytes: Uint8Array }).bytes).toEqual(POSTER);
    expect(Array.from(poster.geometry.getAttribute('uv').array)).toEqual([0, 1, 1, 1, 1, 0, 0, 0]);
  });

  it('writes an image and a text object as unlit two-sided quads of their size, with their pictures', async () => {
    const { byName } = await played(bytes);
    for (const [name, png, w, h] of [['Photo', PHOTO, 0.8, 0.4], ['Sign', LABEL, 0.4, 0.2]] as const) {
      const quad = byName.get(name) as Mesh;
      const material = quad.material as MeshBasicMaterial;
      expect(material).toBeInstanceOf(MeshBasicMaterial); // three.js's reading of KHR_materials_unlit
      expect((material.map!.image as { bytes: Uint8Array }).bytes).toEqual(png);
      expect([material.side, material.transparent]).toEqual([2, true]); // DoubleSide, blended
      quad.geometry.computeBoundingBox();
      const size = quad.geometry.boundingBox!.getSize(new Vector3());
      expect([size.x, size.y, size.z].map((v) => +v.toFixed(6))).toEqual([w, h, 0]);
      // Upright: the quad's top-left corner shows the picture's top-left pixel (glTF's uv origin).
      const p = quad.geometry.getAttribute('position');
      const topLeft = [...Array(p.count).keys()].find((i) => p.getX(i) < 0 && p.getY(i) > 0)!;
      expect([quad.geometry.getAttribute('uv').getX(topLeft), quad.geometry.getAttribute('uv').getY(topLeft)]).toEqual([0, 0]);
      expect(material.map!.flipY).toBe(false);
    }
  });

  it('writes a cel layer as one quad per drawing, each seen exactly while its drawing is on screen, switching on the frame', async () => {
    const { byName, times, at } = await played(bytes);
    const quads = [byName.get('Clean_cel_(drawing_1)')!, byName.get('Clean_cel_(drawing_2)')!];
    const images = quads.map((q) => (((q as Mesh).material as MeshBasicMaterial).map!.image as { bytes: Uint8Array }).bytes);
    expect(images).toEqual(CEL_PNGS);
    // The cel is a frame late (offset 1): drawing 1 on screen frames 0 and 1, drawing 2 on frame 2.
    const seen = times.map((t) => {
      at(t);
      return quads.map(worldScale);
    });
    expect(seen).toEqual([[1, 0], [1, 0], [0, 1]]);
    // Half-way to frame 2 drawing 1 is still there at full size: visibility is a step.
    at((times[1] + times[2]) / 2);
    expect(quads.map(worldScale)).toEqual([1, 0]);
  });

  it('plays colour keys on meshes, cels and lights through KHR_animation_pointer, in linear light, on every frame', async () => {
    const { byName, times, at } = await played(bytes);
    const sampler = sceneSampler(doc);
    const rock = (byName.get('Rock') as Mesh).material as MeshStandardMaterial;
    const cel = (byName.get('Clean_cel_(drawing_1)') as Mesh).material as MeshBasicMaterial;
    const sunColor = (byName.get('Sun') as DirectionalLight).color; // three.js makes the light node the light
    let worst = 0;
    const gap = (c: Color, rgb: number[]) => Math.max(Math.abs(c.r - rgb[0]), Math.abs(c.g - rgb[1]), Math.abs(c.b - rgb[2]));
    times.forEach((t, k) => {
      at(t);
      const s = sampler.sample(k);
      worst = Math.max(worst, gap(rock.color, linear(s.byId.get('rock')!.color)), gap(cel.color, linear(s.byId.get('cel')!.color)), gap(sunColor, linear(s.byId.get('sun')!.color)));
    });
    expect(worst).toBeLessThan(1e-6);
    at(times[2]);
    expect([rock.color.r, rock.color.g, rock.color.b]).toEqual([1, 0, 0]);
  });

  it('hides the blinking eye on its frame with a step, not a shrink', async () => {
    const { byName, times, at } = await played(bytes);
    const eye = byName.get('Eye')!;
    at(times[1]);
    const before = worldScale(eye);
    at((times[1] + times[2]) / 2);
    expect(worldScale(eye)).toBe(before);
    at(times[2]);
    expect(worldScale(eye)).toBe(0);
  });

  it('leaves out, with a sentence each, what glTF cannot hold', () => {
    expect(file.notes).toEqual([
      '"Title" (text) is an overlay on the shot\'s screen, which glTF has no place for; it was left out',
      '"Logo" (image) is an overlay on the shot\'s screen, which glTF has no place for; it was left out',
      '"Animated GIF" (image) was left out: its picture is neither PNG nor JPEG',
      '"Fill" is an ambient light, which glTF cannot hold (KHR_lights_punctual has directional, point and spot lights only); it was left out',
    ]);
  });

  it('without a painter (the command line), leaves text and cels out and says why, and the file is still valid', async () => {
    const bare = exported(doc, false);
    expect(bare.notes).toContain('"Sign" (text) was left out: only the app can draw text');
    expect(bare.notes).toContain('"Clean cel" (cel layer) was left out: only the app can draw its drawings');
    await expectGltfValid(bare.data as Uint8Array, ['INCOMPLETE_EXTENSION_SUPPORT']); // the rest are powers of two
  });

  it('reads PNG and JPEG data URLs and nothing else', () => {
    expect(dataUrlImage(pngDataUrl(PHOTO))).toEqual({ bytes: PHOTO, mimeType: 'image/png' });
    expect(dataUrlImage('data:image/jpeg;base64,/9j/')).toEqual({ bytes: new Uint8Array([0xff, 0xd8, 0xff]), mimeType: 'image/jpeg' });
    expect(dataUrlImage('data:image/gif;base64,R0lGOD')).toBeNull();
    expect(dataUrlImage('data:image/png;base64,***')).toBeNull();
    expect(dataUrlImage('https://example.org/a.png')).toBeNull();
  });
});
