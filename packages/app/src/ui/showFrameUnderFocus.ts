/**
 * Shows a new frame's values in a panel's per-frame fields, even in the one being typed in.
 *
 * Panels leave a focused field alone when they refresh, so as not to overwrite what is being
 * typed; but a frame change under it (a click on the frame strip, which changes the frame on the
 * press before the field loses the focus, or playback) then left the field — and, in a rebuilt
 * editor, every control beside it — showing and editing the frame before. So on a frame change
 * the focused field under `root` is let go first, which commits what was typed in it (the
 * browser fires its `change`) to the frame it was typed on — its handler must write to the frame
 * the field shows, not the frame current when it commits, which is already the new one — then
 * `show` puts the new frame's values in, and the focus goes back to the same field (the same
 * element, or one with the same `data-field` in a rebuilt panel; none if the new frame has no
 * such field), its text selected, to type on for the new frame.
 */
export function showFrameUnderFocus(root: HTMLElement, show: () => void): void {
  const focused = document.activeElement;
  if (!(focused instanceof HTMLElement) || !root.contains(focused)) {
    show();
    return;
  }
  const field = focused.dataset.field;
  focused.blur();
  show();
  const again = focused.isConnected ? focused : field ? root.querySelector<HTMLElement>(`[data-field="${field}"]`) : null;
  again?.focus();
  // Selected, as Tab leaves a field: what is typed next replaces the new frame's value rather than
  // running on from it.
  if (again instanceof HTMLInputElement) again.select();
}
