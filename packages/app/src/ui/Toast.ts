import { h } from './dom.ts';

/** Short messages at the bottom of the window; errors stay until dismissed. */
export class Toast {
  readonly element = h('div', { class: 'toasts', role: 'status', 'aria-live': 'polite' });

  show(message: string, kind: 'info' | 'error' = 'info'): void {
    const close = h('button', { class: 'toast-close', 'aria-label': 'Dismiss', onclick: () => item.remove() }, '×');
    const item = h('div', { class: `toast ${kind}` }, h('span', { class: 'toast-text' }, message), close);
    this.element.append(item);
    while (this.element.children.length > 4) this.element.firstElementChild?.remove();
    if (kind === 'info') setTimeout(() => item.remove(), 3500);
  }
}
