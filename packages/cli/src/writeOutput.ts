import { randomBytes } from 'node:crypto';
import { once } from 'node:events';
import { rmSync, Stats } from 'node:fs';
import { open, rename, stat } from 'node:fs/promises';
import { basename, dirname, join, resolve } from 'node:path';
import { systemReason } from './readInput.ts';
import { CliError, EXIT_FAILURE } from './verb.ts';

/** One file a verb writes: where (`-`: standard output), and its content as chunks (text as UTF-8, or bytes). */
export interface Output {
  path: string;
  chunks: Iterable<string | Uint8Array>;
}

/**
 * Writes a verb's outputs so that each is complete or untouched. A regular file goes through a
 * temporary file beside it; every output is written and flushed before any is renamed into place,
 * so a failure anywhere, including Ctrl-C, removes the temporary files and leaves every output as
 * it was. `-` is standard output. A device, FIFO or socket (`/dev/null`, a named pipe) is written
 * straight into: renaming over it would replace it with a file. Refused before anything is
 * written, as {@link checkOutputs} refuses them.
 */
export async function writeOutputs(outputs: Output[], inputs: string[]): Promise<void> {
  const kinds = await checkOutputs(outputs.map((o) => o.path), inputs);
  const temps: { temp: string; path: string }[] = [];
  const removeTemps = () => {
    for (const { temp } of temps) rmSync(temp, { force: true });
  };
  // Synchronous, so the process cannot go on to rename a file after the signal.
  const interrupted = (signal: NodeJS.Signals) => {
    removeTemps();
    process.exit(128 + (signal === 'SIGINT' ? 2 : 15));
  };
  process.once('SIGINT', interrupted);
  process.once('SIGTERM', interrupted);
  try {
    for (const [i, { path, chunks }] of outputs.entries()) {
      if (kinds[i] !== 'file') continue;
      const temp = join(dirname(path), `.${basename(path)}.${process.pid}.${randomBytes(4).toString('hex')}.tmp`);
      await writeChunks(path, temp, 'wx', chunks, () => temps.push({ temp, path }));
    }
    for (const [i, { path, chunks }] of outputs.entries()) {
      if (kinds[i] === 'stdout') await writeStdout(chunks);
      else if (kinds[i] === 'special') await writeChunks(path, path, 'w', chunks, () => undefined);
    }
    for (const { temp, path } of temps) {
      try {
        await rename(temp, path);
      } catch (e) {
        throw new CliError(`cannot write ${path}: ${systemReason(e)}`, EXIT_FAILURE);
      }
    }
    temps.length = 0;
  } finally {
    removeTemps();
    process.off('SIGINT', interrupted);
    process.off('SIGTERM', interrupted);
  }
}

/**
 * Refuses outputs {@link writeOutputs} cannot write whole: with exit status 2 an output that is
 * one of the `inputs` (it would destroy it) or two outputs to one file (a character device such
 * as `/dev/null` may take several: each is written into in turn, and nothing is replaced); with exit status 1 a
 * directory (its rename fails, and only after the outputs renamed before it are in place) or a
 * file whose folder is missing. A verb whose work takes a while calls it first as well, so a
 * mistyped `-o` costs no solve; the writing checks again. Returns each output's kind.
 */
export async function checkOutputs(paths: string[], inputs: string[]): Promise<Kind[]> {
  const targets = await Promise.all(paths.map(targetOf));
  refuseClashes(paths, targets, await Promise.all(inputs.filter((p) => p !== '-').map(targetOf)));
  for (const [i, path] of paths.entries()) {
    if (targets[i].kind === 'directory') throw new CliError(`cannot write ${path}: is a directory`, EXIT_FAILURE);
    if (targets[i].kind !== 'file') continue;
    const folder = await stat(dirname(path)).catch((e: unknown) => e);
    if (!(folder instanceof Stats)) throw new CliError(`cannot write ${path}: ${systemReason(folder)}`, EXIT_FAILURE);
    if (!folder.isDirectory()) throw new CliError(`cannot write ${path}: a parent is not a directory`, EXIT_FAILURE);
  }
  return targets.map((t) => t.kind);
}

/** Where an output goes: standard output, a regular file (or none yet), a directory, or a device, FIFO or socket. */
type Kind = 'stdout' | 'file' | 'directory' | 'special';

/**
 * What `path` names now: standard output (`-`), a regular file or nothing yet ('file'), a
 * directory, or a device, FIFO or socket ('special'; `characterDevice` for one like `/dev/null`);
 * and what identifies it, so two names of one file (a link, a `..`) compare equal: its device and
 * inode where it exists, else its absolute path.
 */
async function targetOf(path: string): Promise<{ kind: Kind; id: string; characterDevice: boolean }> {
  if (path === '-') return { kind: 'stdout', id: '-', characterDevice: false };
  const st = await stat(path).catch(() => null);
  const kind = !st || st.isFile() ? 'file' : st.isDirectory() ? 'directory' : 'special';
  return { kind, id: st ? `${st.dev}:${st.ino}` : resolve(path), characterDevice: st?.isCharacterDevice() ?? false };
}

/**
 * Refuses an output that is one of the inputs, or two outputs to one file (exit status 2);
 * standard output twice is a clash too. A character device twice is not: `-o /dev/null
 * --flips-to-check /dev/null` discards both. A FIFO twice still is, as its reader would take
 * the first writer's close for the end.
 */
function refuseClashes(paths: string[], targets: { id: string; characterDevice: boolean }[], inputs: { id: string }[]): void {
  const seen = new Map<string, string>();
  paths.forEach((path, i) => {
    const { id, characterDevice } = targets[i];
    if (inputs.some((input) => input.id === id)) throw new CliError(`${path}: that is the input file; writing it would destroy it (choose another output)`);
    if (characterDevice) return;
    const twice = seen.get(id);
    if (twice !== undefined) throw new CliError(`${path}: ${twice === path ? 'given' : `the same file as ${twice}`} for two outputs`);
    seen.set(id, path);
  });
}

/** Writes chunks into `target` (opened with `flags`), flushed, reporting a failed write as a plain sentence about `path`. */
async function writeChunks(path: string, target: string, flags: 'wx' | 'w', chunks: Iterable<string | Uint8Array>, opened: () => void): Promise<void> {
  let file;
  try {
    file = await open(target, flags);
  } catch (e) {
    throw new CliError(`cannot write ${path}: ${systemReason(e)}`, EXIT_FAILURE);
  }
  opened();
  try {
    for (const chunk of chunks) await (typeof chunk === 'string' ? file.write(chunk) : file.write(chunk));
    // A device or pipe need not support flushing to disk.
    if (flags === 'wx') await file.sync();
    await file.close();
  } catch (e) {
    await file.close().catch(() => undefined);
    // A chunk that failed to generate is a bug (exit 1 with its stack); a failed write is reported plainly.
    if ((e as NodeJS.ErrnoException).syscall) throw new CliError(`cannot write ${path}: ${systemReason(e)}`, EXIT_FAILURE);
    throw e;
  }
}

/** Writes chunks to standard output, waiting whenever the reader is slower than we are. */
export async function writeStdout(chunks: Iterable<string | Uint8Array>): Promise<void> {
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
