/** A user action with its shortcut(s); the one list the key handler and the help panel share. */
export interface Command {
  id: string;
  label: string;
  group: 'Flip' | 'Frames' | 'Draw' | 'View' | 'Edit' | 'File' | 'Skeleton' | 'Pose';
  /** Shortcuts as shown: `Mod` is Ctrl, or Cmd on a Mac. */
  keys: string[];
  run: () => void;
  /** Key held down: for flip keys that scan while held. */
  onRelease?: () => void;
}

interface Chord {
  key: string;
  mod: boolean;
  shift: boolean;
  alt: boolean;
}

function parse(spec: string): Chord {
  const parts = spec.split('+');
  const key = parts.pop()!;
  return { key: key === 'Plus' ? '+' : key, mod: parts.includes('Mod'), shift: parts.includes('Shift'), alt: parts.includes('Alt') };
}

/** Whether a key event is exactly the shortcut `spec` (e.g. `Mod+Shift+Z`, `ArrowRight`, `?`). */
export function matches(spec: string, e: KeyboardEvent): boolean {
  const c = parse(spec);
  const mod = e.ctrlKey || e.metaKey;
  if (c.mod !== mod || c.alt !== e.altKey) return false;
  const key = e.key.length === 1 ? e.key.toLowerCase() : e.key;
  const want = c.key.length === 1 ? c.key.toLowerCase() : c.key;
  // Printable symbols like ? or + already encode Shift in the character itself.
  const symbol = want.length === 1 && !/[a-z0-9]/.test(want);
  if (!symbol && c.shift !== e.shiftKey) return false;
  // Layout- and Alt-proof fallbacks: Alt+. types "≥" on a Mac, Cyrillic layouts type "я" for Z.
  const codes: Record<string, string> = { ',': 'Comma', '.': 'Period', '[': 'BracketLeft', ']': 'BracketRight' };
  return key === want || e.code === codes[want] || (/^[a-z]$/.test(want) && e.code === `Key${want.toUpperCase()}`);
}

/** Shows `Mod` as ⌘ on Apple platforms and Ctrl elsewhere. */
export function displayKey(spec: string): string {
  const mac = /Mac|iPhone|iPad/.test(navigator.platform || navigator.userAgent);
  return spec
    .replace('Mod', mac ? '⌘' : 'Ctrl')
    .replace('ArrowLeft', '←')
    .replace('ArrowRight', '→')
    .replace('ArrowUp', '↑')
    .replace('ArrowDown', '↓');
}
