import { describe, expect, it } from 'vitest';
import { webmInfo } from './webmInfo.ts';

/** One EBML element: id bytes, a size (8-byte unknown size when `unknown`), then the body. */
function el(id: number[], body: number[] | Uint8Array, unknown = false): number[] {
  const b = [...body];
  const size = unknown ? [0x01, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff] : [0x01, 0, 0, 0, (b.length >>> 24) & 255, (b.length >>> 16) & 255, (b.length >>> 8) & 255, b.length & 255];
  return [...id, ...size, ...b];
}
const uint = (v: number, n = 2) => Array.from({ length: n }, (_, i) => (v >>> (8 * (n - 1 - i))) & 255);
/** A SimpleBlock on track 1 at a relative time stamp, flagged as a key frame or not. */
const block = (rel: number, key = true) => el([0xa3], [0x81, ...uint(rel & 0xffff), key ? 0x80 : 0, 1, 2, 3]);
/** A BlockGroup holding a Block on track 1; a delta frame names the block it refers to. */
const group = (rel: number, key: boolean) => el([0xa0], [...el([0xa1], [0x81, ...uint(rel & 0xffff), 0, 1, 2, 3]), ...el([0x9b], uint(42, 1)), ...(key ? [] : el([0xfb], [0xd6]))]);
/** A big-endian float64. */
const f64 = (v: number) => {
  const b = new Uint8Array(8);
  new DataView(b.buffer).setFloat64(0, v);
  return [...b];
};

/** A file shaped like MediaRecorder's: unknown-size segment and clusters. */
function recording(): Uint8Array {
  const header = el([0x1a, 0x45, 0xdf, 0xa3], el([0x42, 0x82], [...new TextEncoder().encode('webm')]));
  const info = el([0x15, 0x49, 0xa9, 0x66], el([0x2a, 0xd7, 0xb1], uint(1_000_000, 3)));
  const video = el([0xe0], [...el([0xb0], uint(320)), ...el([0xba], uint(180))]);
  const track = el([0xae], [...el([0xd7], [1]), ...el([0x83], [1]), ...el([0x86], [...new TextEncoder().encode('V_VP8')]), ...video]);
  const tracks = el([0x16, 0x54, 0xae, 0x6b], track);
  const cluster1 = el([0x1f, 0x43, 0xb6, 0x75], [...el([0xe7], uint(0)), ...block(0), ...block(42), ...block(83)], true);
  const cluster2 = el([0x1f, 0x43, 0xb6, 0x75], [...el([0xe7], uint(1000)), ...block(0), ...block(-1)], true);
  const segment = el([0x18, 0x53, 0x80, 0x67], [...info, ...tracks, ...cluster1, ...cluster2], true);
  return new Uint8Array([...header, ...segment]);
}

/** A file shaped like a muxer's (mediabunny's): sized elements, a Duration, a DefaultDuration, BlockGroups. */
function muxed(): Uint8Array {
  const header = el([0x1a, 0x45, 0xdf, 0xa3], el([0x42, 0x82], [...new TextEncoder().encode('webm')]));
  // Duration before TimecodeScale, and a scale of 0.5 ms per tick: both must be honoured.
  const info = el([0x15, 0x49, 0xa9, 0x66], [...el([0x44, 0x89], f64(250)), ...el([0x2a, 0xd7, 0xb1], uint(500_000, 3))]);
  const video = el([0xe0], [...el([0xb0], uint(640)), ...el([0xba], uint(360))]);
  const track = el([0xae], [...el([0xd7], [1]), ...el([0x83], [1]), ...el([0x23, 0xe3, 0x83], uint(41_666_667, 4)), ...el([0x86], [...new TextEncoder().encode('V_VP9')]), ...video]);
  const tracks = el([0x16, 0x54, 0xae, 0x6b], track);
  const cluster = el([0x1f, 0x43, 0xb6, 0x75], [...el([0xe7], uint(0)), ...block(0), ...block(83, false), ...group(167, false), ...group(250, true)]);
  const segment = el([0x18, 0x53, 0x80, 0x67], [...info, ...tracks, ...cluster]);
  return new Uint8Array([...header, ...segment]);
}

describe('webmInfo', () => {
  it('reads the frame size, codec, and every frame with its time stamp across unknown-size clusters', () => {
    const info = webmInfo(recording());
    expect(info).toEqual({
      width: 320, height: 180, frames: 5, timestamps: [0, 42, 83, 1000, 999], keyframes: [true, true, true, true, true], codec: 'V_VP8', duration: null, frameDuration: null,
    });
  });

  it('reads the segment\'s duration and the track\'s frame duration in milliseconds, and which frames are key frames, in blocks and block groups', () => {
    const info = webmInfo(muxed());
    expect(info).toEqual({
      width: 640, height: 360, frames: 4, timestamps: [0, 41.5, 83.5, 125], keyframes: [true, false, false, true], codec: 'V_VP9', duration: 125, frameDuration: 41.666667,
    });
  });

  it('refuses bytes that are not EBML', () => {
    expect(() => webmInfo(new Uint8Array([0x89, 0x50, 0x4e, 0x47]))).toThrow('webmInfo: not an EBML file');
    expect(() => webmInfo(new Uint8Array([]))).toThrow('webmInfo: not an EBML file');
  });
});
