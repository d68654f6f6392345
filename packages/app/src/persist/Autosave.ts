import { loadDocument, type Frame, type LoadResult, type ProjectDocument } from '@flipbook3d/core';
import type { DocumentStore } from '../state/DocumentStore.ts';
import { requestResult, transactionDone } from './idb.ts';

/** The autosaved project minus its frames, which are stored one record each. */
interface Head {
  document: Omit<ProjectDocument, 'frames'>;
  frameIds: string[];
  savedAt: number;
}

const HEAD_KEY = 'current';

/**
 * Saves the project to IndexedDB shortly after every change (debounced), writing only the frames
 * whose objects changed since the last save — structural sharing makes "changed" an identity
 * check — so a drawing edit in a 1,000-frame project writes one frame record, not the project.
 * Head and frames go in one transaction, so a crash leaves either the old save or the new one.
 * Every tab of the app shares the one record: a tab that finds it saved by another since its own
 * last save or load stops autosaving ({@link stale}) rather than overwrite newer work with what it
 * still shows.
 */
export class Autosave {
  private saved = new Map<string, Frame>();
  private timer: ReturnType<typeof setTimeout> | null = null;
  private running: Promise<void> = Promise.resolve();
  /** `Date.now()` of the last committed save, 0 before the first. */
  lastSavedAt = 0;
  /** Frame records written by the last save, for the status bar and tests. */
  lastWrites = 0;
  /**
   * Another tab saved over this tab's last save (or over the save this tab was loaded from):
   * nothing more is autosaved from this tab, whose project is now the older one.
   */
  stale = false;
  /** Edits made in this tab that no autosave holds once it is {@link stale}. */
  unsaved = false;

  constructor(
    private db: IDBDatabase,
    private store: DocumentStore,
    private onError: (message: string) => void,
    private delayMs = 300,
  ) {
    store.subscribe((change) => {
      // Live gesture previews are saved when the gesture commits.
      if (change.cause !== 'gesture') this.schedule();
    });
    // A tab being hidden may be the last chance before it is discarded or killed.
    window.addEventListener('pagehide', () => void this.flush());
    // Closing a stale tab would throw away what was done in it since: the browser asks first.
    window.addEventListener('beforeunload', (e) => {
      if (this.unsaved) e.preventDefault();
    });
    document.addEventListener('visibilitychange', () => {
      if (document.visibilityState === 'hidden') void this.flush();
    });
  }

  /**
   * Records that `doc`, restored from the save stamped `savedAt`, is what the database holds,
   * so nothing is rewritten.
   */
  markSaved(doc: ProjectDocument, savedAt: number): void {
    this.saved = new Map(doc.frames.map((f) => [f.id, f]));
    this.lastSavedAt = savedAt;
  }

  /**
   * Records that the database holds a save stamped `savedAt` that this tab did not load (it could
   * not be read back): this tab may overwrite it, writing every frame.
   */
  adoptStoredSave(savedAt: number): void {
    this.saved.clear();
    this.lastSavedAt = savedAt;
  }

  /** Whether a save is pending or running. */
  get pending(): boolean {
    return this.timer !== null;
  }

  schedule(): void {
    if (this.stale) {
      this.unsaved = true;
      return;
    }
    if (this.timer) clearTimeout(this.timer);
    this.timer = setTimeout(() => void this.flush(), this.delayMs);
  }

  /** Saves now (after any save already running); resolves when the data is committed. */
  flush(): Promise<void> {
    if (this.timer) clearTimeout(this.timer);
    this.timer = null;
    this.running = this.running.then(() => (this.stale ? undefined : this.save(this.store.document))).catch((e: unknown) => {
      this.onError(`Autosave failed: ${e instanceof Error ? e.message : String(e)}. Save the project to a file to be safe.`);
    });
    return this.running;
  }

  private async save(doc: ProjectDocument): Promise<void> {
    const tx = this.db.transaction(['meta', 'frames'], 'readwrite');
    const meta = tx.objectStore('meta');
    const frames = tx.objectStore('frames');
    const { frames: list, ...rest } = doc;
    const head: Head = { document: rest, frameIds: list.map((f) => f.id), savedAt: Math.max(Date.now(), this.lastSavedAt + 1) };
    let writes = 0;
    let superseded = false;
    const read = meta.get(HEAD_KEY);
    read.onsuccess = () => {
      // Another tab saved since this one last did (or loaded): its work is newer than what this
      // tab shows, so write nothing (the check and the writes share one transaction, so no tab
      // can slip in between). The last tab to save used to win: a tab left open on the old
      // project overwrote an hour's work in another when it was closed.
      const stored = read.result as Head | undefined;
      if (stored && stored.savedAt !== this.lastSavedAt) {
        superseded = true;
        tx.abort();
        return;
      }
      meta.put(head, HEAD_KEY);
      const keep = new Set(head.frameIds);
      for (const f of list) {
        if (this.saved.get(f.id) !== f) {
          frames.put(f, f.id);
          writes++;
        }
      }
      if (this.saved.size === 0) {
        // Without a record of what is stored, sweep for frames no longer in the project.
        const keys = frames.getAllKeys();
        keys.onsuccess = () => {
          for (const id of keys.result) if (!keep.has(String(id))) frames.delete(id);
        };
      } else for (const id of this.saved.keys()) if (!keep.has(id)) frames.delete(id);
    };
    try {
      await transactionDone(tx);
    } catch (e) {
      if (!superseded) throw e;
      this.stale = true;
      // What this tab did is in no autosave now (what it saved, the other tab saved over).
      this.unsaved = this.store.canUndo;
      this.onError(
        'Another tab has saved this project since this tab opened it, so this tab no longer autosaves: its project is the older one. ' +
          'Reload to go on with the newer work, or save this tab\'s project to a file to keep it.',
      );
      return;
    }
    this.saved = new Map(list.map((f) => [f.id, f]));
    this.lastSavedAt = head.savedAt;
    this.lastWrites = writes;
  }
}

/** A restored autosave: the load result and the stamp of the save it came from. */
export interface RestoredAutosave {
  result: LoadResult;
  savedAt: number;
}

/**
 * Reads the autosaved project back, validated and migrated like a file. Null when nothing was
 * saved yet.
 */
export async function restoreAutosave(db: IDBDatabase): Promise<RestoredAutosave | null> {
  const tx = db.transaction(['meta', 'frames'], 'readonly');
  const head = (await requestResult(tx.objectStore('meta').get(HEAD_KEY))) as Head | undefined;
  if (!head) return null;
  const frames = tx.objectStore('frames');
  const list = await Promise.all(head.frameIds.map((id) => requestResult(frames.get(id)) as Promise<Frame | undefined>));
  const missing = head.frameIds.filter((_, i) => !list[i]);
  if (missing.length) {
    return {
      savedAt: head.savedAt,
      result: {
        ok: false,
        error: { kind: 'invalid', message: `The autosaved project is incomplete: ${missing.length} frame(s) are missing from the browser's storage.` },
      },
    };
  }
  return { savedAt: head.savedAt, result: loadDocument({ ...head.document, frames: list }) };
}
