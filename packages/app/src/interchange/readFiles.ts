/** Largest file an importer reads, in bytes: bigger ones are refused before reading. */
export const MAX_IMPORT_BYTES = 256 * 1024 * 1024;

/** Reads files as text, refusing (with a sentence naming it) any file over `maxBytes`. */
export async function readTextFiles(files: readonly File[], maxBytes = MAX_IMPORT_BYTES): Promise<{ name: string; text: string }[]> {
  for (const f of files) {
    if (f.size > maxBytes) throw new Error(`"${f.name}" is ${(f.size / 1024 / 1024).toFixed(0)} MB, more than the limit of ${(maxBytes / 1024 / 1024).toFixed(0)} MB.`);
  }
  return Promise.all(files.map(async (f) => ({ name: f.webkitRelativePath || f.name, text: await f.text() })));
}
