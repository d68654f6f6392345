import { newDocument, parseDocument, type ProjectDocument } from '@flipbook3d/core';
import demoUrl from '../../../examples/jump.flipbook3d?url';
import { App } from './App.ts';
import { restoreAutosave } from './persist/Autosave.ts';
import { openDatabase } from './persist/idb.ts';
import { newId } from './state/newId.ts';
import { rememberSession } from './state/sessionMemory.ts';
import './styles.css';

/** What the tests (and curious users in the console) can reach: the running app. */
declare global {
  interface Window {
    __flipbook3d?: { app: App; restored: boolean };
  }
}

/**
 * Starts the app: the autosaved project if there is one, otherwise the built-in demo scene
 * (examples/jump.flipbook3d), otherwise a blank project.
 */
async function start(): Promise<void> {
  const db = await openDatabase();
  const problems: string[] = [];
  let doc: ProjectDocument | null = null;
  let restoredAt: number | null = null;
  let unreadableAt: number | null = null;
  let demo = false;
  try {
    const saved = await restoreAutosave(db);
    if (saved?.result.ok) {
      doc = saved.result.document;
      restoredAt = saved.savedAt;
    } else if (saved && !saved.result.ok) {
      unreadableAt = saved.savedAt;
      problems.push(`The autosaved project could not be restored: ${saved.result.error.message}`);
    }
  } catch (e) {
    problems.push(`The browser's storage could not be read (${e instanceof Error ? e.message : String(e)}).`);
  }
  if (!doc) {
    try {
      const loaded = parseDocument(await (await fetch(demoUrl)).text());
      if (loaded.ok) {
        doc = loaded.document;
        demo = true;
      } else problems.push(`The demo scene could not be loaded: ${loaded.error.message}`);
    } catch (e) {
      problems.push(`The demo scene could not be fetched (${e instanceof Error ? e.message : String(e)}).`);
    }
  }
  const app = new App(doc ?? newDocument(newId()), db);
  if (restoredAt !== null) app.autosave.markSaved(app.store.document, restoredAt);
  else if (unreadableAt !== null) app.autosave.adoptStoredSave(unreadableAt);
  rememberSession(app.session);
  app.mount(document.body);
  // A new user first sees the thesis' Extended Figure 1: the drawings posed, and the motion from the front.
  if (demo) app.pose.showFigureOne();
  for (const p of problems) app.toast.show(p, 'error');
  window.__flipbook3d = { app, restored: restoredAt !== null };
}

void start();
