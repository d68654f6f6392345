import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { listMocapClips, readMocapClip } from '../../../test-support/mocapClips.ts';
import { parseBvh, type BvhClip, type BvhParseResult } from './parseBvh.ts';

/** A two-joint clip with an End Site; line numbers below refer to this layout. */
const TINY = [
  'HIERARCHY', //                                    1
  'ROOT Hips', //                                    2
  '{', //                                            3
  '  OFFSET 0 1 0', //                               4
  '  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation', // 5
  '  JOINT Chest', //                                6
  '  {', //                                          7
  '    OFFSET 0 2 0', //                             8
  '    CHANNELS 3 Xrotation Zrotation Yrotation', // 9
  '    End Site', //                                 10
  '    {', //                                        11
  '      OFFSET 0 3 0', //                           12
  '    }', //                                        13
  '  }', //                                          14
  '}', //                                            15
  'MOTION', //                                       16
  'Frames: 2', //                                    17
  'Frame Time: 0.5', //                              18
  '1 2 3 4 5 6 7 8 9', //                            19
  '-1 -2 -3 -4 -5 -6 -7 -8 -9', //                   20
  '',
].join('\n');

function ok(result: BvhParseResult): BvhClip {
  if (!result.ok) throw new Error(`expected the clip to parse, got: ${result.error}`);
  return result.clip;
}

function error(result: BvhParseResult): string {
  if (result.ok) throw new Error('expected a parse error, got a clip');
  return result.error;
}

describe('parseBvh on a small clip', () => {
  it('reads joints, End Sites, channels, offsets and frame values', () => {
    const clip = ok(parseBvh(TINY));
    expect(clip.joints.map((j) => [j.name, j.parent, j.endSite, j.channelStart, j.line])).toEqual([
      ['Hips', -1, false, 0, 2],
      ['Chest', 0, false, 6, 6],
      ['Chest_End', 1, true, 9, 10],
    ]);
    expect(clip.joints[1].channels).toEqual(['Xrotation', 'Zrotation', 'Yrotation']);
    expect(clip.joints[2].offset).toEqual([0, 3, 0]);
    expect(clip.frameCount).toBe(2);
    expect(clip.frameTime).toBe(0.5);
    expect(clip.channelCount).toBe(9);
    expect(Array.from(clip.values)).toEqual([1, 2, 3, 4, 5, 6, 7, 8, 9, -1, -2, -3, -4, -5, -6, -7, -8, -9]);
  });

  it('reads CRLF, tabs, blank lines, a byte-order mark and lower-case keywords the same way', () => {
    const variant = '\ufeff' + TINY.replace(/\n/g, '\r\n').replace(/ {2}/g, '\t').replace('MOTION', 'motion\r\n\r\n').replace('End Site', 'end site');
    expect(ok(parseBvh(variant))).toEqual(ok(parseBvh(TINY)));
  });

  it('accepts a hierarchy laid out on one line and several ROOTs', () => {
    const second = 'ROOT Prop { OFFSET 5 0 0 CHANNELS 3 Xposition Yposition Zposition }';
    const text = TINY.replace('\n}\nMOTION', `\n}\n${second}\nMOTION`).replace(/1 2 3 4 5 6 7 8 9/, '1 2 3 4 5 6 7 8 9 10 11 12').replace(/-9/, '-9 0 0 0');
    const clip = ok(parseBvh(text));
    expect(clip.joints.map((j) => j.name)).toEqual(['Hips', 'Chest', 'Chest_End', 'Prop']);
    expect(clip.joints[3].parent).toBe(-1);
    expect(clip.channelCount).toBe(12);
  });

  it('names End Sites after their parent without taking a real joint’s name', () => {
    const text = TINY.replace('    }\n  }\n}', '    }\n  }\n  JOINT Chest_End { OFFSET 1 0 0 CHANNELS 0 }\n}');
    expect(ok(parseBvh(text)).joints.map((j) => j.name)).toEqual(['Hips', 'Chest', 'Chest_End2', 'Chest_End']);
  });

  it('accepts a clip with zero frames', () => {
    const clip = ok(parseBvh(TINY.replace('Frames: 2', 'Frames: 0').replace(/\n1 2 3.*\n-1 .*\n/, '\n')));
    expect(clip.frameCount).toBe(0);
    expect(clip.values.length).toBe(0);
  });
});

describe('parseBvh errors name the line and the problem', () => {
  const cases: [string, string, string][] = [
    ['a word instead of an OFFSET number', TINY.replace('OFFSET 0 2 0', 'OFFSET 0 abc 0'), 'line 8: expected a finite number after OFFSET, got "abc"'],
    ['NaN in the motion', TINY.replace('1 2 3 4 5', '1 2 NaN 4 5'), 'line 19: expected a finite number for frame 1, channel 3 (Hips Zposition), got "NaN"'],
    ['Infinity in an OFFSET', TINY.replace('OFFSET 0 3 0', 'OFFSET 0 Infinity 0'), 'line 12: expected a finite number after OFFSET, got "Infinity"'],
    ['an overflowing number', TINY.replace('-7 -8', '-7 -8e999'), 'line 20: expected a finite number for frame 2, channel 8 (Chest Zrotation), got "-8e999"'],
    ['an implausibly large number', TINY.replace('OFFSET 0 2 0', 'OFFSET 0 2e300 0'), 'line 8: expected a number within ±1000000000000000 after OFFSET, got "2e300"'],
    ['too few values in a frame', TINY.replace('-7 -8 -9', '-7 -8'), 'line 20: frame 2 has 8 values, expected 9'],
    ['too many values in a frame', TINY.replace('7 8 9\n', '7 8 9 10\n'), 'line 19: frame 1 has more than the 9 values the hierarchy declares'],
    ['fewer frames than the header says', TINY.replace('Frames: 2', 'Frames: 3') + '\n'.repeat(8), 'line 29: the file ends after 2 of 3 frames (truncated file?)'],
    ['more frames than the header says', TINY + '1 2 3 4 5 6 7 8 9\n', 'line 21: unexpected "1" after the last of 2 frames'],
    ['a file cut inside the hierarchy', TINY.slice(0, TINY.indexOf('    }')), 'line 13: expected OFFSET, CHANNELS, JOINT, End Site or "}" in the End Site of line 10, got the end of the file'],
    ['a header promising more values than the text holds', TINY.replace('Frames: 2', 'Frames: 1000'), 'line 17: the header promises 1000 frames of 9 values, but only 46 characters follow (truncated file?)'],
    ['an unknown channel', TINY.replace('Zrotation Yrotation\n', 'Zrotation Wrotation\n'), 'line 9: expected a channel name (Xposition … Zrotation) for joint "Chest", got "Wrotation"'],
    ['a repeated channel', TINY.replace('Xrotation Zrotation Yrotation', 'Xrotation Zrotation Xrotation'), 'line 9: joint "Chest" lists Xrotation twice'],
    ['a fractional channel count', TINY.replace('CHANNELS 3', 'CHANNELS 2.5'), 'line 9: expected a whole number after CHANNELS, got "2.5"'],
    ['a missing CHANNELS line', TINY.replace('    CHANNELS 3 Xrotation Zrotation Yrotation\n', ''), 'line 9: joint "Chest" needs CHANNELS before its children'],
    ['CHANNELS in an End Site', TINY.replace('OFFSET 0 3 0', 'OFFSET 0 3 0 CHANNELS 1 Xrotation'), 'line 12: an End Site cannot have CHANNELS'],
    ['a duplicate joint name', TINY.replace('JOINT Chest', 'JOINT Hips'), 'line 6: duplicate joint name "Hips"'],
    ['a missing brace', TINY.replace('  JOINT Chest\n  {', '  JOINT Chest'), 'line 7: expected "{" after joint "Chest", got "OFFSET"'],
    ['a missing HIERARCHY', TINY.replace('HIERARCHY', 'HEIRARCHY'), 'line 1: expected the file to start with HIERARCHY, got "HEIRARCHY"'],
    ['a missing MOTION', TINY.replace('MOTION', 'Motion_'), 'line 16: expected ROOT or MOTION after the hierarchy, got "Motion_"'],
    ['a negative frame count', TINY.replace('Frames: 2', 'Frames: -2'), 'line 17: expected a whole number after Frames:, got "-2"'],
    ['a zero frame time', TINY.replace('Frame Time: 0.5', 'Frame Time: 0'), 'line 18: Frame Time must be positive, got 0'],
    ['a stray word in a joint', TINY.replace('    End Site', '    Endsite'), 'line 10: expected OFFSET, CHANNELS, JOINT, End Site or "}" in joint "Chest", got "Endsite"'],
    ['an empty text', '', 'line 1: expected the file to start with HIERARCHY, got the end of the file'],
  ];
  for (const [what, text, message] of cases) {
    it(`reports ${what}`, () => expect(error(parseBvh(text))).toBe(message));
  }
});

describe('parseBvh limits', () => {
  it('refuses text longer than maxTextLength before reading it', () => {
    expect(error(parseBvh(TINY, { maxTextLength: 100 }))).toBe(`the text is ${TINY.length} characters, more than the limit of 100`);
  });

  it('refuses more motion values than maxValues before allocating them', () => {
    expect(error(parseBvh(TINY.replace('Frames: 2', 'Frames: 99999999999')))).toBe(
      'line 17: 99999999999 frames of 9 values is more than the limit of 10000000 values',
    );
  });

  it('refuses a frame count above maxValues even when there are no channels', () => {
    const text = 'HIERARCHY\nROOT r { OFFSET 0 0 0 CHANNELS 0 }\nMOTION\nFrames: 1e14\nFrame Time: 1\n';
    expect(error(parseBvh(text))).toBe('line 4: 100000000000000 frames of 0 values is more than the limit of 10000000 values');
  });

  it('refuses more frames × joints than maxJointFrames', () => {
    expect(error(parseBvh(TINY, { maxJointFrames: 5 }))).toBe('line 17: 2 frames of 3 joints is more than the limit of 5 joint positions');
  });

  it('refuses nesting deeper than maxDepth without overflowing the stack', () => {
    const depth = 100_000;
    const text = `HIERARCHY\nROOT j0 { OFFSET 0 0 0 CHANNELS 0\n${Array.from({ length: depth }, (_, i) => `JOINT j${i + 1} { OFFSET 0 1 0 CHANNELS 0`).join('\n')}`;
    expect(error(parseBvh(text, { maxJoints: 1e9 }))).toBe('line 258: joints nest deeper than the limit of 256');
  });

  it('refuses more joints than maxJoints', () => {
    const siblings = Array.from({ length: 20 }, (_, i) => `JOINT s${i} { OFFSET 0 1 0 CHANNELS 0 }`).join('\n');
    const text = `HIERARCHY\nROOT r { OFFSET 0 0 0 CHANNELS 0\n${siblings}\n}\nMOTION\nFrames: 0\nFrame Time: 1\n`;
    expect(ok(parseBvh(text)).joints.length).toBe(21);
    expect(error(parseBvh(text, { maxJoints: 10 }))).toBe('line 12: more joints than the limit of 10');
  });
});

describe('parseBvh on the shared CMU clips', () => {
  const clips = listMocapClips();

  it('finds all 29 clips of index.csv', () => expect(clips.length).toBe(29));

  for (const c of clips) {
    it(`reads ${c.file} with the frame, joint and channel counts of index.csv`, () => {
      const clip = ok(parseBvh(readMocapClip(c)));
      const endSites = clip.joints.filter((j) => j.endSite).length;
      expect({ frames: clip.frameCount, joints: clip.joints.length - endSites, endSites, channels: clip.channelCount, root: clip.joints[0].name }).toEqual({
        frames: c.frames,
        joints: c.joints,
        endSites: c.endSites,
        channels: c.channels,
        root: c.root,
      });
      expect(clip.frameTime).toBeCloseTo(c.headerFrameTime, 9);
      expect(clip.values.every(Number.isFinite)).toBe(true);
    });
  }

  it('reads a CRLF file and its LF copy identically', () => {
    const crlf = clips.map(readMocapClip).find((t) => t.includes('\r\n'))!;
    expect(ok(parseBvh(crlf.replace(/\r\n/g, '\n')))).toEqual(ok(parseBvh(crlf)));
  });
});

describe('parseBvh on damaged real files (seeded fuzz)', () => {
  // The smallest shared clip keeps each run to a couple of milliseconds.
  const source = listMocapClips().reduce((a, b) => (a.sizeBytes < b.sizeBytes ? a : b));
  const text = readMocapClip(source);
  const lines = text.split('\n').length;

  /** Never throws; a failure is a `line N:` message with N inside the text. */
  function checkOutcome(damaged: string): void {
    const result = parseBvh(damaged);
    if (result.ok) return;
    const m = /^line (\d+): \S/.exec(result.error);
    expect(m, result.error).not.toBeNull();
    expect(Number(m![1])).toBeLessThanOrEqual(lines + 1);
  }

  it('answers every truncation with a clip or a line-numbered error', () => {
    fc.assert(fc.property(fc.nat({ max: text.length }), (cut) => checkOutcome(text.slice(0, cut))), { seed: 1, numRuns: 150 });
  });

  it('answers every truncation inside the hierarchy with an error', () => {
    const motion = text.indexOf('MOTION');
    fc.assert(
      fc.property(fc.nat({ max: motion }), (cut) => {
        expect(parseBvh(text.slice(0, cut)).ok).toBe(false);
      }),
      { seed: 2, numRuns: 150 },
    );
  });

  it('answers overwritten bytes with a clip or a line-numbered error', () => {
    const garbage = fc.array(fc.tuple(fc.nat({ max: text.length - 1 }), fc.string({ unit: 'binary', minLength: 1, maxLength: 8 })), { minLength: 1, maxLength: 6 });
    fc.assert(
      fc.property(garbage, (edits) => {
        let damaged = text;
        for (const [at, junk] of edits) damaged = damaged.slice(0, at) + junk + damaged.slice(at + junk.length);
        checkOutcome(damaged);
      }),
      { seed: 3, numRuns: 150 },
    );
  });

  it('answers inserted and deleted spans with a clip or a line-numbered error', () => {
    const edit = fc.tuple(fc.nat({ max: text.length }), fc.nat({ max: 200 }), fc.constantFrom('', '{', '}', ' ', '\n', 'JOINT x', 'End Site', '-', 'e', '\r'));
    fc.assert(
      fc.property(edit, ([at, remove, insert]) => checkOutcome(text.slice(0, at) + insert + text.slice(at + remove))),
      { seed: 4, numRuns: 150 },
    );
  });
});
