/**
 * The k-th smallest of `values` (k from 0), in expected linear time: a quickselect that leaves
 * `values` partly reordered — everything before index k is at most the result, everything after
 * it at least. For medians of long series, where a full sort is most of the cost. Values must not
 * be NaN; throws if k is not an index of `values`.
 */
export function selectKth(values: Float64Array, k: number): number {
  if (!(Number.isInteger(k) && k >= 0 && k < values.length)) throw new Error(`selectKth: k ${k} is not an index (length ${values.length})`);
  let lo = 0;
  let hi = values.length - 1;
  while (lo < hi) {
    // Median of three as the pivot: sorted and reversed runs (common in motion data) stay linear.
    const a = values[lo];
    const b = values[(lo + hi) >> 1];
    const c = values[hi];
    const pivot = a < b ? (b < c ? b : a < c ? c : a) : a < c ? a : b < c ? c : b;
    let i = lo;
    let j = hi;
    while (i <= j) {
      while (values[i] < pivot) i++;
      while (pivot < values[j]) j--;
      if (i <= j) {
        const v = values[i];
        values[i] = values[j];
        values[j] = v;
        i++;
        j--;
      }
    }
    // Now values[lo..j] ≤ pivot ≤ values[i..hi], and whatever lies between equals the pivot.
    if (k <= j) hi = j;
    else if (k >= i) lo = i;
    else return values[k];
  }
  return values[k];
}
