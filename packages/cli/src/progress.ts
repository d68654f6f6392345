/**
 * A progress callback that prints `label: done/total frames` to standard error at most once per
 * `everyMs`, and only for runs long enough to need it (nothing in the first `everyMs`). A run that
 * printed anything ends on `total/total`, so the count never stops short of the end.
 */
export function progressReporter(label: string, everyMs = 1000): (done: number, total: number) => void {
  let last = Date.now();
  let shown = false;
  let ended = false;
  return (done, total) => {
    if (ended) return;
    const now = Date.now();
    if (done >= total) {
      ended = true;
      if (shown) process.stderr.write(`${label}: ${total}/${total} frames\n`);
      return;
    }
    if (now - last < everyMs) return;
    last = now;
    shown = true;
    process.stderr.write(`${label}: ${done}/${total} frames\n`);
  };
}
