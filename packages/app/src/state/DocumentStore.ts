import type { ProjectDocument } from '@flipbook3d/core';

/** A change notification: the new document and what caused it. */
export interface DocumentChange {
  document: ProjectDocument;
  /** `edit`, `undo`, `redo`, `gesture` (live preview during a drag) or `replace` (a new project). */
  cause: 'edit' | 'undo' | 'redo' | 'gesture' | 'replace';
  label: string;
}

interface HistoryEntry {
  document: ProjectDocument;
  label: string;
}

/**
 * Holds the project document and its unlimited undo history as immutable snapshots. Every edit
 * is a pure function `doc -> doc` (core's document edits), and snapshots share all unchanged
 * structure, so history costs only what actually changed. Any later feature (skeleton, poses,
 * costume) gets undo for free by editing through {@link apply} or a gesture.
 */
export class DocumentStore {
  private current: ProjectDocument;
  private undoStack: HistoryEntry[] = [];
  private redoStack: HistoryEntry[] = [];
  private gestureBase: ProjectDocument | null = null;
  private lastCoalesce: string | null = null;
  private listeners = new Set<(change: DocumentChange) => void>();

  constructor(document: ProjectDocument) {
    this.current = document;
  }

  get document(): ProjectDocument {
    return this.current;
  }

  /** Calls `fn` on every change; returns an unsubscribe function. */
  subscribe(fn: (change: DocumentChange) => void): () => void {
    this.listeners.add(fn);
    return () => this.listeners.delete(fn);
  }

  /**
   * Applies one undoable edit. Edits that return the same document are ignored. Consecutive
   * edits with the same `coalesce` key (a slider being dragged) become one undo step.
   */
  apply(label: string, edit: (doc: ProjectDocument) => ProjectDocument, coalesce?: string): void {
    this.endGestureIfAny();
    const next = edit(this.current);
    if (next === this.current) return;
    if (!(coalesce && coalesce === this.lastCoalesce)) {
      this.undoStack.push({ document: this.current, label });
      this.redoStack = [];
    }
    this.lastCoalesce = coalesce ?? null;
    this.current = next;
    this.emit('edit', label);
  }

  /**
   * Starts a drag-long edit (erasing, moving strokes): {@link preview} shows intermediate
   * documents without touching history, and {@link commitGesture} records one undo step.
   */
  beginGesture(): void {
    this.endGestureIfAny();
    this.gestureBase = this.current;
  }

  /**
   * Shows an intermediate document during a gesture. `edit` gets the document as last previewed
   * (to accumulate, like an eraser) and the gesture's starting one (to recompute, like a move).
   */
  preview(edit: (current: ProjectDocument, base: ProjectDocument) => ProjectDocument): void {
    if (!this.gestureBase) throw new Error('DocumentStore.preview: no gesture in progress');
    const next = edit(this.current, this.gestureBase);
    if (next === this.current) return;
    this.current = next;
    this.emit('gesture', 'preview');
  }

  /** Ends the gesture; records one undo step if the document changed. */
  commitGesture(label: string): void {
    const base = this.gestureBase;
    if (!base) return;
    this.gestureBase = null;
    this.lastCoalesce = null;
    if (this.current === base) return;
    this.undoStack.push({ document: base, label });
    this.redoStack = [];
    this.emit('edit', label);
  }

  /** Abandons a gesture and restores its starting document. */
  cancelGesture(): void {
    if (!this.gestureBase) return;
    this.current = this.gestureBase;
    this.gestureBase = null;
    this.emit('gesture', 'cancel');
  }

  /** Whether a gesture (a drag-long edit) is under way. */
  get inGesture(): boolean {
    return this.gestureBase !== null;
  }

  get canUndo(): boolean {
    return this.undoStack.length > 0;
  }
  get canRedo(): boolean {
    return this.redoStack.length > 0;
  }
  /** Label of the edit an undo would revert, for menus and tooltips. */
  get undoLabel(): string | null {
    return this.undoStack.at(-1)?.label ?? null;
  }
  get redoLabel(): string | null {
    return this.redoStack.at(-1)?.label ?? null;
  }

  undo(): void {
    this.endGestureIfAny();
    const entry = this.undoStack.pop();
    if (!entry) return;
    this.redoStack.push({ document: this.current, label: entry.label });
    this.current = entry.document;
    this.lastCoalesce = null;
    this.emit('undo', entry.label);
  }

  redo(): void {
    this.endGestureIfAny();
    const entry = this.redoStack.pop();
    if (!entry) return;
    this.undoStack.push({ document: this.current, label: entry.label });
    this.current = entry.document;
    this.lastCoalesce = null;
    this.emit('redo', entry.label);
  }

  /**
   * Replaces the whole project (open, new) as one edit that Undo takes back: opening a file, or
   * dropping one on the window by accident, must not lose work the autosave alone holds.
   */
  replace(document: ProjectDocument, label: string): void {
    this.endGestureIfAny();
    this.undoStack.push({ document: this.current, label });
    this.redoStack = [];
    this.lastCoalesce = null;
    this.current = document;
    this.emit('replace', label);
  }

  private endGestureIfAny(): void {
    if (this.gestureBase) this.commitGesture('edit');
  }

  private emit(cause: DocumentChange['cause'], label: string): void {
    const change = { document: this.current, cause, label };
    for (const fn of this.listeners) fn(change);
  }
}
