import type { Session, SessionState } from './Session.ts';

const KEY = 'flipbook3d.session';

/** The session fields worth keeping between visits: the tool in hand and how you like to see. */
const REMEMBERED = ['tool', 'layer', 'color', 'size', 'eraserSize', 'onion', 'loop', 'showScene'] as const;
type Remembered = Pick<SessionState, (typeof REMEMBERED)[number]>;

/**
 * Remembers the user's tool and viewing preferences in localStorage (never in the project, so a
 * shared file never changes someone's tools). Unreadable or stale entries are ignored field by
 * field, since an old tab may have written a different shape.
 */
export function rememberSession(session: Session, storage: Storage = localStorage): void {
  try {
    const saved = JSON.parse(storage.getItem(KEY) ?? '{}') as Partial<Record<keyof Remembered, unknown>>;
    const defaults = session.state;
    const patch: Partial<SessionState> = {};
    for (const key of REMEMBERED) {
      const v = saved[key];
      const d = defaults[key];
      if (v === undefined || typeof v !== typeof d) continue;
      if (key === 'onion') {
        const o = v as Record<string, unknown>;
        const ok = Object.entries(defaults.onion).every(([k, dv]) => typeof o[k] === typeof dv);
        if (ok) patch.onion = { ...defaults.onion, ...(o as unknown as SessionState['onion']) };
      } else (patch as Record<string, unknown>)[key] = v;
    }
    session.set(patch);
  } catch {
    // A corrupt entry only costs the user their preferences.
  }
  let timer: ReturnType<typeof setTimeout> | null = null;
  session.subscribe((state, changed) => {
    if (!REMEMBERED.some((k) => changed.has(k))) return;
    if (timer) clearTimeout(timer);
    timer = setTimeout(() => {
      const out: Partial<Remembered> = {};
      for (const key of REMEMBERED) (out as Record<string, unknown>)[key] = state[key];
      try {
        storage.setItem(KEY, JSON.stringify(out));
      } catch {
        // Storage full or disabled (private mode): preferences simply are not kept.
      }
    }, 250);
  });
}
