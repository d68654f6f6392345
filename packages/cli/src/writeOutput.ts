import { randomBytes } from 'node:crypto';
import { once } from 'node:events';
import { open, rename, rm } from 'node:fs/promises';
import { basename, dirname, join } from 'node:path';
import { systemReason } from './readInput.ts';
import { CliError, EXIT_FAILURE } from './verb.ts';

/**
 * Writes chunks to `path` atomically: into a temporary file beside it, flushed to disk, then
 * renamed over `path`. On any failure, including Ctrl-C during the write, the temporary file is
 * removed, so `path` is either untouched or complete.
 */
export async function writeFileAtomic(path: string, chunks: Iterable<string>): Promise<void> {
  const temp = join(dirname(path), `.${basename(path)}.${process.pid}.${randomBytes(4).toString('hex')}.tmp`);
  let file;
  try {
    file = await open(temp, 'wx');
  } catch (e) {
    throw new CliError(`cannot write ${path}: ${systemReason(e)}`, EXIT_FAILURE);
  }
  const interrupted = (signal: NodeJS.Signals) => {
    void rm(temp, { force: true }).finally(() => process.exit(128 + (signal === 'SIGINT' ? 2 : 15)));
  };
  process.once('SIGINT', interrupted);
  process.once('SIGTERM', interrupted);
  try {
    for (const chunk of chunks) await file.write(chunk);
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
  let failure: Error | undefined;
  const onError = (e: Error) => {
    failure = e;
  };
  out.on('error', onError);
  try {
    for (const chunk of chunks) {
      if (failure) break;
      if (!out.write(chunk)) await Promise.race([once(out, 'drain'), once(out, 'error')]);
    }
    if (!failure) await new Promise<void>((done) => out.write('', () => done()));
  } finally {
    out.off('error', onError);
  }
  if (failure) {
    const reason = (failure as NodeJS.ErrnoException).code === 'EPIPE' ? 'the reader closed the pipe' : systemReason(failure);
    throw new CliError(`cannot write standard output: ${reason}`, EXIT_FAILURE);
  }
}
