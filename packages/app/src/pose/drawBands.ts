import type { PixelPoint } from '@flipbook3d/core';
import type { SegmentLook } from './PoseFigure.ts';

/** What the light table's pose overlay shows, in CSS pixels of the overlay. */
export interface BandsPicture {
  /** Each node's on-screen position (null where it cannot be projected). */
  nodes: (PixelPoint | null)[];
  /** Where each node is drawn (its target), to show residuals; empty when there is nothing drawn. */
  drawn: (PixelPoint | null)[];
  looks: SegmentLook[];
  pinned: boolean[];
  locked: boolean[];
  selected: number | null;
}

/** How far (CSS pixels) the drawing reaches beyond a node or a drawn point — the selected band's halo, a pinned node's square with its rim, a drawn point's cross — with a pixel for antialiasing. */
const REACH = 7;

/** The box (CSS pixels) everything {@link drawBands} draws lies in; empty (min above max) for nothing to draw. */
export function bandsBounds(pic: BandsPicture): { minX: number; minY: number; maxX: number; maxY: number } {
  let minX = Infinity;
  let minY = Infinity;
  let maxX = -Infinity;
  let maxY = -Infinity;
  for (const p of [...pic.nodes, ...pic.drawn]) {
    if (!p) continue;
    minX = Math.min(minX, p[0]);
    minY = Math.min(minY, p[1]);
    maxX = Math.max(maxX, p[0]);
    maxY = Math.max(maxY, p[1]);
  }
  return { minX: minX - REACH, minY: minY - REACH, maxX: maxX + REACH, maxY: maxY + REACH };
}

function line(ctx: CanvasRenderingContext2D, a: PixelPoint, b: PixelPoint): void {
  ctx.beginPath();
  ctx.moveTo(a[0], a[1]);
  ctx.lineTo(b[0], b[1]);
  ctx.stroke();
}

/**
 * Draws the rubber bands: a dashed line and a cross from each node to where it is drawn when they
 * are more than a pixel apart (the residual), every segment in its toward/away colour (strained
 * ones dashed amber, the selected one on top with a blue halo), and the nodes — round, square when
 * pinned in 3D, with a green rim when plane-locked, blue when selected.
 */
export function drawBands(ctx: CanvasRenderingContext2D, pic: BandsPicture): void {
  ctx.lineCap = 'round';
  ctx.strokeStyle = 'rgba(60,60,70,0.7)';
  ctx.lineWidth = 1;
  pic.drawn.forEach((b, j) => {
    const a = pic.nodes[j];
    if (!a || !b || Math.hypot(a[0] - b[0], a[1] - b[1]) < 1) return;
    ctx.setLineDash([3, 3]);
    line(ctx, a, b);
    ctx.setLineDash([]);
    line(ctx, [b[0] - 4, b[1] - 4], [b[0] + 4, b[1] + 4]);
    line(ctx, [b[0] + 4, b[1] - 4], [b[0] - 4, b[1] + 4]);
  });
  // The selected band last, on top of any it crosses.
  for (const look of [...pic.looks.filter((l) => !l.selected), ...pic.looks.filter((l) => l.selected)]) {
    const a = pic.nodes[look.a];
    const b = pic.nodes[look.b];
    if (!a || !b) continue;
    if (look.selected) {
      ctx.strokeStyle = '#4c8dff';
      ctx.lineWidth = 9;
      line(ctx, a, b);
    }
    ctx.strokeStyle = look.strained ? '#ffb000' : look.colour;
    ctx.lineWidth = 4;
    ctx.setLineDash(look.strained ? [8, 5] : []);
    line(ctx, a, b);
  }
  ctx.setLineDash([]);
  pic.nodes.forEach((s, j) => {
    if (!s) return;
    ctx.fillStyle = pic.selected === j ? '#4c8dff' : pic.pinned[j] ? '#3fd0ff' : '#ffffff';
    ctx.strokeStyle = pic.locked[j] ? '#2fae6f' : '#1d1d24';
    ctx.lineWidth = pic.locked[j] ? 3 : 1.5;
    ctx.beginPath();
    if (pic.pinned[j]) ctx.rect(s[0] - 4.5, s[1] - 4.5, 9, 9);
    else ctx.arc(s[0], s[1], 3.5, 0, Math.PI * 2);
    ctx.fill();
    ctx.stroke();
  });
}
