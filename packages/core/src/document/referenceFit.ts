import type { DocumentCamera, ProjectDocument, Reference } from './schema.ts';

/** A picture's size in pixels. */
export interface PixelSize {
  width: number;
  height: number;
}

/** Where footage is drawn on the sheet, in sheet pixels: its top-left corner and size. */
export interface SheetRect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/**
 * Where reference footage of `footage` pixels lies on a `sheet`-sized sheet: with `contain`
 * whole, as large as fits, centred (bars where the shapes differ); with `stretch` over the whole
 * sheet, whatever its shape.
 */
export function footageRect(footage: PixelSize, sheet: PixelSize, fit: Reference['fit']): SheetRect {
  if (fit === 'stretch') return { x: 0, y: 0, width: sheet.width, height: sheet.height };
  const k = Math.min(sheet.width / footage.width, sheet.height / footage.height);
  const width = footage.width * k;
  const height = footage.height * k;
  return { x: (sheet.width - width) / 2, y: (sheet.height - height) / 2, width, height };
}

/**
 * How many times wider than tall footage of this size shows on the sheet than it is: 1 for the
 * same shape, 3.16 for 450×800 on 1920×1080.
 */
export function aspectRatioOf(footage: PixelSize, sheet: PixelSize): number {
  return sheet.width / sheet.height / (footage.width / footage.height);
}

/** The outcome of {@link sizeSheetToFootage}. */
export type SheetToFootageResult =
  | { ok: true; document: ProjectDocument; /** Strokes now wholly off the sheet (they were drawn on the bars). */ offSheet: number }
  | { ok: false; message: string };

/**
 * Makes the sheet (the drawing camera's image) the footage's shape and size: the sheet becomes
 * the part the footage covered when shown whole ({@link footageRect} with `contain`), at the
 * footage's own pixels, and the reference fits it exactly. The camera's view narrows to that part
 * (the lens, or the orthographic height, by the part's share of the old image height) about the
 * same centre, so every 3D point lands on the footage where it did and posed drawings stay on
 * their poses; strokes (and their widths) and pose targets move and scale with it. A perspective
 * pixel is W/2 + f·x/z with f = H / 2 / tan(fovY / 2): narrowing tan(fovY / 2) by the part's
 * height share h/H and scaling the image by s = footage/h makes it s · (old pixel − corner).
 */
export function sizeSheetToFootage(doc: ProjectDocument, footage: PixelSize): SheetToFootageResult {
  const { width, height } = footage;
  if (!(Number.isInteger(width) && Number.isInteger(height) && width > 0 && height > 0 && width <= 100_000 && height <= 100_000)) {
    return { ok: false, message: `The footage's size must be whole pixels from 1 to 100000 on a side, got ${width}×${height}.` };
  }
  const old = doc.scene.camera;
  const rect = footageRect(footage, old, 'contain');
  const s = width / rect.width;
  const share = rect.height / old.height;
  const base = { ...old, width, height };
  const camera: DocumentCamera =
    old.projection === 'perspective'
      ? { ...base, projection: 'perspective', fovY: (2 * Math.atan(Math.tan((old.fovY * Math.PI) / 360) * share) * 180) / Math.PI }
      : { ...base, projection: 'orthographic', viewHeight: old.viewHeight * share };
  const x = (v: number) => round((v - rect.x) * s);
  const y = (v: number) => round((v - rect.y) * s);
  let offSheet = 0;
  const frames = doc.frames.map((f) => {
    const layer = (strokes: typeof f.layers.rough.strokes) =>
      strokes.map((st) => {
        const points = st.points.map(([px, py, p, t]): [number, number, number, number] => [x(px), y(py), p, t]);
        if (points.every(([px, py]) => px < 0 || px > width || py < 0 || py > height)) offSheet++;
        return { ...st, size: Math.max(0.01, round(st.size * s)), points };
      });
    return { ...f, layers: { rough: { strokes: layer(f.layers.rough.strokes) }, clean: { strokes: layer(f.layers.clean.strokes) } } };
  });
  const poses = Object.fromEntries(
    Object.entries(doc.scene.poses).map(([id, pose]) => [
      id,
      { ...pose, targets: Object.fromEntries(Object.entries(pose.targets).map(([p, [px, py]]) => [p, [(px - rect.x) * s, (py - rect.y) * s] as [number, number]])) },
    ]),
  );
  const reference = doc.reference && { ...doc.reference, fit: 'contain' as const };
  return { ok: true, document: { ...doc, frames, reference, scene: { ...doc.scene, camera, poses } }, offSheet };
}

/** Stroke coordinates are kept to a hundredth of a pixel, as the pen records them. */
const round = (v: number) => Math.round(v * 100) / 100;
