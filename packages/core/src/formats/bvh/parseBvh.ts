import type { Vec3 } from '../../math/vec3.ts';
import { bvhRestatesOffsets } from './bvhRestatesOffsets.ts';
import { BvhTokenizer, MAX_MAGNITUDE, quote } from './bvhTokenizer.ts';

/** One motion channel of a joint, as named in the file's CHANNELS line. */
export type BvhChannel = 'Xposition' | 'Yposition' | 'Zposition' | 'Xrotation' | 'Yrotation' | 'Zrotation';

/** A ROOT, JOINT or End Site of the hierarchy. */
export interface BvhJoint {
  /** As in the file; an End Site is named `<parent>_End` (suffixed with a number if taken). */
  name: string;
  /** Index of the parent in {@link BvhClip.joints}; -1 for a ROOT. Parents come before children. */
  parent: number;
  /** OFFSET from the parent joint, in the file's units and the parent's frame. */
  offset: Vec3;
  /** In file order, which is also the order rotations compose in. Empty for an End Site. */
  channels: BvhChannel[];
  /** Index of this joint's first channel within a frame's values. */
  channelStart: number;
  endSite: boolean;
  /** 1-based line of the ROOT / JOINT / End keyword. */
  line: number;
}

/** A parsed BVH file: the hierarchy and its motion values, unchanged (no unit or axis fix-ups). */
export interface BvhClip {
  /** Every joint and End Site in file order (depth-first, parents first). */
  joints: BvhJoint[];
  frameCount: number;
  /** Seconds per frame as the header says; some families' headers are wrong (see SOURCES.md). */
  frameTime: number;
  /** Values per frame: the sum of every joint's channel count. */
  channelCount: number;
  /** Frame-major: value `c` of frame `f` is `values[f * channelCount + c]`. Degrees and file units. */
  values: Float64Array;
  /**
   * Position channels replace the OFFSET coordinates they name (Blender's convention, recognised
   * by {@link bvhRestatesOffsets}) rather than add to them (three.js's, the usual one).
   */
  restatesOffsets: boolean;
}

/** `{ ok: true, clip }`, or `{ ok: false, error }` with an error naming the line. */
export type BvhParseResult = { ok: true; clip: BvhClip } | { ok: false; error: string };

/** Limits that keep hostile input from exhausting memory or the stack. */
export interface BvhParseOptions {
  /** Longest text accepted, in UTF-16 code units. */
  maxTextLength: number;
  /** Most motion values (frames × channels) accepted. */
  maxValues: number;
  /** Most joints, End Sites included. */
  maxJoints: number;
  /** Deepest nesting of joints. */
  maxDepth: number;
  /**
   * Most frames × joints accepted: the work (and, for `bvhClipPositions`, 24 bytes each of
   * memory) that forward kinematics over the whole clip costs.
   */
  maxJointFrames: number;
}

/** Defaults for {@link BvhParseOptions}: far above any real clip (a 165-joint rig, 10k frames). */
export const BVH_PARSE_DEFAULTS: BvhParseOptions = {
  maxTextLength: 200_000_000,
  maxValues: 10_000_000,
  maxJoints: 10_000,
  maxDepth: 256,
  maxJointFrames: 20_000_000,
};

const CHANNELS: Record<string, BvhChannel> = {
  XPOSITION: 'Xposition',
  YPOSITION: 'Yposition',
  ZPOSITION: 'Zposition',
  XROTATION: 'Xrotation',
  YROTATION: 'Yrotation',
  ZROTATION: 'Zrotation',
};

/** Thrown inside the parser only; {@link parseBvh} turns it into `{ ok: false }`. */
class BvhSyntaxError extends Error {}

/**
 * Parses BVH text. Keywords are case-insensitive and whitespace-insensitive in the hierarchy;
 * the motion section must hold one frame per line. Never throws: bad, truncated or oversized
 * input gives `{ ok: false, error: 'line 37: expected a finite number after OFFSET, got "abc"' }`.
 */
export function parseBvh(text: string, options: Partial<BvhParseOptions> = {}): BvhParseResult {
  const limits = { ...BVH_PARSE_DEFAULTS, ...options };
  if (text.length > limits.maxTextLength) {
    return { ok: false, error: `the text is ${text.length} characters, more than the limit of ${limits.maxTextLength}` };
  }
  try {
    return { ok: true, clip: new BvhReader(text, limits).read() };
  } catch (e) {
    if (e instanceof BvhSyntaxError) return { ok: false, error: e.message };
    throw e;
  }
}

class BvhReader {
  private readonly tok: BvhTokenizer;
  private readonly limits: BvhParseOptions;
  private readonly joints: BvhJoint[] = [];
  /** Every name given so far, to the index of its joint. */
  private readonly names = new Map<string, number>();
  private channelCount = 0;
  /** The last word {@link keyword} read, as written, for error messages. */
  private lastWord = '';

  constructor(text: string, limits: BvhParseOptions) {
    this.tok = new BvhTokenizer(text);
    this.limits = limits;
  }

  read(): BvhClip {
    // A UTF-8 byte-order mark is not whitespace to the tokenizer.
    if (this.tok.text.charCodeAt(0) === 0xfeff) this.tok.pos = 1;
    this.expectKeyword('HIERARCHY', 'the file to start with HIERARCHY');
    let keyword = this.keyword();
    if (keyword !== 'ROOT') this.fail(`expected ROOT after HIERARCHY, got ${this.found(this.lastWord)}`);
    while (keyword === 'ROOT') {
      this.readJointTree();
      keyword = this.keyword();
    }
    if (keyword !== 'MOTION') this.fail(`expected ROOT or MOTION after the hierarchy, got ${this.found(this.lastWord)}`);
    return this.readMotion();
  }

  /** Reads `name { ... }` after ROOT, iteratively so deep nesting cannot overflow the stack. */
  private readJointTree(): void {
    const stack: { joint: number; hasOffset: boolean; hasChannels: boolean }[] = [];
    const open = (endSite: boolean, line: number): void => {
      const parent = stack.length ? stack[stack.length - 1].joint : -1;
      if (stack.length >= this.limits.maxDepth) this.fail(`joints nest deeper than the limit of ${this.limits.maxDepth}`);
      if (this.joints.length >= this.limits.maxJoints) this.fail(`more joints than the limit of ${this.limits.maxJoints}`);
      const name = endSite ? this.freeEndSiteName(this.joints[parent].name) : this.jointName(line);
      this.names.set(name, this.joints.length);
      if (this.keyword() !== '{') this.fail(`expected "{" after ${endSite ? 'End Site' : `joint "${name}"`}, got ${this.found(this.lastWord)}`);
      const joint: BvhJoint = { name, parent, offset: [0, 0, 0], channels: [], channelStart: this.channelCount, endSite, line };
      stack.push({ joint: this.joints.length, hasOffset: false, hasChannels: false });
      this.joints.push(joint);
    };
    open(false, this.tok.line);
    while (stack.length) {
      const top = stack[stack.length - 1];
      const joint = this.joints[top.joint];
      const keyword = this.keyword();
      const line = this.tok.line;
      switch (keyword) {
        case 'OFFSET':
          if (top.hasOffset) this.fail(`second OFFSET for ${describe(joint)}`);
          joint.offset = [this.number('after OFFSET'), this.number('after OFFSET'), this.number('after OFFSET')];
          top.hasOffset = true;
          break;
        case 'CHANNELS':
          if (top.hasChannels) this.fail(`second CHANNELS for ${describe(joint)}`);
          if (joint.endSite) this.fail('an End Site cannot have CHANNELS');
          this.readChannels(joint);
          top.hasChannels = true;
          break;
        case 'JOINT':
        case 'END':
          if (joint.endSite) this.fail(`an End Site cannot contain joints, got ${keyword === 'END' ? 'End' : 'JOINT'}`);
          if (!top.hasOffset) this.fail(`${describe(joint)} needs an OFFSET before its children`);
          if (!top.hasChannels) this.fail(`${describe(joint)} needs CHANNELS before its children`);
          if (keyword === 'END') {
            const site = this.tok.word();
            if (site.toUpperCase() !== 'SITE') this.fail(`expected "Site" after "End", got ${this.found(site)}`);
          }
          open(keyword === 'END', line);
          break;
        case '}':
          if (!top.hasOffset) this.fail(`${describe(joint)} has no OFFSET`);
          if (!joint.endSite && !top.hasChannels) this.fail(`${describe(joint)} has no CHANNELS`);
          stack.pop();
          break;
        default:
          this.fail(`expected OFFSET, CHANNELS, JOINT, End Site or "}" in ${describe(joint)}, got ${this.found(this.lastWord)}`);
      }
    }
  }

  private jointName(line: number): string {
    const name = this.tok.word();
    if (name === '' || name === '{') this.fail('expected a joint name', line);
    const taken = this.names.get(name);
    if (taken !== undefined) {
      const other = this.joints[taken];
      if (!other.endSite) this.fail(`duplicate joint name "${name}"`);
      // A joint named like an earlier End Site's made-up name keeps it; the End Site moves aside.
      other.name = this.freeEndSiteName(this.joints[other.parent].name);
      this.names.set(other.name, taken);
    }
    return name;
  }

  private freeEndSiteName(parent: string): string {
    let name = `${parent}_End`;
    for (let k = 2; this.names.has(name); k++) name = `${parent}_End${k}`;
    return name;
  }

  private readChannels(joint: BvhJoint): void {
    const count = this.integer('after CHANNELS');
    if (count > 6) this.fail(`${describe(joint)} declares ${count} channels; at most 6 are allowed`);
    for (let i = 0; i < count; i++) {
      const word = this.tok.word();
      const channel = CHANNELS[word.toUpperCase()];
      if (channel === undefined) this.fail(`expected a channel name (Xposition … Zrotation) for ${describe(joint)}, got ${this.found(word)}`);
      if (joint.channels.includes(channel)) this.fail(`${describe(joint)} lists ${channel} twice`);
      joint.channels.push(channel);
    }
    joint.channelStart = this.channelCount;
    this.channelCount += count;
  }

  private readMotion(): BvhClip {
    const tok = this.tok;
    this.expectKeyword('FRAMES:', '"Frames:" after MOTION');
    const framesLine = this.tok.line;
    const frameCount = this.integer('after Frames:');
    this.expectKeyword('FRAME', '"Frame Time:" after the frame count');
    this.expectKeyword('TIME:', '"Frame Time:" after the frame count');
    const frameTime = this.number('after Frame Time:');
    if (!(frameTime > 0)) this.fail(`Frame Time must be positive, got ${frameTime}`);
    tok.skipInlineSpace();
    if (!tok.atLineEnd) this.fail(`unexpected ${this.found(tok.peekWord())} after the frame time`);

    const width = this.channelCount;
    const total = frameCount * width;
    if (total > this.limits.maxValues || frameCount > this.limits.maxValues) {
      this.fail(`${frameCount} frames of ${width} values is more than the limit of ${this.limits.maxValues} values`, framesLine);
    }
    if (frameCount * this.joints.length > this.limits.maxJointFrames) {
      this.fail(`${frameCount} frames of ${this.joints.length} joints is more than the limit of ${this.limits.maxJointFrames} joint positions`, framesLine);
    }
    // Each value takes at least two characters (a digit and a separator): refuse before allocating.
    const remaining = tok.text.length - tok.pos;
    if (total * 2 > remaining + 1) {
      this.fail(`the header promises ${frameCount} frames of ${width} values, but only ${remaining} characters follow (truncated file?)`, framesLine);
    }
    const values = new Float64Array(total);
    for (let f = 0; f < frameCount && width > 0; f++) {
      tok.skipWhitespace();
      if (tok.atEnd) this.fail(`the file ends after ${f} of ${frameCount} frames (truncated file?)`);
      const read = tok.row(values, f * width, width);
      if (read < width) {
        if (tok.atLineEnd) this.fail(`frame ${f + 1} has ${read} values, expected ${width}`);
        this.badNumber(`for frame ${f + 1}, ${this.channelLabel(read)}`);
      }
      tok.skipInlineSpace();
      if (!tok.atLineEnd) this.fail(`frame ${f + 1} has more than the ${width} values the hierarchy declares`);
    }
    tok.skipWhitespace();
    if (!tok.atEnd) this.fail(`unexpected ${this.found(tok.peekWord())} after the last of ${frameCount} frames`);
    const read = { joints: this.joints, frameCount, frameTime, channelCount: width, values };
    return { ...read, restatesOffsets: bvhRestatesOffsets(read) };
  }

  private channelLabel(c: number): string {
    const joint = this.joints.find((j) => c >= j.channelStart && c < j.channelStart + j.channels.length);
    return joint ? `channel ${c + 1} (${joint.name} ${joint.channels[c - joint.channelStart]})` : `channel ${c + 1}`;
  }

  /** Next word, upper-cased for keyword comparison (the raw word is kept for messages). */
  private keyword(): string {
    this.lastWord = this.tok.word();
    return this.lastWord.toUpperCase();
  }

  private expectKeyword(keyword: string, what: string): void {
    if (this.keyword() !== keyword) this.fail(`expected ${what}, got ${this.found(this.lastWord)}`);
  }

  private number(context: string): number {
    this.tok.skipWhitespace();
    const v = this.tok.number();
    if (v === undefined) this.badNumber(context);
    return v;
  }

  /** Fails on the word at the cursor, which the tokenizer refused as a number. */
  private badNumber(context: string): never {
    const word = this.tok.rawWord();
    const what = Number.isFinite(Number(word)) ? `a number within ±${MAX_MAGNITUDE}` : 'a finite number';
    this.fail(`expected ${what} ${context}, got ${this.found(word)}`);
  }

  private integer(context: string): number {
    this.tok.skipWhitespace();
    const start = this.tok.pos;
    const v = this.tok.number();
    if (v === undefined || !Number.isInteger(v) || v < 0) {
      if (v === undefined) this.tok.rawWord();
      this.fail(`expected a whole number ${context}, got ${this.found(this.tok.text.slice(start, this.tok.pos))}`);
    }
    return v;
  }

  private found(word: string): string {
    return word === '' ? 'the end of the file' : quote(word);
  }

  private fail(message: string, line = this.tok.line): never {
    throw new BvhSyntaxError(`line ${line}: ${message}`);
  }
}

function describe(joint: BvhJoint): string {
  return joint.endSite ? `the End Site of line ${joint.line}` : `joint "${joint.name}"`;
}
