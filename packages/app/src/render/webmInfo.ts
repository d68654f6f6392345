/** What a WebM file says about itself. */
export interface WebmInfo {
  /** The first video track's frame size in pixels. */
  width: number;
  height: number;
  /** Frames stored (SimpleBlocks and Blocks of the video track). */
  frames: number;
  /** Time stamps of the frames in milliseconds, in file order. */
  timestamps: number[];
  /** Per frame: stored as a key frame (a SimpleBlock's key flag, or a Block without a ReferenceBlock). */
  keyframes: boolean[];
  codec: string;
  /** The segment's Duration in milliseconds, or null when the file has none (a live recording). */
  duration: number | null;
  /** The video track's DefaultDuration (one frame) in milliseconds, or null when absent. */
  frameDuration: number | null;
}

const SEGMENT = 0x18538067;
const CLUSTER = 0x1f43b675;
const TRACKS = 0x1654ae6b;
const INFO = 0x1549a966;
/** Level-1 elements: an unknown-size cluster ends where one of these begins. */
const LEVEL1 = new Set([CLUSTER, TRACKS, INFO, 0x1c53bb6b, 0x1043a770, 0x1254c367, 0x114d9b74, 0x1941a469]);
const BLOCK_GROUP = 0xa0;
const MASTERS = new Set([SEGMENT, CLUSTER, TRACKS, INFO, 0xae, 0xe0, BLOCK_GROUP]);

/**
 * Reads a WebM (Matroska) file's EBML structure — the format MediaRecorder writes, with
 * unknown-size segment and clusters — far enough to count the video frames, their time stamps
 * and key frames, the frame size and the stored durations. Throws a sentence on bytes that are
 * not EBML.
 */
export function webmInfo(bytes: Uint8Array): WebmInfo {
  const info: WebmInfo = { width: 0, height: 0, frames: 0, timestamps: [], keyframes: [], codec: '', duration: null, frameDuration: null };
  let scale = 1e6; // TimecodeScale, ns per tick
  let durationTicks: number | null = null; // read before or after TimecodeScale: scaled at the end
  let defaultDuration = -1;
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
        if (id === 0xae) trackNumber = trackType = defaultDuration = -1;
        const frameAt = info.frames;
        const stop = walk(body, bodyEnd, id);
        if (id === 0xae && trackType === 1 && videoTrack < 0) {
          videoTrack = trackNumber;
          if (defaultDuration >= 0) info.frameDuration = defaultDuration / 1e6;
        }
        // A Block in a group is a key frame unless the group names a block it refers to.
        if (id === BLOCK_GROUP && info.frames > frameAt) info.keyframes[frameAt] = !hasReference(bytes, body, bodyEnd);
        at = unknown ? stop : bodyEnd;
        continue;
      }
      const uint = () => readUint(bytes, body, bodyEnd - body);
      if (id === 0x2ad7b1) scale = uint();
      else if (id === 0x4489) durationTicks = readFloat(bytes, body, bodyEnd - body);
      else if (id === 0x23e383) defaultDuration = uint();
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
          info.keyframes.push(id === 0xa3 && (bytes[body + track.length + 2] & 0x80) !== 0);
        }
      }
      at = bodyEnd;
    }
    return at;
  };
  walk(0, bytes.length, -1);
  if (durationTicks !== null) info.duration = (durationTicks * scale) / 1e6;
  return info;
}

/** Whether a BlockGroup's body holds a ReferenceBlock (so its Block is not a key frame). */
function hasReference(b: Uint8Array, start: number, end: number): boolean {
  for (let at = start; at < end; ) {
    const { id, length } = readId(b, at);
    const size = readSize(b, at + length);
    if (id === 0xfb) return true;
    at += length + size.length + size.value;
  }
  return false;
}

/** An EBML float: 4 or 8 bytes, big-endian (an empty one is 0). */
function readFloat(b: Uint8Array, at: number, n: number): number {
  const view = new DataView(b.buffer, b.byteOffset + at, n);
  return n === 4 ? view.getFloat32(0) : n === 8 ? view.getFloat64(0) : 0;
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
