import { celOnDrawingPlane, makeObject, type Camera, type SceneObject, type Shape } from '@flipbook3d/core';

/** What the Add menu offers. */
export const NEW_OBJECT_KINDS = [
  { kind: 'sphere', label: 'Sphere' },
  { kind: 'cylinder', label: 'Cylinder' },
  { kind: 'capsule', label: 'Capsule' },
  { kind: 'box', label: 'Box' },
  { kind: 'cone', label: 'Cone' },
  { kind: 'group', label: 'Group' },
  { kind: 'camera', label: 'Camera' },
  { kind: 'directional', label: 'Directional light' },
  { kind: 'point', label: 'Point light' },
  { kind: 'ambient', label: 'Ambient light' },
  { kind: 'text', label: 'Text' },
  { kind: 'polygon', label: 'Flat polygon' },
  { kind: 'cel', label: 'Cel layer (in 3D)' },
  { kind: 'cel-overlay', label: 'Cel layer (overlay)' },
] as const;
export type NewObjectKind = (typeof NEW_OBJECT_KINDS)[number]['kind'];

const SHAPES: Record<NewObjectKind, Shape> = {
  sphere: { kind: 'sphere', radius: 0.1 },
  cylinder: { kind: 'cylinder', radius: 0.05, length: 0.3 },
  capsule: { kind: 'capsule', radius: 0.05, length: 0.3 },
  box: { kind: 'box', size: [0.2, 0.2, 0.2] },
  cone: { kind: 'cone', radius: 0.1, length: 0.2 },
  group: { kind: 'group' },
  camera: { kind: 'camera', projection: 'perspective', fovY: 35, viewHeight: 3, near: 0.05, far: 200 },
  directional: { kind: 'light', light: 'directional', intensity: 2, castShadow: true },
  point: { kind: 'light', light: 'point', intensity: 3, castShadow: false },
  ambient: { kind: 'light', light: 'ambient', intensity: 0.4, castShadow: false },
  text: { kind: 'text', text: 'Title', size: 0.15, overlay: false },
  polygon: { kind: 'polygon', points: [[-0.2, -0.2], [0.2, -0.2], [0, 0.25]], overlay: false },
  cel: { kind: 'cel', layer: 'clean', width: 1, offset: 0, overlay: false },
  'cel-overlay': { kind: 'cel', layer: 'clean', width: 1, offset: 0, overlay: true },
};

/**
 * A new object of the chosen kind with sensible sizes in metres, placed where it is useful:
 * solids at figure height in front of the origin, a camera 5 m back looking at the figure, a
 * directional light high and to the side, aimed down at it. A cel layer of the clean drawings
 * goes where the `drawing` camera sees the sheet (so it starts out covering the drawing exactly),
 * or as an overlay fills the shot's height; its strokes keep their colours (a white material).
 */
export function newObject(kind: NewObjectKind, id: string, count: number, drawing: Camera): SceneObject {
  const label = NEW_OBJECT_KINDS.find((k) => k.kind === kind)!.label;
  const o = makeObject(id, `${label} ${count}`, structuredClone(SHAPES[kind]));
  if (o.shape.kind === 'cel') {
    o.material.color = '#ffffff';
    if (o.shape.overlay) o.shape.width = drawing.width / drawing.height;
    else {
      const place = celOnDrawingPlane(drawing);
      o.shape.width = place.width;
      o.transform.position = place.position;
      o.transform.rotation = place.rotation;
    }
  } else if (kind === 'camera') o.transform.position = [0, 1, 5];
  else if (kind === 'directional' || kind === 'point') {
    o.transform = { position: [2, 4, 3], rotation: [-50, 33, 0], scale: [1, 1, 1] };
    o.material.color = '#ffffff';
  } else if (kind === 'ambient') o.material.color = '#ffffff';
  else o.transform.position = [0, 1, 0];
  return o;
}
