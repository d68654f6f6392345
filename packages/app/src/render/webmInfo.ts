/** What a WebM file says about itself. */
export interface WebmInfo {
  /** The first video track's frame size in pixels. */
  width: number;
  height: number;
  /** Frames stored (SimpleBlocks and Blocks of the video track). */
  frames: number;
  /** Time stamps of the frames in milliseconds, in file order. */
  timestamps: number[];
  codec: string;
}

const SEGMENT = 0x18538067;
const CLUSTER = 0x1f43b675;
const TRACKS = 0x1654ae6b;
const INFO = 0x1549a966;
/** Level-1 elements: an unknown-size cluster ends where one of these begins. */
const LEVEL1 = new Set([CLUSTER, TRACKS, INFO, 0x1c53bb6b, 0x1043a770, 0x1254c367, 0x114d9b74, 0x1941a469]);
const MASTERS = new Set([SEGMENT, CLUSTER, TRACKS, INFO, 0xae, 0xe0, 0xa0]);

/**
 * Reads a WebM (Matroska) file's EBML structure — the format MediaRecorder writes, with
 * unknown-size segment and clusters — far enough to count the video frames, their time stamps
 * and the frame size. Throws a sentence on bytes that are not EBML.
 */
export function webmInfo(bytes: Uint8Array): WebmInfo {
  const info: WebmInfo = { width: 0, height: 0, frames: 0, timestamps: [], codec: '' };
  let scale = 1e6; // TimecodeScale, ns per tick
  let videoTrack = -1;
  let trackNumber = -1;
  let trackType = -1;
  let clusterTime = 0;
  if (bytes.length < 4 || readId(bytes, 0).id !== 0x1a45dfa3) throw new Error('webmInfo: not an EBML file');

  const walk = (start: number, end: number, parent: number): number => {
    let at = start;
    while (at < end) {
      const { id, length: idLen } = readId(bytes, at);
      if (parent !== SEGMENT && parent !== -1 && LEVEL1.has(id)) return at;
      const { value: size, length: sizeLen, unknown } = readSize(bytes, at + idLen);
      const body = at + idLen + sizeLen;
      const bodyEnd = unknown ? end : Math.min(end, body + size);
      if (MASTERS.has(id)) {
        if (id === 0xae) trackNumber = trackType = -1;
        const stop = walk(body, bodyEnd, id);
        if (id === 0xae && trackType === 1 && videoTrack < 0) videoTrack = trackNumber;
        at = unknown ? stop : bodyEnd;
        continue;
      }
      const uint = () => readUint(bytes, body, bodyEnd - body);
      if (id === 0x2ad7b1) scale = uint();
      else if (id === 0xd7) trackNumber = uint();
      else if (id === 0x83) trackType = uint();
      else if (id === 0x86 && !info.codec) info.codec = new TextDecoder().decode(bytes.subarray(body, bodyEnd));
      else if (id === 0xb0 && !info.width) info.width = uint();
      else if (id === 0xba && !info.height) info.height = uint();
      else if (id === 0xe7) clusterTime = uint();
      else if (id === 0xa3 || id === 0xa1) {
        const track = readSize(bytes, body);
        if (videoTrack < 0 || track.value === videoTrack) {
          const rel = (bytes[body + track.length] << 8) | bytes[body + track.length + 1];
          const signed = rel & 0x8000 ? rel - 0x10000 : rel;
          info.frames++;
          info.timestamps.push(((clusterTime + signed) * scale) / 1e6);
        }
      }
      at = bodyEnd;
    }
    return at;
  };
  walk(0, bytes.length, -1);
  return info;
}

function readId(b: Uint8Array, at: number): { id: number; length: number } {
  const first = b[at];
  if (first === undefined || first === 0) throw new Error(`webmInfo: bad element id at byte ${at}`);
  const length = Math.clz32(first) - 23;
  if (length > 4) throw new Error(`webmInfo: bad element id at byte ${at}`);
  let id = 0;
  for (let i = 0; i < length; i++) id = id * 256 + (b[at + i] ?? 0);
  return { id, length };
}

function readSize(b: Uint8Array, at: number): { value: number; length: number; unknown: boolean } {
  const first = b[at];
  if (first === undefined || first === 0) throw new Error(`webmInfo: bad element size at byte ${at}`);
  const length = Math.clz32(first) - 23;
  let value = first & (0xff >> length);
  let allOnes = value === 0xff >> length;
  for (let i = 1; i < length; i++) {
    value = value * 256 + (b[at + i] ?? 0);
    if (b[at + i] !== 0xff) allOnes = false;
  }
  return { value, length, unknown: allOnes };
}

function readUint(b: Uint8Array, at: number, n: number): number {
  let v = 0;
  for (let i = 0; i < n; i++) v = v * 256 + b[at + i];
  return v;
}
