import { readFileSync } from 'node:fs';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { LIFT_SPEC_PATH, liftSpecInputText, SHARED_LIFT_SPEC_PATH } from '../../../test-support/liftSpecExample.ts';
import { parseLift } from './parseLift.ts';

const spec = liftSpecInputText();
/** The spec example with one change made to its parsed form. */
const edited = (edit: (doc: any) => void): string => {
  const doc = JSON.parse(spec);
  edit(doc);
  return JSON.stringify(doc);
};
const errorOf = (text: string): string => {
  const r = parseLift(text);
  if (r.ok) throw new Error('expected the input to be refused');
  return r.error;
};

describe('the lift format spec', () => {
  it('ships in the repository as the shared original, word for word', () => {
    // `lift --help` and the README point a TD at docs/lift-format.md; the tests read that copy.
    expect(readFileSync(LIFT_SPEC_PATH, 'utf8')).toBe(readFileSync(SHARED_LIFT_SPEC_PATH, 'utf8'));
  });
});

describe('parseLift on the spec example', () => {
  const r = parseLift(spec);
  if (!r.ok) throw new Error(r.error);
  const { skeleton, camera, frames, mode } = r.value;

  it('builds the skeleton in file order with rest lengths from the rest pose', () => {
    expect(skeleton.joints.map((j) => j.name)).toEqual(['hips', 'knee', 'ankle']);
    expect(skeleton.segments.map((s) => [s.a, s.b])).toEqual([[0, 1], [1, 2]]);
    expect(skeleton.segments[0].length).toBeCloseTo(Math.hypot(0.45, 0.05), 15);
    expect(skeleton.segments[1].length).toBeCloseTo(Math.hypot(0.45, 0.05), 15);
  });

  it('keeps the plane-lock with a unit normal', () => {
    expect(skeleton.joints[0].lock).toEqual({ point: [0, 0, 0], normal: [0, 0, 1] });
    expect(skeleton.joints[1].lock).toBeUndefined();
  });

  it('reads the camera exactly as written', () => {
    expect(camera).toEqual({ projection: 'perspective', position: [0, 1, 6], target: [0, 1, 0], up: [0, 1, 0], fovY: 35, width: 1920, height: 1080 });
  });

  it('indexes targets, pins and flips by joint and segment id', () => {
    expect(frames).toHaveLength(2);
    expect(frames[0]).toEqual({ targets: [[960, 540], [975, 700], [960, 860]] });
    expect(frames[1].targets).toEqual([[990, 530], [1010, 690], [985, 850]]);
    expect(frames[1].pins).toEqual([[0.1, 1.02, 0], undefined, undefined]);
    expect(frames[1].flips).toEqual([undefined, 'toward']);
  });

  it('reads options.mode, defaulting to auto', () => {
    expect(mode).toBe('auto');
    const greedy = parseLift(edited((d) => (d.options.mode = 'greedy')));
    expect(greedy.ok && greedy.value.mode).toBe('greedy');
    const none = parseLift(edited((d) => delete d.options));
    expect(none.ok && none.value.mode).toBe('auto');
  });
});

describe('parseLift conversions', () => {
  it('leaves a joint missing from a frame undefined in that frame only', () => {
    const r = parseLift(edited((d) => delete d.frames[1].points.knee));
    if (!r.ok) throw new Error(r.error);
    expect(r.value.frames[0].targets[1]).toEqual([975, 700]);
    expect(r.value.frames[1].targets).toEqual([[990, 530], undefined, [985, 850]]);
  });

  it('normalises a lock normal, even one whose squared length would overflow', () => {
    const r = parseLift(edited((d) => (d.skeleton.joints[0].lock.normal = [1e200, 0, -1e200])));
    if (!r.ok) throw new Error(r.error);
    const n = r.value.skeleton.joints[0].lock!.normal;
    expect(n[0]).toBeCloseTo(Math.SQRT1_2, 15);
    expect(n[1]).toBe(0);
    expect(n[2]).toBeCloseTo(-Math.SQRT1_2, 15);
  });

  it('accepts an orthographic camera with viewHeight', () => {
    const r = parseLift(
      edited((d) => {
        d.camera.projection = 'orthographic';
        delete d.camera.fovY;
        d.camera.viewHeight = 2.5;
      }),
    );
    expect(r.ok && r.value.camera).toMatchObject({ projection: 'orthographic', viewHeight: 2.5 });
  });

  it('accepts a file with no frames and ignores a byte-order mark', () => {
    const r = parseLift(`\ufeff${edited((d) => (d.frames = []))}`);
    expect(r.ok && r.value.frames).toEqual([]);
  });

  it('accepts joint names that are not identifiers and keys them by name', () => {
    const r = parseLift(
      edited((d) => {
        d.skeleton.joints[1].name = 'left knee';
        d.skeleton.segments = [['hips', 'left knee'], ['left knee', 'ankle']];
        d.frames[0].points = { 'left knee': [1, 2] };
        d.frames[1].points = {};
        d.frames[1].flips = { 'left knee>ankle': 'away' };
      }),
    );
    if (!r.ok) throw new Error(r.error);
    expect(r.value.frames[0].targets).toEqual([undefined, [1, 2], undefined]);
    expect(r.value.frames[1].flips).toEqual([undefined, 'away']);
  });
});

describe('parseLift refuses bad input with a message naming the field', () => {
  const cases: [string, string, string][] = [
    // Not the format.
    ['another format', edited((d) => (d.format = 'flipbook3d.lift/2')), 'format: expected "flipbook3d.lift/1", got a string ("flipbook3d.lift/2")'],
    ['no format', edited((d) => delete d.format), 'format: missing, expected "flipbook3d.lift/1"'],
    ['a non-object document', '[1, 2]', '(document): expected an object, got an array of 2'],
    ['an unknown top-level field', edited((d) => (d.metadata = {})), 'metadata: unknown field'],
    ['a misspelt frame field', edited((d) => (d.frames[1].pin = {})), 'frames[1].pin: unknown field'],
    ['frames not an array', edited((d) => (d.frames = {})), 'frames: expected an array, got an object'],
    ['a frame without points', edited((d) => delete d.frames[0].points), 'frames[0].points: missing, expected an object'],
    ['a bad mode', edited((d) => (d.options.mode = 'fast')), 'options.mode: expected "greedy", "refine" or "auto", got a string ("fast")'],
    // Points, pins and flips.
    ['a point with one coordinate', edited((d) => (d.frames[1].points.knee = [975])), 'frames[1].points.knee: expected [u, v], got an array of 1'],
    ['a point as a string', edited((d) => (d.frames[1].points.knee = '975,700')), 'frames[1].points.knee: expected [u, v], got a string ("975,700")'],
    ['a point coordinate as a string', edited((d) => (d.frames[1].points.knee = [975, '700'])), 'frames[1].points.knee[1]: expected a finite number, got a string ("700")'],
    ['a pin with two coordinates', edited((d) => (d.frames[1].pins.hips = [1, 2])), 'frames[1].pins.hips: expected [x, y, z], got an array of 2'],
    ['a point for an unknown joint', edited((d) => (d.frames[1].points.kneee = [1, 2])), 'frames[1].points.kneee: no joint of that name in skeleton.joints'],
    ['a pin for an unknown joint', edited((d) => (d.frames[1].pins.toe = [1, 2, 3])), 'frames[1].pins.toe: no joint of that name in skeleton.joints'],
    ['a "__proto__" point', spec.replace('"hips": [960, 540]', '"__proto__": [960, 540]'), 'frames[0].points.__proto__: no joint of that name in skeleton.joints'],
    ['a flip that is neither toward nor away', edited((d) => (d.frames[1].flips['knee>ankle'] = 'left')), 'frames[1].flips["knee>ankle"]: expected "toward" or "away", got a string ("left")'],
    ['a flip key without ">"', edited((d) => (d.frames[1].flips.knee = 'away')), 'frames[1].flips.knee: expected a segment key "a>b"'],
    [
      'a flip keyed against the skeleton direction',
      edited((d) => (d.frames[1].flips = { 'ankle>knee': 'away' })),
      'frames[1].flips["ankle>knee"]: the skeleton declares this segment as "knee>ankle"; flips are keyed in that direction',
    ],
    ['a flip for joints with no segment', edited((d) => (d.frames[1].flips['hips>ankle'] = 'away')), 'frames[1].flips["hips>ankle"]: no segment joins "hips" and "ankle"'],
    ['a flip naming an unknown joint', edited((d) => (d.frames[1].flips['hips>toe'] = 'away')), 'frames[1].flips["hips>toe"]: unknown joint "toe"'],
    // Non-finite numbers: JSON cannot write them, but an overflowing literal parses as Infinity.
    ['an overflowing point coordinate', spec.replace('"knee": [975, 700]', '"knee": [975, -1e999]'), 'frames[0].points.knee[1]: expected a finite number, got -Infinity (a number too large for a double)'],
    ['an overflowing fovY', spec.replace('"fovY": 35', '"fovY": 1e999'), 'camera.fovY: expected a finite number, got Infinity (a number too large for a double)'],
    ['an overflowing rest coordinate', spec.replace('"rest": [0, 0.1, 0]', '"rest": [0, 1e400, 0]'), 'skeleton.joints[2].rest[1]: expected a finite number, got Infinity (a number too large for a double)'],
    // Skeleton.
    ['a duplicate joint name', edited((d) => (d.skeleton.joints[2].name = 'hips')), 'skeleton.joints[2].name: duplicate joint name "hips" (also skeleton.joints[0])'],
    ['an empty joint name', edited((d) => (d.skeleton.joints[2].name = '')), 'skeleton.joints[2].name: expected a non-empty string'],
    ['a joint name with ">"', edited((d) => (d.skeleton.joints[2].name = 'a>b')), 'skeleton.joints[2].name: must not contain ">", which separates the joints of a segment key "a>b"'],
    ['the joint name "__proto__"', edited((d) => (d.skeleton.joints[2].name = '__proto__')), 'skeleton.joints[2].name: "__proto__" cannot be a joint name'],
    ['a segment to an unknown joint', edited((d) => (d.skeleton.segments[1] = ['knee', 'ankel'])), 'skeleton.segments[1][1]: unknown joint "ankel"'],
    ['a segment joining a joint to itself', edited((d) => (d.skeleton.segments[1] = ['knee', 'knee'])), 'skeleton.segments[1]: joins "knee" to itself'],
    ['a segment repeated backwards', edited((d) => d.skeleton.segments.push(['knee', 'hips'])), 'skeleton.segments[2]: joins "knee" and "hips" again (as skeleton.segments[0] does)'],
    ['a segment without length', edited((d) => (d.skeleton.joints[2].rest = [...d.skeleton.joints[1].rest])), 'skeleton.segments[1]: joins "knee" and "ankle", whose rest positions are 0 apart (at least 0.000001 needed)'],
    ['a segment of three joints', edited((d) => (d.skeleton.segments[1] = ['knee', 'ankle', 'hips'])), 'skeleton.segments[1]: expected ["a", "b"] (two joint names), got an array of 3'],
    ['a zero lock normal', edited((d) => (d.skeleton.joints[0].lock.normal = [0, 0, 0])), 'skeleton.joints[0].lock.normal: is the zero vector, which defines no plane'],
    // Camera.
    ['an unknown projection', edited((d) => (d.camera.projection = 'fisheye')), 'camera.projection: expected "perspective" or "orthographic", got a string ("fisheye")'],
    ['a camera that is not an object', edited((d) => (d.camera = 'cam')), 'camera: expected an object, got a string ("cam")'],
    ['a perspective camera without fovY', edited((d) => delete d.camera.fovY), 'camera.fovY: missing, expected a finite number'],
    ['an orthographic camera without viewHeight', edited((d) => (d.camera.projection = 'orthographic')), 'camera.viewHeight: missing, expected a finite number'],
    ['a zero field of view', edited((d) => (d.camera.fovY = 0)), 'camera.fovY: expected degrees strictly between 0 and 180, got 0'],
    ['a 180° field of view', edited((d) => (d.camera.fovY = 180)), 'camera.fovY: expected degrees strictly between 0 and 180, got 180'],
    ['a zero image width', edited((d) => (d.camera.width = 0)), 'camera.width: expected a positive number of pixels, got 0'],
    ['a negative image height', edited((d) => (d.camera.height = -1)), 'camera.height: expected a positive number of pixels, got -1'],
    ['an image under a pixel wide (the solve overflowed to NaN)', edited((d) => (d.camera.width = 1e-30)), 'camera.width: expected at least 1 pixel, got 1e-30'],
    ['a camera at its target', edited((d) => (d.camera.position = [0, 1, 0])), 'camera.target: equals camera.position, so the camera looks nowhere'],
    ['an up vector along the view', edited((d) => (d.camera.up = [0, 0, -3])), 'camera.up: is zero or parallel to the viewing direction (target - position)'],
    [
      'a zero view height',
      edited((d) => {
        d.camera.projection = 'orthographic';
        delete d.camera.fovY;
        d.camera.viewHeight = 0;
      }),
      'camera.viewHeight: expected a positive number, got 0',
    ],
  ];
  it.each(cases)('refuses %s', (_, text, message) => {
    expect(errorOf(text)).toBe(message);
  });

  const syntax: [string, string, string][] = [
    ['an empty file', '', 'not valid JSON: line 1, column 1: unexpected end of text (expected a value)'],
    ['a truncated file', spec.slice(0, 40), 'not valid JSON: line 3, column 6: unexpected end of text (unterminated string)'],
    ['a trailing comma', '{"format": "flipbook3d.lift/1",\n}', 'not valid JSON: line 2, column 1: expected a property name in double quotes'],
    ['a missing colon', '{"format" 1}', "not valid JSON: line 1, column 11: expected ':' after a property name"],
    ['a leading zero', '{\n  "a": 01\n}', 'not valid JSON: line 2, column 8: malformed number'],
    ['text after the value', '{} x', 'not valid JSON: line 1, column 4: unexpected text after the end of the JSON value'],
  ];
  it.each(syntax)('refuses %s as JSON with its line and column', (_, text, message) => {
    expect(errorOf(text)).toBe(message);
  });
});

describe('parseLift never throws', () => {
  const base = JSON.parse(spec);
  const pathsOf = (v: unknown, path: (string | number)[] = [], out: (string | number)[][] = []) => {
    out.push(path);
    if (Array.isArray(v)) v.forEach((x, i) => pathsOf(x, [...path, i], out));
    else if (v && typeof v === 'object') for (const [k, x] of Object.entries(v)) pathsOf(x, [...path, k], out);
    return out;
  };

  const mutate = (doc: any, path: (string | number)[], op: { kind: 'set'; value: unknown } | { kind: 'delete' } | { kind: 'rename'; key: string }) => {
    if (path.length === 0) return op.kind === 'set' ? op.value : doc;
    let parent = doc;
    for (const key of path.slice(0, -1)) parent = parent[key];
    const last = path[path.length - 1];
    if (op.kind === 'set') parent[last] = op.value;
    else if (op.kind === 'delete') Array.isArray(parent) ? parent.splice(Number(last), 1) : delete parent[last];
    else if (!Array.isArray(parent)) {
      parent[op.key] = parent[last];
      if (op.key !== last) delete parent[last];
    }
    return doc;
  };
  const op = fc.oneof(
    fc.record({ kind: fc.constant('set' as const), value: fc.jsonValue({ maxDepth: 3 }) }),
    fc.record({ kind: fc.constant('delete' as const) }),
    fc.record({ kind: fc.constant('rename' as const), key: fc.oneof(fc.string(), fc.constantFrom('__proto__', 'constructor', 'knee', 'hips>knee', 'knee>hips', 'toString')) }),
  );

  it('answers any structural mutation of the spec example with a value or a message', () => {
    fc.assert(
      fc.property(fc.array(fc.tuple(fc.nat(), op), { minLength: 1, maxLength: 4 }), (edits) => {
        let doc = structuredClone(base);
        for (const [pick, o] of edits) {
          const paths = pathsOf(doc);
          doc = mutate(doc, paths[pick % paths.length], o);
        }
        const r = parseLift(JSON.stringify(doc) ?? 'undefined');
        if (r.ok) {
          expect(r.value.frames.length).toBe(Array.isArray(doc.frames) ? doc.frames.length : -1);
          for (const f of r.value.frames) for (const t of f.targets) if (t) expect(t.every(Number.isFinite)).toBe(true);
        } else expect(r.error).toMatch(/^\S.*: \S/);
      }),
      { seed: 20261213, numRuns: 600 },
    );
  });

  it('answers any text-level splice of the spec example with a value or a message', () => {
    fc.assert(
      fc.property(fc.nat(spec.length), fc.nat(8), fc.string({ maxLength: 6 }), (at, cut, insert) => {
        const text = spec.slice(0, at) + insert + spec.slice(at + cut);
        const r = parseLift(text);
        if (!r.ok) expect(r.error).toMatch(/^\S.*: \S/);
      }),
      { seed: 1991, numRuns: 600 },
    );
  });
});
