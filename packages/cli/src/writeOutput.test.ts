import { execFileSync, spawn, spawnSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, symlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { CliError } from './verb.ts';
import { checkOutputs, writeOutputs } from './writeOutput.ts';

const dir = mkdtempSync(join(tmpdir(), 'flipbook3d-write-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const entries = () => readdirSync(dir).sort();

describe('writeOutputs', () => {
  it('writes every chunk in order and replaces an existing file', async () => {
    const out = join(dir, 'a.json');
    writeFileSync(out, 'old');
    await writeOutputs([{ path: out, chunks: ['{"a":', '[1,2]', '}'] }], []);
    expect(readFileSync(out, 'utf8')).toBe('{"a":[1,2]}');
    expect(entries()).toEqual(['a.json']);
  });

  it('leaves the old file and no temporary file when producing a chunk fails', async () => {
    const out = join(dir, 'b.json');
    writeFileSync(out, 'keep');
    function* failing(): Generator<string> {
      yield 'half a file';
      throw new Error('solver exploded');
    }
    await expect(writeOutputs([{ path: out, chunks: failing() }], [])).rejects.toThrow('solver exploded');
    expect(readFileSync(out, 'utf8')).toBe('keep');
    expect(entries()).toEqual(['a.json', 'b.json']);
  });

  it('reports a missing folder as a plain sentence with exit status 1', async () => {
    const out = join(dir, 'missing', 'c.json');
    const failure = await writeOutputs([{ path: out, chunks: ['x'] }], []).catch((e: unknown) => e);
    expect(failure).toBeInstanceOf(CliError);
    expect(failure).toMatchObject({ message: `cannot write ${out}: no such file or directory`, exitCode: 1 });
  });

  it('leaves every output as it was when one of them cannot be written, and renames none before all are written', async () => {
    const poses = join(dir, 'poses.json');
    writeFileSync(poses, 'old poses');
    const failure = await writeOutputs([{ path: poses, chunks: ['new poses'] }, { path: join(dir, 'missing', 'check.json'), chunks: ['[]'] }], []).catch((e: unknown) => e);
    expect(failure).toMatchObject({ exitCode: 1 });
    expect(readFileSync(poses, 'utf8')).toBe('old poses');
    expect(entries().filter((n) => n.endsWith('.tmp'))).toEqual([]);
  });

  it('leaves every output as it was when a later one is a directory, whose rename alone would fail', async () => {
    // It used to: the poses were renamed into place, then the directory's rename failed.
    const poses = join(dir, 'poses2.json');
    writeFileSync(poses, 'old poses');
    const folder = join(dir, 'check-folder');
    mkdirSync(folder);
    const failure = await writeOutputs([{ path: poses, chunks: ['new poses'] }, { path: folder, chunks: ['[]'] }], []).catch((e: unknown) => e);
    expect(failure).toBeInstanceOf(CliError);
    expect(failure).toMatchObject({ message: `cannot write ${folder}: is a directory`, exitCode: 1 });
    expect(readFileSync(poses, 'utf8')).toBe('old poses');
    expect(readdirSync(folder)).toEqual([]);
    expect(entries().filter((n) => n.endsWith('.tmp'))).toEqual([]);
  });

  it('checks outputs without writing them: a directory, a missing folder and a file taken for a folder, each named', async () => {
    const file = join(dir, 'plain.txt');
    writeFileSync(file, 'plain');
    for (const [path, reason] of [
      [dir, 'is a directory'],
      [join(dir, 'nowhere', 'out.json'), 'no such file or directory'],
      [join(file, 'out.json'), 'a parent is not a directory'],
    ] as const) {
      expect(await checkOutputs(['-', path], []).catch((e: unknown) => e)).toMatchObject({ message: `cannot write ${path}: ${reason}`, exitCode: 1 });
    }
    expect(await checkOutputs(['-', join(dir, 'new.json'), '/dev/null'], [])).toEqual(['stdout', 'file', 'special']);
    expect(entries()).not.toContain('new.json');
  });

  it('refuses, before writing anything, an output that is an input (by any name) or two outputs to one file', async () => {
    const input = join(dir, 'scene.flipbook3d');
    writeFileSync(input, 'the project');
    const other = join(dir, 'other.json');
    writeFileSync(other, 'other');
    mkdirSync(join(dir, 'sub'));
    for (const [outputs, message] of [
      [[{ path: `${dir}/./scene.flipbook3d`, chunks: ['glTF'] }], 'that is the input file'],
      [[{ path: other, chunks: ['a'] }, { path: `${dir}/sub/../other.json`, chunks: ['b'] }], `the same file as ${other} for two outputs`],
      [[{ path: '-', chunks: ['a'] }, { path: '-', chunks: ['b'] }], '-: given for two outputs'],
    ] as const) {
      const failure = await writeOutputs([...outputs], [input, '-']).catch((e: unknown) => e);
      expect(failure).toBeInstanceOf(CliError);
      expect(failure).toMatchObject({ exitCode: 2 });
      expect((failure as Error).message).toContain(message);
    }
    expect(readFileSync(input, 'utf8')).toBe('the project');
    expect(readFileSync(other, 'utf8')).toBe('other');
  });

  it('takes one character device for several outputs, /dev/null by any name, as it takes two discarded outputs', async () => {
    const link = join(dir, 'null-link');
    symlinkSync('/dev/null', link);
    await writeOutputs([{ path: '/dev/null', chunks: ['poses'] }, { path: link, chunks: ['flips to check'] }, { path: '/dev/null', chunks: ['project'] }], []);
    expect(statSync('/dev/null').isCharacterDevice()).toBe(true);
    expect(await checkOutputs(['/dev/null', '/dev/null'], [])).toEqual(['special', 'special']);
  });

  it('writes into a device or a named pipe rather than replacing it with a file', async () => {
    await writeOutputs([{ path: '/dev/null', chunks: ['discarded'] }], []);
    expect(statSync('/dev/null').isCharacterDevice()).toBe(true);
    const fifo = join(dir, 'pipe');
    execFileSync('mkfifo', [fifo]);
    const reader = spawn('cat', [fifo]);
    let read = '';
    reader.stdout.on('data', (d: Buffer) => (read += d.toString()));
    const closed = new Promise((done) => reader.on('close', done));
    await writeOutputs([{ path: fifo, chunks: ['through ', 'the pipe'] }], []);
    await closed;
    expect(read).toBe('through the pipe');
    expect(statSync(fifo).isFIFO()).toBe(true);
    rmSync(fifo);
  });

  it('removes the temporary file and writes nothing when interrupted with Ctrl-C', () => {
    const out = join(dir, 'interrupted.json');
    const script = fileURLToPath(new URL('../test/fixtures/interruptedWrite.ts', import.meta.url));
    const r = spawnSync(process.execPath, ['--import', 'tsx', script, out], { encoding: 'utf8' });
    expect(r.status).toBe(130);
    expect(entries()).not.toContain('interrupted.json');
    expect(entries().filter((n) => n.endsWith('.tmp'))).toEqual([]);
  });
});
