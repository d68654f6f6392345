/**
 * Per-user state of the costume workspace, never saved in the project: the selected object,
 * whether interpenetrating pieces are tinted, the gizmo's handle kind, whether the perspective
 * views follow the render camera, and the 3D views' skeleton and shadow switches.
 */
export interface CostumeSessionState {
  selected: string | null;
  overlay: boolean;
  gizmo: 'off' | 'translate' | 'rotate' | 'scale';
  /** Perspective views look through the render camera (so playback there shows the shot). */
  follow: boolean;
  /** The skeleton (built or posed) shows in the 3D views. */
  skeleton: boolean;
  /** The scene's lights cast shadows in the 3D views, as in the shot. */
  shadows: boolean;
}

/** A small observable holder for {@link CostumeSessionState}; `set` merges a patch and notifies. */
export class CostumeSession {
  private value: CostumeSessionState = { selected: null, overlay: false, gizmo: 'translate', follow: false, skeleton: true, shadows: false };
  private listeners = new Set<(state: CostumeSessionState, changed: ReadonlySet<keyof CostumeSessionState>) => void>();

  get state(): CostumeSessionState {
    return this.value;
  }

  set(patch: Partial<CostumeSessionState>): void {
    const changed = new Set((Object.keys(patch) as (keyof CostumeSessionState)[]).filter((k) => patch[k] !== this.value[k]));
    if (changed.size === 0) return;
    this.value = { ...this.value, ...patch };
    for (const fn of this.listeners) fn(this.value, changed);
  }

  subscribe(fn: (state: CostumeSessionState, changed: ReadonlySet<keyof CostumeSessionState>) => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }
}
