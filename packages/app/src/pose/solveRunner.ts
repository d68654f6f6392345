import type { SolveProgress, SolveReply, SolveRequest } from './solveWorker.ts';

/** How a run ends: the worker's reply, or why there is none. */
export type SolveOutcome = SolveReply | { ok: false; message: string; cancelled: true };

/**
 * Sequence solves in a worker, one at a time. The worker is kept between solves: a new one loads
 * the core again, which on the demo took each solve 0.34–0.44 s against 15–22 ms in a kept one. A
 * failure or a cancel ends it (cancelling is terminating: the solve cannot be interrupted from
 * outside), and the next run starts a new one.
 */
export class SolveRunner {
  private worker: Worker | null = null;
  private stop: (() => void) | null = null;

  /** Whether a run is under way. */
  get running(): boolean {
    return this.stop !== null;
  }

  /**
   * Solves `request`, reporting progress as a fraction of the work (monotone, 1 at the end);
   * resolves with the worker's reply, or a failure. One run at a time: see {@link running}.
   */
  run(request: SolveRequest, onProgress: (fraction: number) => void): Promise<SolveOutcome> {
    if (this.stop) throw new Error('SolveRunner: a solve is already running');
    const worker = (this.worker ??= new Worker(new URL('./solveWorker.ts', import.meta.url), { type: 'module' }));
    return new Promise((resolve) => {
      const end = (outcome: SolveOutcome) => {
        worker.onmessage = worker.onerror = null;
        this.stop = null;
        if (!outcome.ok) {
          worker.terminate();
          if (this.worker === worker) this.worker = null;
        }
        resolve(outcome);
      };
      this.stop = () => end({ ok: false, message: 'Sequence solve cancelled; nothing changed.', cancelled: true });
      worker.onerror = (e) => end({ ok: false, message: `The sequence solve failed: ${e.message}` });
      worker.onmessage = (e: MessageEvent<SolveReply | SolveProgress>) => {
        if ('progress' in e.data) {
          const { done, total } = e.data.progress;
          onProgress(total > 0 ? done / total : 1);
          return;
        }
        const reply = e.data;
        end(reply.ok ? reply : { ok: false, message: `The sequence solve failed: ${reply.message}` });
      };
      worker.postMessage(request);
    });
  }

  /** Stops the run under way, if any: it resolves as cancelled. */
  cancel(): void {
    this.stop?.();
  }
}
