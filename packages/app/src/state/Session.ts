import type { CelLayerId } from '@flipbook3d/core';

/** Drawing tools. */
export type Tool = 'pen' | 'eraser' | 'select';

/** Onion-skin settings: how many neighbours on each side, how faint, in which colours. */
export interface OnionSettings {
  enabled: boolean;
  before: number;
  after: number;
  /** Opacity of the nearest neighbour; each further one fades by the same factor again. */
  opacity: number;
  beforeColor: string;
  afterColor: string;
}

/** The sheet's placement on screen: screen = sheet * zoom + pan (CSS pixels). */
export interface ViewTransform {
  zoom: number;
  panX: number;
  panY: number;
}

/**
 * Per-user, per-tab state that is never saved in the project: where you are, what tool is in
 * hand, how you are looking. Kept apart from the document so opening or sharing a file never
 * changes someone's tool or view, and so undo never jumps the view around.
 */
export interface SessionState {
  /** Index of the drawing being shown and edited. */
  frame: number;
  tool: Tool;
  layer: CelLayerId;
  color: string;
  size: number;
  eraserSize: number;
  onion: OnionSettings;
  view: ViewTransform;
  /** Ids of the selected strokes in the current frame. */
  selection: ReadonlySet<string>;
  playing: boolean;
  loop: boolean;
  /** Show the 3D scene (construction grid) behind the drawings in the drawing camera's view. */
  showScene: boolean;
  helpOpen: boolean;
}

export function defaultSession(): SessionState {
  return {
    frame: 0,
    tool: 'pen',
    layer: 'rough',
    color: '#1d1d24',
    size: 6,
    eraserSize: 24,
    onion: { enabled: true, before: 2, after: 1, opacity: 0.35, beforeColor: '#e0483e', afterColor: '#2e86de' },
    view: { zoom: 0.5, panX: 0, panY: 0 },
    selection: new Set(),
    playing: false,
    loop: true,
    showScene: true,
    helpOpen: false,
  };
}

/** A tiny observable holder for {@link SessionState}; `set` merges a patch and notifies. */
export class Session {
  private value: SessionState;
  private listeners = new Set<(state: SessionState, changed: ReadonlySet<keyof SessionState>) => void>();

  constructor(initial: SessionState = defaultSession()) {
    this.value = initial;
  }

  get state(): SessionState {
    return this.value;
  }

  set(patch: Partial<SessionState>): void {
    const changed = new Set<keyof SessionState>();
    for (const key of Object.keys(patch) as (keyof SessionState)[]) {
      if (patch[key] !== this.value[key]) changed.add(key);
    }
    if (changed.size === 0) return;
    this.value = { ...this.value, ...patch };
    for (const fn of this.listeners) fn(this.value, changed);
  }

  subscribe(fn: (state: SessionState, changed: ReadonlySet<keyof SessionState>) => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }
}
