import { h } from '../ui/dom.ts';

/** Starts a browser download of `data` as `fileName` (a Blob URL, so files of any size work). */
export function download(data: Uint8Array | string, fileName: string, mimeType: string): void {
  const blob = new Blob([data as BlobPart], { type: mimeType });
  const a = h('a', { href: URL.createObjectURL(blob), download: fileName });
  a.click();
  // Revoked later, not at once: the download reads the URL after click() returns.
  setTimeout(() => URL.revokeObjectURL(a.href), 60_000);
}

/** A file-name stem from a project name: `My jump!` → `My_jump`. */
export function fileStem(name: string): string {
  return name.replace(/[^\w.-]+/g, '_').replace(/^_+|_+$/g, '') || 'project';
}
