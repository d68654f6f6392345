/**
 * A reference video for the tests, made in the browser under test: its own MediaRecorder films a
 * canvas that is red for at least 0.7 s and 12 painted frames, then blue for at least 0.6 s and 12
 * frames. A cold encoder may drop the first second or so of a recording, so a throwaway clip warms
 * it up first, the timing is measured, and the switch is located from the end of the video.
 */

/**
 * Records the clip in the page and drops it on the app's window as the file `name`; returns how
 * long the blue part lasted. Runs in the page (pass it to `page.evaluate` or `run`), so it uses
 * nothing from this module.
 */
export async function recordClip({ mimeType, name }: { mimeType: string; name: string }): Promise<{ blueSeconds: number }> {
  const c = document.createElement('canvas');
  c.width = 160;
  c.height = 90;
  const ctx = c.getContext('2d')!;
  const stream = c.captureStream(30);
  const record = async (paint: (t: number) => boolean) => {
    const rec = new MediaRecorder(stream, { mimeType });
    const chunks: Blob[] = [];
    rec.ondataavailable = (e) => chunks.push(e.data);
    const stopped = new Promise((r) => (rec.onstop = r));
    const t0 = performance.now();
    rec.start();
    await new Promise<void>((resolve) => {
      const tick = () => (paint(performance.now() - t0) ? requestAnimationFrame(tick) : resolve());
      requestAnimationFrame(tick);
    });
    rec.stop();
    await stopped;
    return chunks;
  };
  // Warm the encoder up with a throwaway clip.
  await record((t) => {
    ctx.fillStyle = '#808080';
    ctx.fillRect(0, 0, 160, 90);
    return t < 300;
  });
  let red = 0;
  let blue = 0;
  let switched = 0;
  let end = 0;
  const chunks = await record((t) => {
    if (!switched && (t < 700 || red < 12)) {
      ctx.fillStyle = '#ff0000';
      red++;
    } else {
      if (!switched) switched = t;
      ctx.fillStyle = '#0000ff';
      blue++;
    }
    ctx.fillRect(0, 0, 160, 90);
    end = t;
    return !switched || t < switched + 600 || blue < 12;
  });
  const dt = new DataTransfer();
  dt.items.add(new File(chunks, name, { type: mimeType }));
  document.querySelector('.app')!.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  return { blueSeconds: (end - switched) / 1000 };
}

/**
 * Which drawings of the demo (on twos at 24 fps) should show red and which blue, for a clip of
 * `duration` seconds whose last `blueSeconds` are blue: the middles of the two parts. Drawing k
 * starts at screen frame 2k, (2k + 0.5) / 24 s into the footage.
 */
export function clipDrawings(duration: number, blueSeconds: number): { switchAt: number; red: number; blue: number } {
  const switchAt = duration - blueSeconds;
  const at = (seconds: number) => Math.round((seconds * 24 - 0.5) / 2);
  return { switchAt, red: at(switchAt / 2), blue: at(switchAt + blueSeconds / 2) };
}
