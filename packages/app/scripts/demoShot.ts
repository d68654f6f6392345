/**
 * The demo's costume and shot, added by make-demo: the thesis' Extended Figure 1 costume — a
 * cylinder spanning every segment and a sphere on every joint, a bigger sphere for the head —
 * hooked onto the skeleton, a key light with shadows and a fill, and a render camera that
 * swings round the jump on three smooth keys.
 */
import {
  addObject,
  cross,
  eulerXYZFromQuat,
  makeKey,
  makeObject,
  normalize,
  quatFromBasis,
  screenLength,
  snapToPoint,
  snapToSegment,
  sub,
  type ObjectEditResult,
  type ProjectDocument,
  type SceneObject,
  type Vec3,
} from '@flipbook3d/core';

function must(r: ObjectEditResult): ProjectDocument {
  if (!r.ok) throw new Error(`demoShot: ${r.message}`);
  return r.document;
}

/** Limb radius (metres) by the segment's lower point name. */
function radiusFor(name: string): number {
  if (/Knee|Ankle|Hip$/.test(name)) return 0.055;
  if (/Toe/.test(name)) return 0.035;
  if (/Elbow|Wrist/.test(name)) return 0.04;
  if (/Shoulder/.test(name)) return 0.045;
  if (/neck|head/.test(name)) return 0.045;
  return 0.09;
}

/** Euler XYZ degrees of a camera at `from` looking at `to` (looking down its −Z, +Y up). */
function aim(from: Vec3, to: Vec3): Vec3 {
  const z = normalize(sub(from, to));
  const x = normalize(cross([0, 1, 0], z));
  const y = cross(z, x);
  return eulerXYZFromQuat(quatFromBasis(x, y, z)).map((v) => Math.round(v * 100) / 100) as Vec3;
}

/** The demo document with its costume, lights and moving render camera. */
export function addDemoShot(doc: ProjectDocument): ProjectDocument {
  const name = new Map(doc.scene.skeleton.points.map((p) => [p.id, p.name]));
  let d = doc;
  let n = 0;
  const add = (o: SceneObject) => (d = must(addObject(d, o)));
  for (const s of doc.scene.skeleton.segments) {
    const id = `costume${n++}`;
    const lower = name.get(s.b)!;
    add({ ...makeObject(id, `${name.get(s.a)}–${lower}`, { kind: 'cylinder', radius: 0.05, length: 0.1 }), material: { color: /spine|chest|neck|head|hips/.test(lower) ? '#3d6fb6' : '#e3a878', opacity: 1, texture: null } });
    d = must(snapToSegment(d, id, s.id, radiusFor(lower)));
  }
  for (const p of doc.scene.skeleton.points) {
    const id = `costume${n++}`;
    const head = p.name === 'head';
    add({ ...makeObject(id, p.name, { kind: 'sphere', radius: head ? 0.11 : radiusFor(p.name) * 1.15 }), material: { color: head ? '#e3a878' : '#2c4f86', opacity: 1, texture: null } });
    d = must(snapToPoint(d, id, p.id));
  }
  const end = screenLength(doc) - 1;
  const target: Vec3 = [0, 1, 0];
  const stops: [number, Vec3][] = [[0, [-4.6, 1.4, 1.8]], [Math.round(end / 2), [-4.2, 1.2, 0]], [end, [-3.6, 1.6, -2.2]]];
  const camera = makeObject('shotCamera', 'Shot camera', { kind: 'camera', projection: 'perspective', fovY: 32, viewHeight: 3, near: 0.05, far: 100 });
  camera.transform = { position: stops[0][1], rotation: aim(stops[0][1], target), scale: [1, 1, 1] };
  camera.tracks.position = stops.map(([t, p], i) => makeKey(t, p, { interpolation: 'smooth', easeIn: i === stops.length - 1 ? 1 : 0, easeOut: i === 0 ? 1 : 0 }));
  camera.tracks.rotation = stops.map(([t, p], i) => makeKey(t, aim(p, target), { interpolation: 'smooth', easeIn: i === stops.length - 1 ? 1 : 0, easeOut: i === 0 ? 1 : 0 }));
  add(camera);
  add({ ...makeObject('keyLight', 'Key light', { kind: 'light', light: 'directional', intensity: 2.4, castShadow: true }), transform: { position: [-3, 5, 2], rotation: aim([-3, 5, 2], [0, 0.8, 0]), scale: [1, 1, 1] }, material: { color: '#fff3e2', opacity: 1, texture: null } });
  add({ ...makeObject('fillLight', 'Fill light', { kind: 'light', light: 'ambient', intensity: 0.7, castShadow: false }), material: { color: '#dfe8ff', opacity: 1, texture: null } });
  return { ...d, scene: { ...d.scene, renderCamera: 'shotCamera' } };
}
