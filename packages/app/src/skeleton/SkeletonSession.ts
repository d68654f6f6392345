/** What the pointer does in a 3D viewport (the thesis' modes, plus orbiting and the grid gizmo). */
export type SkeletonMode = 'view' | 'draw' | 'move' | 'edit' | 'grid';

/** How the 3D viewports are arranged beside (or instead of) the light table. */
export type Layout = 'sheet' | 'sheet+3d' | '2' | '4';

/** Which camera a viewport looks through. */
export type ViewKind = 'drawing' | 'perspective' | 'front' | 'side' | 'top';

/** The drawing camera's projection as chosen for "use this view as the drawing camera". */
export interface CameraChoice {
  projection: 'perspective' | 'orthographic';
  /** Lens focal length in millimetres on a 36 x 24 mm frame (perspective only). */
  lensMm: number;
}

/**
 * Per-user state of the skeleton workspace, never saved in the project (as the light table's
 * session): mode, selection, layout, the grid gizmo's handle kind, the camera choice.
 */
export interface SkeletonSessionState {
  mode: SkeletonMode;
  gizmo: 'translate' | 'rotate';
  layout: Layout;
  /** Selected point and segment ids. */
  points: ReadonlySet<string>;
  segments: ReadonlySet<string>;
  camera: CameraChoice;
}

export function defaultSkeletonSession(): SkeletonSessionState {
  return {
    mode: 'draw',
    gizmo: 'translate',
    layout: 'sheet',
    points: new Set(),
    segments: new Set(),
    camera: { projection: 'perspective', lensMm: 50 },
  };
}

/** A small observable holder for {@link SkeletonSessionState}; `set` merges a patch and notifies. */
export class SkeletonSession {
  private value = defaultSkeletonSession();
  private listeners = new Set<(state: SkeletonSessionState, changed: ReadonlySet<keyof SkeletonSessionState>) => void>();

  get state(): SkeletonSessionState {
    return this.value;
  }

  set(patch: Partial<SkeletonSessionState>): void {
    const changed = new Set<keyof SkeletonSessionState>();
    for (const key of Object.keys(patch) as (keyof SkeletonSessionState)[]) {
      if (patch[key] !== this.value[key]) changed.add(key);
    }
    if (changed.size === 0) return;
    this.value = { ...this.value, ...patch };
    for (const fn of this.listeners) fn(this.value, changed);
  }

  subscribe(fn: (state: SkeletonSessionState, changed: ReadonlySet<keyof SkeletonSessionState>) => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }
}

/** Vertical field of view (degrees) of a lens on a 36 x 24 mm frame: 2 atan(12 / f). */
export function lensFovY(lensMm: number): number {
  return (2 * Math.atan(12 / lensMm) * 180) / Math.PI;
}
