import { describe, expect, it } from 'vitest';
import { addStroke, newDocument, setFps, type ProjectDocument, type Stroke } from '@flipbook3d/core';
import { DocumentStore, type DocumentChange } from './DocumentStore.ts';

const stroke = (id: string, x = 0): Stroke => ({ id, color: '#000000', size: 4, points: [[x, 0, 0.5, 0]] });
const ids = (doc: ProjectDocument) => doc.frames[0].layers.rough.strokes.map((s) => s.id);

describe('DocumentStore', () => {
  it('undoes and redoes edits in order, and a new edit clears the redo stack', () => {
    const store = new DocumentStore(newDocument('f'));
    store.apply('a', (d) => addStroke(d, 0, 'rough', stroke('a')));
    store.apply('b', (d) => addStroke(d, 0, 'rough', stroke('b')));
    expect(ids(store.document)).toEqual(['a', 'b']);
    store.undo();
    expect(ids(store.document)).toEqual(['a']);
    expect(store.redoLabel).toBe('b');
    store.redo();
    expect(ids(store.document)).toEqual(['a', 'b']);
    store.undo();
    store.apply('c', (d) => addStroke(d, 0, 'rough', stroke('c')));
    expect(store.canRedo).toBe(false);
    expect(ids(store.document)).toEqual(['a', 'c']);
    store.undo();
    store.undo();
    expect(ids(store.document)).toEqual([]);
    expect(store.canUndo).toBe(false);
    store.undo();
    expect(ids(store.document)).toEqual([]);
  });

  it('brings back the very same document objects on undo', () => {
    const first = newDocument('f');
    const store = new DocumentStore(first);
    store.apply('a', (d) => addStroke(d, 0, 'rough', stroke('a')));
    store.undo();
    expect(store.document).toBe(first);
  });

  it('ignores an edit that changes nothing', () => {
    const store = new DocumentStore(newDocument('f'));
    store.apply('noop', (d) => d);
    expect(store.canUndo).toBe(false);
  });

  it('merges a run of edits with the same coalesce key into one undo step', () => {
    const store = new DocumentStore(newDocument('f'));
    for (const fps of [25, 26, 27]) store.apply('fps', (d) => setFps(d, fps), 'fps-slider');
    expect(store.document.scene.fps).toBe(27);
    store.undo();
    expect(store.document.scene.fps).toBe(24);
  });

  it('records a gesture as one undo step however many previews it showed', () => {
    const store = new DocumentStore(newDocument('f'));
    const causes: DocumentChange['cause'][] = [];
    store.subscribe((c) => causes.push(c.cause));
    store.beginGesture();
    store.preview((cur) => addStroke(cur, 0, 'rough', stroke('a')));
    store.preview((cur) => addStroke(cur, 0, 'rough', stroke('b')));
    store.preview((_, base) => addStroke(base, 0, 'rough', stroke('c')));
    store.commitGesture('erase');
    expect(ids(store.document)).toEqual(['c']);
    expect(causes).toEqual(['gesture', 'gesture', 'gesture', 'edit']);
    store.undo();
    expect(ids(store.document)).toEqual([]);
    expect(store.canUndo).toBe(false);
  });

  it('restores the starting document when a gesture is cancelled', () => {
    const first = newDocument('f');
    const store = new DocumentStore(first);
    store.beginGesture();
    store.preview((cur) => addStroke(cur, 0, 'rough', stroke('a')));
    store.cancelGesture();
    expect(store.document).toBe(first);
    expect(store.canUndo).toBe(false);
  });

  it('replaces the project as one edit: Undo brings the one before back, with its own history', () => {
    const store = new DocumentStore(newDocument('f'));
    store.apply('a', (d) => addStroke(d, 0, 'rough', stroke('a')));
    const drawn = store.document;
    store.replace(newDocument('g'), 'Open g.flipbook3d');
    expect(store.document.frames[0].id).toBe('g');
    expect(store.undoLabel).toBe('Open g.flipbook3d');
    store.undo();
    expect(store.document).toBe(drawn);
    store.undo();
    expect(store.document.frames[0].layers.rough.strokes).toEqual([]);
    expect(store.canUndo).toBe(false);
    store.redo();
    store.redo();
    expect(store.document.frames[0].id).toBe('g');
  });
});
