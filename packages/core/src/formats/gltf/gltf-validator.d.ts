// Types for the parts of the Khronos validator (npm `gltf-validator`, untyped) the tests use.
declare module 'gltf-validator' {
  interface ValidationMessage {
    code: string;
    message: string;
    /** 0 error, 1 warning, 2 info, 3 hint. */
    severity: number;
    pointer?: string;
  }
  interface ValidationReport {
    issues: { numErrors: number; numWarnings: number; numInfos: number; numHints: number; messages: ValidationMessage[] };
  }
  const validator: {
    validateBytes(data: Uint8Array, options?: Record<string, unknown>): Promise<ValidationReport>;
    validateString(json: string, options?: Record<string, unknown>): Promise<ValidationReport>;
  };
  export default validator;
}
