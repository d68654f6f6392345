/** Sorted 0-based frame indices as 1-based runs, for messages: `[3, 4, 5, 9]` → "4–6, 10". */
export function frameRanges(frames: readonly number[]): string {
  const runs: string[] = [];
  for (let i = 0; i < frames.length; ) {
    let j = i;
    while (j + 1 < frames.length && frames[j + 1] <= frames[j] + 1) j++;
    runs.push(i === j ? `${frames[i] + 1}` : `${frames[i] + 1}–${frames[j] + 1}`);
    i = j + 1;
  }
  return runs.join(', ');
}
