/** A text label's quad is this many times its `size` tall (the line's ascent and descent). */
export const TEXT_LINE_HEIGHT = 1.25;

/**
 * A text label drawn white on a transparent canvas (64 px sans-serif, 4 px padding), for a 3D
 * text object's texture and its glTF picture. Its quad is `size` · {@link TEXT_LINE_HEIGHT}
 * tall and as wide as the canvas's aspect makes it, centred on the object's origin.
 */
export function textCanvas(text: string): HTMLCanvasElement {
  const c = document.createElement('canvas');
  const px = 64;
  const ctx = c.getContext('2d')!;
  ctx.font = `${px}px sans-serif`;
  c.width = Math.max(1, Math.ceil(ctx.measureText(text).width) + 8);
  c.height = Math.ceil(px * TEXT_LINE_HEIGHT);
  ctx.font = `${px}px sans-serif`;
  ctx.fillStyle = '#ffffff';
  ctx.textBaseline = 'middle';
  ctx.fillText(text, 4, c.height / 2);
  return c;
}

/** The quad a text object of letter size `size` (metres) is drawn on. */
export function textQuad(canvas: HTMLCanvasElement, size: number): { width: number; height: number } {
  const height = size * TEXT_LINE_HEIGHT;
  return { width: (height * canvas.width) / canvas.height, height };
}
