/**
 * A progress callback that prints `label: done/total frames` to standard error at most once per
 * `everyMs`, and only for runs long enough to need it (nothing in the first `everyMs`).
 */
export function progressReporter(label: string, everyMs = 1000): (done: number, total: number) => void {
  let last = Date.now();
  return (done, total) => {
    const now = Date.now();
    if (now - last < everyMs || done >= total) return;
    last = now;
    process.stderr.write(`${label}: ${done}/${total} frames\n`);
  };
}
