import { describe, expect, it } from 'vitest';
import { matches } from './commands.ts';

const key = (init: Partial<KeyboardEvent>) => ({ ctrlKey: false, metaKey: false, altKey: false, shiftKey: false, code: '', ...init }) as KeyboardEvent;

describe('shortcut matching', () => {
  it('tells undo from redo by Shift, with Ctrl or Cmd', () => {
    expect(matches('Mod+Z', key({ key: 'z', ctrlKey: true }))).toBe(true);
    expect(matches('Mod+Z', key({ key: 'z', metaKey: true }))).toBe(true);
    expect(matches('Mod+Z', key({ key: 'Z', ctrlKey: true, shiftKey: true }))).toBe(false);
    expect(matches('Mod+Shift+Z', key({ key: 'Z', ctrlKey: true, shiftKey: true }))).toBe(true);
    expect(matches('Mod+Z', key({ key: 'z' }))).toBe(false);
  });

  it('matches symbols whatever Shift it took to type them', () => {
    expect(matches('?', key({ key: '?', shiftKey: true }))).toBe(true);
    expect(matches(',', key({ key: ',' }))).toBe(true);
  });

  it('matches Alt+period by key position when Alt changes the character (macOS)', () => {
    expect(matches('Alt+.', key({ key: '≥', altKey: true, code: 'Period' }))).toBe(true);
    expect(matches('.', key({ key: '≥', altKey: true, code: 'Period' }))).toBe(false);
  });

  it('matches letters by key position on non-Latin layouts', () => {
    expect(matches('Mod+Z', key({ key: 'я', ctrlKey: true, code: 'KeyZ' }))).toBe(true);
  });
});
