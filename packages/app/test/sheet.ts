import type { Page } from 'playwright-core';
import type { ProjectDocument } from '@flipbook3d/core';
import type { SessionState } from '../src/state/Session.ts';

/** Where the sheet is on the page: client = origin + sheet * zoom. */
export interface SheetPlacement {
  left: number;
  top: number;
  zoom: number;
}

/** Reads the sheet's placement from the running app. */
export function placement(page: Page): Promise<SheetPlacement> {
  return page.evaluate(() => {
    const app = window.__flipbook3d!.app;
    const r = app.sheet.element.getBoundingClientRect();
    const v = app.session.state.view;
    return { left: r.left + v.panX, top: r.top + v.panY, zoom: v.zoom };
  });
}

/** Sheet pixels to page CSS pixels. */
export function toClient(p: SheetPlacement, x: number, y: number): { x: number; y: number } {
  return { x: p.left + x * p.zoom, y: p.top + y * p.zoom };
}

/** The current document (a JSON copy). */
export function documentOf(page: Page): Promise<ProjectDocument> {
  return page.evaluate(() => window.__flipbook3d!.app.store.document);
}

/** The messages on screen (only those of `kind`, if given), their texts joined by " | ". */
export function toastTexts(page: Page, kind?: 'info' | 'error'): Promise<string> {
  return page.evaluate((k) => [...document.querySelectorAll(k ? `.toast.${k} .toast-text` : '.toast-text')].map((t) => t.textContent).join(' | '), kind);
}

/** The session state fields that serialize (selection as an array). */
export function sessionOf(page: Page): Promise<Omit<SessionState, 'selection'> & { selection: string[] }> {
  return page.evaluate(() => {
    const s = window.__flipbook3d!.app.session.state;
    return { ...s, selection: [...s.selection] };
  });
}

/** Sets session state in the app (view, tool, size...), as a user would with the controls. */
export function setSession(page: Page, patch: Partial<Omit<SessionState, 'selection'>>): Promise<void> {
  return page.evaluate((p) => window.__flipbook3d!.app.session.set(p), patch);
}

/**
 * Puts the app in plain light-table drawing: pose mode off and the sheet alone in the window
 * (the demo opens posed, beside a 3D view), and waits for the sheet to settle at its new size.
 */
export async function useLightTable(page: Page): Promise<void> {
  await page.evaluate(() => {
    const app = window.__flipbook3d!.app;
    app.pose.setEnabled(false);
    app.build.skel.set({ layout: 'sheet' });
  });
  await page.evaluate(() => new Promise<void>((r) => setTimeout(r, 50)));
  await page.keyboard.press('0');
}
