type Child = Node | string | null | undefined | false;
type Props = Record<string, unknown> & { class?: string; style?: string; dataset?: Record<string, string> };

/**
 * Creates an element: `h('button', { class: 'tool', onclick }, 'Pen')`. Props starting with
 * `on` become listeners, `class`/`style` set attributes, the rest are assigned as properties.
 */
export function h<K extends keyof HTMLElementTagNameMap>(tag: K, props: Props = {}, ...children: Child[]): HTMLElementTagNameMap[K] {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (v === undefined || v === null) continue;
    if (k === 'class') el.className = String(v);
    else if (k === 'style') el.setAttribute('style', String(v));
    else if (k === 'dataset') Object.assign(el.dataset, v);
    else if (k.startsWith('on') && typeof v === 'function') el.addEventListener(k.slice(2), v as EventListener);
    else if (k.startsWith('aria-') || k === 'role' || k === 'for') el.setAttribute(k, String(v));
    else (el as unknown as Record<string, unknown>)[k] = v;
  }
  for (const c of children) if (c !== null && c !== undefined && c !== false) el.append(c);
  return el;
}

const SVG_NS = 'http://www.w3.org/2000/svg';

/** A 20 x 20 stroked line icon from SVG path data. */
export function icon(d: string): SVGSVGElement {
  const svg = document.createElementNS(SVG_NS, 'svg');
  svg.setAttribute('viewBox', '0 0 20 20');
  svg.setAttribute('width', '18');
  svg.setAttribute('height', '18');
  svg.setAttribute('aria-hidden', 'true');
  svg.classList.add('icon');
  const path = document.createElementNS(SVG_NS, 'path');
  path.setAttribute('d', d);
  svg.append(path);
  return svg;
}

/** Icon path data, drawn for a 20 x 20 box with a 1.6 px stroke. */
export const ICONS = {
  pen: 'M4 16l1-4 8-8 3 3-8 8-4 1zM11 6l3 3',
  eraser: 'M7 16h9M3.5 12.5l7-7 5 5-5.5 5.5H7z',
  select: 'M5 3l10 6-4.5 1.2L13 15l-2 1-2.5-4.8L5 14z',
  undo: 'M7 5L3 9l4 4M3 9h9a4 4 0 010 8h-2',
  redo: 'M13 5l4 4-4 4M17 9H8a4 4 0 000 8h2',
  play: 'M6 4l10 6-10 6z',
  pause: 'M6 4v12M14 4v12',
  prev: 'M13 4l-6 6 6 6',
  next: 'M7 4l6 6-6 6',
  first: 'M5 4v12M15 4l-6 6 6 6',
  last: 'M15 4v12M5 4l6 6-6 6',
  loop: 'M4 9V8a3 3 0 013-3h9l-2-2M16 11v1a3 3 0 01-3 3H4l2 2',
  onion: 'M10 3c-3 3-5 5-5 8a5 5 0 0010 0c0-3-2-5-5-8z',
  eye: 'M2 10s3-5 8-5 8 5 8 5-3 5-8 5-8-5-8-5zM10 8a2 2 0 100 4 2 2 0 000-4z',
  lock: 'M5 9h10v8H5zM7 9V6a3 3 0 016 0v3',
  plus: 'M10 4v12M4 10h12',
  copy: 'M7 7h9v9H7zM4 13V4h9',
  trash: 'M4 6h12M8 6V4h4v2M6 6l1 10h6l1-10',
  open: 'M3 6h5l2 2h7v8H3z',
  save: 'M4 4h10l2 2v10H4zM7 4v4h6V4M7 16v-5h6v5',
  file: 'M5 3h7l3 3v11H5zM12 3v3h3',
  help: 'M7.5 7.5a2.5 2.5 0 115 0c0 2-2.5 2-2.5 4M10 15v.5',
  fit: 'M3 7V3h4M13 3h4v4M17 13v4h-4M7 17H3v-4',
  image: 'M3 4h14v12H3zM3 13l4-4 4 4 2-2 4 4',
} as const;
