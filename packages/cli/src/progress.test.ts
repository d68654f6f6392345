import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { progressReporter } from './progress.ts';

let lines: string[];
beforeEach(() => {
  vi.useFakeTimers({ now: 0 });
  lines = [];
  vi.spyOn(process.stderr, 'write').mockImplementation((text) => (lines.push(String(text)), true));
});
afterEach(() => {
  vi.useRealTimers();
  vi.restoreAllMocks();
});

/** Reports 0..total, a call each `msPerCall` of (fake) time, the way a solve would. */
function drive(report: (done: number, total: number) => void, total: number, msPerCall: number) {
  for (let done = 1; done <= total; done++) {
    vi.advanceTimersByTime(msPerCall);
    report(done, total);
  }
}

describe('progressReporter', () => {
  it('prints nothing for a run shorter than its interval, not even the end', () => {
    drive(progressReporter('lift'), 100, 5);
    expect(lines).toEqual([]);
  });

  it('ends a long run on the total, once, although the last throttled line fell short of it', () => {
    const report = progressReporter('lift');
    drive(report, 12000, 0.85);
    report(12000, 12000);
    expect(lines.slice(0, 2)).toEqual(['lift: 1177/12000 frames\n', 'lift: 2353/12000 frames\n']);
    expect(lines.at(-2)).not.toBe('lift: 12000/12000 frames\n');
    expect(lines.at(-1)).toBe('lift: 12000/12000 frames\n');
    expect(lines.filter((l) => l === 'lift: 12000/12000 frames\n')).toHaveLength(1);
  });
});
