import { readFile } from 'node:fs/promises';
import { CliError } from './verb.ts';

/**
 * Reads a UTF-8 input file, or all of standard input for `-`; an unreadable path is the user's
 * error, and so is UTF-16 text, which Windows PowerShell's `>` writes: read as UTF-8 it would be
 * reported as a character nobody typed.
 */
export async function readInput(path: string): Promise<string> {
  let bytes: Buffer;
  if (path === '-') {
    const parts: Buffer[] = [];
    for await (const part of process.stdin) parts.push(part as Buffer);
    bytes = Buffer.concat(parts);
  } else {
    try {
      bytes = await readFile(path);
    } catch (e) {
      throw new CliError(`cannot read ${path}: ${systemReason(e)}`);
    }
  }
  if ((bytes[0] === 0xff && bytes[1] === 0xfe) || (bytes[0] === 0xfe && bytes[1] === 0xff)) {
    throw new CliError(`${path === '-' ? 'standard input' : path}: the text is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8`);
  }
  return bytes.toString('utf8');
}

/** A short reason for a failed file operation: `no such file or directory`, not a stack trace. */
export function systemReason(e: unknown): string {
  const err = e as NodeJS.ErrnoException;
  if (err && typeof err.code === 'string') {
    const known: Record<string, string> = {
      ENOENT: 'no such file or directory',
      EACCES: 'permission denied',
      EISDIR: 'is a directory',
      ENOTDIR: 'a parent is not a directory',
      ENOSPC: 'no space left on the device',
      EROFS: 'read-only file system',
    };
    return known[err.code] ?? `${err.code}`;
  }
  return e instanceof Error ? e.message : String(e);
}
