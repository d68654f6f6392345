/**
 * How to factorise symmetric matrices of one sparsity pattern: the pivot order, where each entry
 * (and each entry the elimination fills in) is stored, and each pivot's column and updates, all
 * worked out once by {@link planElimination} for many {@link solvePlanned} calls.
 *
 * Values live in one array of `slots`: slot i is diagonal entry i, and `slotOf` gives the slot of
 * an off-diagonal entry (i, j), either way round.
 */
export interface EliminationPlan {
  size: number;
  slots: number;
  slotOf(i: number, j: number): number;
  /** Pivots in elimination order. */
  order: Int32Array;
  /** Pivot k's column (the rows still left that it touches): rows and slots [columnStart[k], columnStart[k + 1]). */
  columnStart: Int32Array;
  columnRow: Int32Array;
  columnSlot: Int32Array;
  /** Pivot k's Schur updates, value[target] −= value[a] · value[b] / pivot, in [updateStart[k], updateStart[k + 1]). */
  updateStart: Int32Array;
  updateTarget: Int32Array;
  updateA: Int32Array;
  updateB: Int32Array;
}

/**
 * The elimination plan of a symmetric pattern of `size` rows whose off-diagonal nonzeros are
 * `edges` (each pair once, either way round; repeats are fine), pivots in minimum-degree order
 * (fewest remaining neighbours first, the lower index on a tie).
 *
 * Why: the constraint systems of a point skeleton couple two rows only where they share a joint.
 * For a tree that pattern is chordal and minimum degree eliminates from the leaves in with no
 * fill, so a factorisation costs the sum over joints of their segment count squared instead of the
 * dense m³/3. Source: George & Liu, Computer Solution of Large Sparse Positive Definite Systems
 * (1981), ch. 5.
 */
export function planElimination(size: number, edges: Iterable<readonly [number, number]>): EliminationPlan {
  const slotIndex = new Map<number, number>();
  let slots = size;
  const slotOf = (i: number, j: number) => {
    if (i === j) return i;
    const key = i < j ? i * size + j : j * size + i;
    let slot = slotIndex.get(key);
    if (slot === undefined) slotIndex.set(key, (slot = slots++));
    return slot;
  };
  const neighbours = Array.from({ length: size }, () => new Set<number>());
  for (const [i, j] of edges) {
    if (i === j) continue;
    neighbours[i].add(j);
    neighbours[j].add(i);
    slotOf(i, j);
  }
  const done = new Uint8Array(size);
  const order = new Int32Array(size);
  const columnStart = new Int32Array(size + 1);
  const updateStart = new Int32Array(size + 1);
  const columnRow: number[] = [];
  const columnSlot: number[] = [];
  const updateTarget: number[] = [];
  const updateA: number[] = [];
  const updateB: number[] = [];
  for (let k = 0; k < size; k++) {
    let p = -1;
    for (let i = 0; i < size; i++) if (!done[i] && (p < 0 || neighbours[i].size < neighbours[p].size)) p = i;
    done[p] = 1;
    order[k] = p;
    const left = [...neighbours[p]];
    for (const i of left) neighbours[i].delete(p);
    for (const i of left) {
      columnRow.push(i);
      columnSlot.push(slotOf(i, p));
    }
    for (let a = 0; a < left.length; a++) {
      for (let b = a; b < left.length; b++) {
        const i = left[a];
        const j = left[b];
        if (i !== j && !neighbours[i].has(j)) {
          neighbours[i].add(j);
          neighbours[j].add(i);
        }
        updateTarget.push(slotOf(i, j));
        updateA.push(slotOf(i, p));
        updateB.push(slotOf(j, p));
      }
    }
    columnStart[k + 1] = columnRow.length;
    updateStart[k + 1] = updateTarget.length;
  }
  return {
    size,
    slots,
    slotOf,
    order,
    columnStart,
    columnRow: Int32Array.from(columnRow),
    columnSlot: Int32Array.from(columnSlot),
    updateStart,
    updateTarget: Int32Array.from(updateTarget),
    updateA: Int32Array.from(updateA),
    updateB: Int32Array.from(updateB),
  };
}

/**
 * Solves S x = b for a symmetric positive semi-definite S of `plan`'s pattern (`values` in its
 * slots, overwritten by the factor) by LDLᵀ elimination. A row whose pivot collapses to 1e-12 of
 * the largest diagonal or less (a redundant constraint: a rigid loop, a segment between two locked
 * joints moving in the lock plane) is taken as absent: its x is 0, not a blow-up, and it takes no
 * part in the rest.
 */
export function solvePlanned(plan: EliminationPlan, values: Float64Array, b: Float64Array): Float64Array {
  const { size, order, columnStart, columnRow, columnSlot, updateStart, updateTarget, updateA, updateB } = plan;
  let largest = 0;
  for (let i = 0; i < size; i++) largest = Math.max(largest, values[i]);
  const eps = 1e-12 * largest;
  const dropped = new Uint8Array(size);
  for (let k = 0; k < size; k++) {
    const p = order[k];
    const d = values[p];
    if (!(d > eps)) {
      dropped[p] = 1;
      continue;
    }
    for (let u = updateStart[k]; u < updateStart[k + 1]; u++) values[updateTarget[u]] -= (values[updateA[u]] * values[updateB[u]]) / d;
    for (let c = columnStart[k]; c < columnStart[k + 1]; c++) values[columnSlot[c]] /= d;
  }
  const x = Float64Array.from(b);
  for (let k = 0; k < size; k++) {
    const p = order[k];
    if (dropped[p]) continue;
    for (let c = columnStart[k]; c < columnStart[k + 1]; c++) x[columnRow[c]] -= values[columnSlot[c]] * x[p];
  }
  for (let p = 0; p < size; p++) x[p] = dropped[p] ? 0 : x[p] / values[p];
  for (let k = size - 1; k >= 0; k--) {
    const p = order[k];
    if (dropped[p]) continue;
    let v = x[p];
    for (let c = columnStart[k]; c < columnStart[k + 1]; c++) v -= values[columnSlot[c]] * x[columnRow[c]];
    x[p] = v;
  }
  return x;
}
