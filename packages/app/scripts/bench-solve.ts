/// <reference types="node" />
/**
 * Benchmarks the app's sequence solve on the demo (its 19 posed drawings): from the call to the
 * poses applied, the first solve (which starts the solver's worker), later whole solves, and a
 * flip carried through after a solve (the re-solve reusing the last one, see PoseWorkspace).
 * Run: `npm run bench:solve -w @flipbook3d/app` (needs /usr/bin/chromium).
 */
import { loadavg } from 'node:os';
import { openApp, settle, startApp } from '../test/browser.ts';

const ROUNDS = 8;
const h = await startApp();
try {
  await openApp(h);
  await h.page.evaluate(() => {
    const a = window.__flipbook3d!.app;
    a.session.set({ frame: 9 });
    a.pose.setEnabled(true);
  });
  await settle(h.page);
  const times = await h.page.evaluate(async (rounds) => {
    const { pose, store } = window.__flipbook3d!.app;
    const out = { first: 0, whole: [] as number[], carry: [] as number[] };
    const skeleton = store.document.scene.skeleton;
    for (let round = 0; round <= rounds; round++) {
      // A new skeleton object stands for an edited one: the solve after it is a whole one.
      store.replace({ ...store.document, scene: { ...store.document.scene, skeleton: { ...skeleton } } }, 'bench');
      let t0 = performance.now();
      await pose.solveSequence();
      if (round === 0) out.first = performance.now() - t0;
      else out.whole.push(performance.now() - t0);
      pose.state = { ...pose.state, segment: round % 6, point: null };
      const solves = pose.solves;
      t0 = performance.now();
      pose.flipSelected();
      // A limb in the picture plane here has no other side to carry: no solve starts.
      if (!(pose as unknown as { solver: { running: boolean } }).solver.running) continue;
      while (pose.solves === solves) await new Promise((r) => setTimeout(r, 0));
      if (round > 0) out.carry.push(performance.now() - t0);
    }
    return out;
  }, ROUNDS);
  const median = (a: number[]) => a.slice().sort((x, y) => x - y)[Math.floor(a.length / 2)];
  console.log(`sequence solve in the app, the demo's 19 drawings (load average ${loadavg().map((l) => l.toFixed(1)).join(' ')}):`);
  console.log(`  first solve (starts the worker) ${times.first.toFixed(0)} ms`);
  console.log(`  whole solves: median ${median(times.whole).toFixed(0)} ms (${Math.min(...times.whole).toFixed(0)}–${Math.max(...times.whole).toFixed(0)}) over ${ROUNDS}`);
  console.log(`  a flip carried through: median ${median(times.carry).toFixed(0)} ms (${Math.min(...times.carry).toFixed(0)}–${Math.max(...times.carry).toFixed(0)})`);
} finally {
  await h.close();
}
