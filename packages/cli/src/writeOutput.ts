import { randomBytes } from 'node:crypto';
import { once } from 'node:events';
import { rmSync } from 'node:fs';
import { open, rename, rm } from 'node:fs/promises';
import { basename, dirname, join } from 'node:path';
import { systemReason } from './readInput.ts';
import { CliError, EXIT_FAILURE } from './verb.ts';

/**
 * Writes chunks (text as UTF-8, or bytes) to `path` atomically: into a temporary file beside it, flushed to disk, then
 * renamed over `path`. On any failure, including Ctrl-C during the write, the temporary file is
 * removed, so `path` is either untouched or complete.
 */
export async function writeFileAtomic(path: string, chunks: Iterable<string | Uint8Array>): Promise<void> {
  const temp = join(dirname(path), `.${basename(path)}.${process.pid}.${randomBytes(4).toString('hex')}.tmp`);
  let file;
  try {
    file = await open(temp, 'wx');
  } catch (e) {
    throw new CliError(`cannot write ${path}: ${systemReason(e)}`, EXIT_FAILURE);
  }
  // Synchronous, so the process cannot go on to rename the file after the signal.
  const interrupted = (signal: NodeJS.Signals) => {
    rmSync(temp, { force: true });
    process.exit(128 + (signal === 'SIGINT' ? 2 : 15));
  };
  process.once('SIGINT', interrupted);
  process.once('SIGTERM', interrupted);
  try {
    for (const chunk of chunks) await (typeof chunk === 'string' ? file.write(chunk) : file.write(chunk));
    await file.sync();
    await file.close();
    file = undefined;
    await rename(temp, path);
  } catch (e) {
    await file?.close().catch(() => undefined);
    await rm(temp, { force: true });
    // A chunk that failed to generate is a bug (exit 1 with its stack); a failed write is reported plainly.
    if ((e as NodeJS.ErrnoException).syscall) throw new CliError(`cannot write ${path}: ${systemReason(e)}`, EXIT_FAILURE);
    throw e;
  } finally {
    process.off('SIGINT', interrupted);
    process.off('SIGTERM', interrupted);
  }
}

/** Writes chunks to standard output, waiting whenever the reader is slower than we are. */
export async function writeStdout(chunks: Iterable<string>): Promise<void> {
  const out = process.stdout;
  // Errors on a pipe arrive as events, possibly after write() has returned true.
  let failure: Error | undefined;
  const onError = (e: Error) => {
    failure ??= e;
  };
  // It stays attached: an 'error' arriving after the last write must not crash the process as unhandled.
  out.on('error', onError);
  for (const chunk of chunks) {
    if (failure) break;
    // once() rejects if 'error' comes instead of 'drain'; onError has recorded it.
    if (!out.write(chunk)) await once(out, 'drain').catch(() => undefined);
  }
  if (!failure) {
    await new Promise<void>((done) =>
      out.write('', (e) => {
        if (e) onError(e);
        done();
      }),
    );
  }
  if (failure) {
    const reason = (failure as NodeJS.ErrnoException).code === 'EPIPE' ? 'the reader closed the pipe' : systemReason(failure);
    throw new CliError(`cannot write standard output: ${reason}`, EXIT_FAILURE);
  }
}
