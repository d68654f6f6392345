import { readFile } from 'node:fs/promises';
import { CliError } from './verb.ts';

/** Reads a UTF-8 input file, or all of standard input for `-`; an unreadable path is the user's error. */
export async function readInput(path: string): Promise<string> {
  if (path === '-') {
    const parts: Buffer[] = [];
    for await (const part of process.stdin) parts.push(part as Buffer);
    return Buffer.concat(parts).toString('utf8');
  }
  try {
    return await readFile(path, 'utf8');
  } catch (e) {
    throw new CliError(`cannot read ${path}: ${systemReason(e)}`);
  }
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
