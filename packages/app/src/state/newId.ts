/** A short random id (10 base-36 characters, about 51 bits) for frames and strokes. */
export function newId(): string {
  const bytes = crypto.getRandomValues(new Uint8Array(8));
  let s = '';
  for (const b of bytes) s += (b % 36).toString(36);
  return s + Date.now().toString(36).slice(-2);
}
