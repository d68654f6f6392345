import { spawnSync } from 'node:child_process';
import { mkdtempSync, readdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { CliError } from './verb.ts';
import { writeFileAtomic } from './writeOutput.ts';

const dir = mkdtempSync(join(tmpdir(), 'flipbook3d-write-'));
afterAll(() => rmSync(dir, { recursive: true, force: true }));
const entries = () => readdirSync(dir).sort();

describe('writeFileAtomic', () => {
  it('writes every chunk in order and replaces an existing file', async () => {
    const out = join(dir, 'a.json');
    writeFileSync(out, 'old');
    await writeFileAtomic(out, ['{"a":', '[1,2]', '}']);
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
    await expect(writeFileAtomic(out, failing())).rejects.toThrow('solver exploded');
    expect(readFileSync(out, 'utf8')).toBe('keep');
    expect(entries()).toEqual(['a.json', 'b.json']);
  });

  it('reports a missing folder as a plain sentence with exit status 1', async () => {
    const out = join(dir, 'missing', 'c.json');
    const failure = await writeFileAtomic(out, ['x']).catch((e: unknown) => e);
    expect(failure).toBeInstanceOf(CliError);
    expect(failure).toMatchObject({ message: `cannot write ${out}: no such file or directory`, exitCode: 1 });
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
