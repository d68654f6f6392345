import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { Session } from './Session.ts';
import { rememberSession } from './sessionMemory.ts';

/** A Storage backed by a Map, standing in for localStorage. */
function memoryStorage(initial: Record<string, string> = {}): Storage {
  const m = new Map(Object.entries(initial));
  return {
    get length() {
      return m.size;
    },
    clear: () => m.clear(),
    getItem: (k) => m.get(k) ?? null,
    key: (i) => [...m.keys()][i] ?? null,
    removeItem: (k) => void m.delete(k),
    setItem: (k, v) => void m.set(k, String(v)),
  };
}

beforeEach(() => vi.useFakeTimers());
afterEach(() => vi.useRealTimers());

describe('remembered session preferences', () => {
  it('come back in a new session, and the frame and view do not', () => {
    const storage = memoryStorage();
    const first = new Session();
    rememberSession(first, storage);
    first.set({ tool: 'eraser', size: 11, frame: 7, onion: { ...first.state.onion, after: 4 } });
    vi.advanceTimersByTime(300);
    const second = new Session();
    rememberSession(second, storage);
    expect(second.state.tool).toBe('eraser');
    expect(second.state.size).toBe(11);
    expect(second.state.onion.after).toBe(4);
    expect(second.state.frame).toBe(0);
  });

  it('skip fields of the wrong type and survive a corrupt entry', () => {
    const bad = new Session();
    rememberSession(bad, memoryStorage({ 'flipbook3d.session': '{"tool": 3, "size": 9, "onion": {"before": "x"}}' }));
    expect(bad.state.tool).toBe('pen');
    expect(bad.state.size).toBe(9);
    expect(bad.state.onion.before).toBe(2);
    const corrupt = new Session();
    expect(() => rememberSession(corrupt, memoryStorage({ 'flipbook3d.session': '{not json' }))).not.toThrow();
    expect(corrupt.state.tool).toBe('pen');
  });
});
