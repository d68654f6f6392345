import { spawn } from 'node:child_process';
import { fileURLToPath } from 'node:url';

/** The real `flipbook3d` entry point, and the repository root the tests run it from. */
export const BIN = fileURLToPath(new URL('../bin/flipbook3d.js', import.meta.url));
export const REPO = fileURLToPath(new URL('../../../', import.meta.url));

export interface Run {
  code: number | null;
  stdout: string;
  stderr: string;
}

/** Runs the real CLI as a user would: a separate node process on the bin shim. */
export function run(args: string[], options: { stdin?: string | Uint8Array; command?: string[] } = {}): Promise<Run> {
  const [cmd, ...pre] = options.command ?? [process.execPath, BIN];
  const child = spawn(cmd, [...pre, ...args], { cwd: REPO, stdio: ['pipe', 'pipe', 'pipe'] });
  const out: Buffer[] = [];
  const err: Buffer[] = [];
  child.stdout.on('data', (b: Buffer) => out.push(b));
  child.stderr.on('data', (b: Buffer) => err.push(b));
  child.stdin.end(options.stdin ?? '');
  return new Promise((resolve, reject) => {
    child.on('error', reject);
    child.on('close', (code) => resolve({ code, stdout: Buffer.concat(out).toString('utf8'), stderr: Buffer.concat(err).toString('utf8') }));
  });
}
