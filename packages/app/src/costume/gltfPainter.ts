import type { GltfPainter } from '@flipbook3d/core';
import { paintCel } from './celPicture.ts';
import { textCanvas, textQuad } from './textPicture.ts';

/** A canvas's picture as PNG bytes (synchronous, so an export stays one step). */
function pngBytes(canvas: HTMLCanvasElement): Uint8Array {
  const b64 = canvas.toDataURL('image/png').slice('data:image/png;base64,'.length);
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

/**
 * What draws text and cel layers for the glTF export: the same canvases the editor shows them
 * with (a text label's texture, a cel's stroke outlines), as PNG bytes for the core writer.
 */
export function canvasPainter(): GltfPainter {
  const sheet = document.createElement('canvas');
  return {
    text(text, size) {
      const c = textCanvas(text);
      return { png: pngBytes(c), ...textQuad(c, size) };
    },
    cel(cel) {
      paintCel(sheet, cel);
      return pngBytes(sheet);
    },
  };
}
