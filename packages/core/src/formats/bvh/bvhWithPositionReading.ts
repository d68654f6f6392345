import type { BvhClip } from './parseBvh.ts';

/**
 * How a BVH file's position channels are read: `'add'`ed to the OFFSET (three.js, most capture
 * software), `'replace'` it (Blender), or `'auto'`, as the file looks ({@link bvhRestatesOffsets}).
 */
export const POSITION_READINGS = ['auto', 'add', 'replace'] as const;
/** One of {@link POSITION_READINGS}. */
export type BvhPositionReading = (typeof POSITION_READINGS)[number];

/**
 * The clip read with its position channels as `reading` says: `'auto'` keeps {@link parseBvh}'s
 * guess ({@link BvhClip.restatesOffsets}), `'add'` and `'replace'` override it. The values are
 * shared, not copied.
 */
export function bvhWithPositionReading(clip: BvhClip, reading: BvhPositionReading): BvhClip {
  if (!POSITION_READINGS.includes(reading)) throw new Error(`bvhWithPositionReading: reading must be one of ${POSITION_READINGS.join(', ')}, got ${JSON.stringify(reading)}`);
  return reading === 'auto' ? clip : { ...clip, restatesOffsets: reading === 'replace' };
}
