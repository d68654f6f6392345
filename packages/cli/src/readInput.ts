import { constants } from 'node:buffer';
import { readFile, stat } from 'node:fs/promises';
import { CliError } from './verb.ts';

const { MAX_STRING_LENGTH } = constants;

/** The most bytes an input may have, and how a refusal says what that is ("the limit of ..."). */
export interface InputLimit {
  bytes: number;
  says: string;
}

/** The longest string JavaScript can hold: a longer input cannot be parsed at all. */
const STRING_LIMIT: InputLimit = { bytes: MAX_STRING_LENGTH, says: `the ${MAX_STRING_LENGTH} a text input can hold` };

/**
 * Reads a UTF-8 input file, or all of standard input for `-`; an unreadable path is the user's
 * error, and so are an input longer than `limit` (by default the longest string JavaScript holds:
 * past it, it was an internal error with a stack) and UTF-16 text, which Windows PowerShell's `>`
 * writes: read as UTF-8 it would be reported as a character nobody typed.
 */
export async function readInput(path: string, limit: InputLimit = STRING_LIMIT): Promise<string> {
  const where = inputName(path);
  const tooLong = (bytes: number) => new CliError(`${where}: ${bytes} bytes, more than ${limit.says}`);
  let bytes: Buffer;
  if (path === '-') {
    const parts: Buffer[] = [];
    let total = 0;
    for await (const part of process.stdin) {
      total += (part as Buffer).length;
      if (total > limit.bytes) throw tooLong(total);
      parts.push(part as Buffer);
    }
    bytes = Buffer.concat(parts);
  } else {
    try {
      // Checked before reading: a file past the limit would be read whole first.
      const size = (await stat(path)).size;
      if (size > limit.bytes) throw tooLong(size);
      bytes = await readFile(path);
    } catch (e) {
      if (e instanceof CliError) throw e;
      throw new CliError(`cannot read ${path}: ${systemReason(e)}`);
    }
    // A named pipe's size says nothing.
    if (bytes.length > limit.bytes) throw tooLong(bytes.length);
  }
  return utf8Text(bytes, where);
}

/**
 * A file's bytes as UTF-8 text, refusing UTF-16 (see {@link readInput}), with or without its
 * byte-order mark, by `where` it came from.
 * A UTF-8 byte-order mark (Windows Notepad's "UTF-8 with BOM") is dropped, as a browser's decoder
 * drops it: JSON after one read as corrupt.
 */
function utf8Text(bytes: Buffer, where: string): string {
  if ((bytes[0] === 0xff && bytes[1] === 0xfe) || (bytes[0] === 0xfe && bytes[1] === 0xff)) {
    throw new CliError(`${where}: the text is UTF-16 (it starts with a UTF-16 byte-order mark); save it as UTF-8`);
  }
  // No text input holds a zero byte; UTF-16 without a mark has one beside every ASCII character.
  if (bytes.includes(0)) throw new CliError(`${where}: the text has zero bytes in it (UTF-16 without a byte-order mark, or not text at all); save it as UTF-8`);
  const bom = bytes[0] === 0xef && bytes[1] === 0xbb && bytes[2] === 0xbf;
  return bytes.toString('utf8', bom ? 3 : 0);
}

/** How messages name an input path: `-` is standard input. */
export function inputName(path: string): string {
  return path === '-' ? 'standard input' : path;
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
