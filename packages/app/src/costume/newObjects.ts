import { makeObject, type SceneObject, type Shape } from '@flipbook3d/core';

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
};

/**
 * A new object of the chosen kind with sensible sizes in metres, placed where it is useful:
 * solids at figure height in front of the origin, a camera 5 m back looking at the figure, a
 * directional light high and to the side, aimed down at it.
 */
export function newObject(kind: NewObjectKind, id: string, count: number): SceneObject {
  const label = NEW_OBJECT_KINDS.find((k) => k.kind === kind)!.label;
  const o = makeObject(id, `${label} ${count}`, structuredClone(SHAPES[kind]));
  if (kind === 'camera') o.transform.position = [0, 1, 5];
  else if (kind === 'directional' || kind === 'point') {
    o.transform = { position: [2, 4, 3], rotation: [-50, 33, 0], scale: [1, 1, 1] };
    o.material.color = '#ffffff';
  } else if (kind === 'ambient') o.material.color = '#ffffff';
  else o.transform.position = [0, 1, 0];
  return o;
}
