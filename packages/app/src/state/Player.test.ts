import { afterEach, beforeEach, describe, expect, it, vi } from 'vitest';
import { emptyFrame, insertFrame, newDocument, setHold, type ProjectDocument } from '@flipbook3d/core';
import { DocumentStore } from './DocumentStore.ts';
import { Player } from './Player.ts';
import { Session } from './Session.ts';

/** Four drawings held 1, 2, 1, 2 frames: 6 screen frames, at 12 fps. */
function project(): ProjectDocument {
  let doc = newDocument('a');
  for (const [i, id] of ['b', 'c', 'd'].entries()) doc = insertFrame(doc, i + 1, emptyFrame(id));
  doc = setHold(setHold(doc, 1, 2), 3, 2);
  return { ...doc, scene: { ...doc.scene, fps: 12 } };
}

function setup(loop: boolean) {
  const store = new DocumentStore(project());
  const session = new Session();
  session.set({ loop });
  return { store, session, player: new Player(store, session) };
}

beforeEach(() => {
  // Node has no animation frames; define them so the fake clock can take them over.
  globalThis.requestAnimationFrame ??= () => 0;
  globalThis.cancelAnimationFrame ??= () => undefined;
  vi.useFakeTimers({ toFake: ['setTimeout', 'clearTimeout', 'requestAnimationFrame', 'cancelAnimationFrame', 'performance'] });
});
afterEach(() => {
  vi.useRealTimers();
});

describe('Player', () => {
  it('plays through screen time, holding each drawing for its exposure', () => {
    const { session, player } = setup(true);
    player.play();
    const seen: number[] = [];
    // Sample every 1/12 s (one screen frame at 12 fps), a little after each frame boundary.
    vi.advanceTimersByTime(20);
    for (let i = 0; i < 8; i++) {
      seen.push(session.state.frame);
      vi.advanceTimersByTime(1000 / 12);
    }
    // Screen frames 0..5 show drawings 0,1,1,2,3,3, then the loop starts again.
    expect(seen).toEqual([0, 1, 1, 2, 3, 3, 0, 1]);
    player.stop();
    expect(session.state.playing).toBe(false);
  });

  it('tells its subscribers the continuous screen time on every display frame while playing, and null when it stops', () => {
    const { session, player } = setup(true);
    const seen: { time: number | null; frame: number }[] = [];
    player.subscribe((time) => seen.push({ time, frame: session.state.frame }));
    player.play();
    // 0.6 s at 12 fps: 7.2 screen frames, so the loop of 6 wraps once.
    vi.advanceTimersByTime(600);
    player.stop();
    const times = seen.slice(0, -1).map((s) => s.time!);
    expect(seen[seen.length - 1].time).toBeNull();
    expect(player.time).toBeNull();
    // Display frames (16 ms) are finer than screen frames (83 ms): most times fall between them.
    expect(times.length).toBeGreaterThan(30);
    expect(times.filter((t) => t % 1 > 0.05 && t % 1 < 0.95).length).toBeGreaterThan(times.length / 2);
    times.forEach((t, i) => {
      expect(t).toBeGreaterThanOrEqual(0);
      expect(t).toBeLessThan(6);
      // Rising, except once where the loop starts again; each a display frame (at most 16 ms) after the last.
      if (i) expect(((t - times[i - 1] + 6) % 6) * (1000 / 12)).toBeLessThanOrEqual(16.5);
    });
    expect(times.filter((t, i) => i && t < times[i - 1]).length).toBe(1);
    // The time is sent before the drawing changes; the session then shows the drawing on at that time.
    const drawingAt = (t: number) => [0, 1, 1, 2, 3, 3][Math.floor(t)];
    expect(seen.slice(1, -1).every((s, i) => s.frame === drawingAt(times[i]))).toBe(true);
  });

  it('stops on the last drawing when not looping', () => {
    const { session, player } = setup(false);
    player.play();
    vi.advanceTimersByTime(2000);
    expect(session.state.playing).toBe(false);
    expect(session.state.frame).toBe(3);
  });

  it('steps once at once when a flip key goes down, and scans only while it is held', () => {
    const { session, player } = setup(true);
    player.startScan(1);
    expect(session.state.frame).toBe(1);
    vi.advanceTimersByTime(200);
    expect(session.state.frame).toBe(1);
    player.stopScan();
    vi.advanceTimersByTime(1000);
    expect(session.state.frame).toBe(1);
  });

  it('scans backwards from the first drawing round to the last', () => {
    const { session, player } = setup(true);
    player.startScan(-1);
    expect(session.state.frame).toBe(3);
    // After the auto-repeat delay the scan runs backwards at 12 screen frames per second,
    // entering drawing 3 (held 2) at its last screen frame so it stays up for both.
    vi.advanceTimersByTime(280 + 20);
    const seen: number[] = [];
    for (let i = 0; i < 7; i++) {
      seen.push(session.state.frame);
      vi.advanceTimersByTime(1000 / 12);
    }
    expect(seen).toEqual([3, 3, 2, 1, 1, 0, 3]);
    player.stopScan();
  });
});
