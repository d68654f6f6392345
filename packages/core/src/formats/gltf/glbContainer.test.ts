import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { base64Decode, base64Encode } from './glbContainer.ts';

describe('base64', () => {
  it('decodes the RFC 4648 test vectors, with or without padding', () => {
    const vectors: [string, string][] = [['', ''], ['f', 'Zg=='], ['fo', 'Zm8='], ['foo', 'Zm9v'], ['foob', 'Zm9vYg=='], ['fooba', 'Zm9vYmE='], ['foobar', 'Zm9vYmFy']];
    for (const [plain, coded] of vectors) {
      const want = Uint8Array.from(plain, (c) => c.charCodeAt(0));
      expect(base64Decode(coded)).toEqual(want);
      expect(base64Decode(coded.replace(/=+$/, ''))).toEqual(want);
    }
  });

  it('refuses other characters and a lone trailing sextet', () => {
    expect(base64Decode('Zm9v*')).toBeNull();
    expect(base64Decode('Zm9vY')).toBeNull();
    expect(base64Decode('Zm9v\u00e9')).toBeNull();
  });

  it('reads back whatever it writes', () => {
    fc.assert(
      fc.property(fc.uint8Array({ maxLength: 300 }), (bytes) => {
        expect(base64Decode(base64Encode(bytes))).toEqual(bytes);
      }),
      { seed: 20261213, numRuns: 300 },
    );
  });
});
