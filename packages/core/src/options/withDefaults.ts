/**
 * `options` over `defaults`, an option given as undefined taking its default: a caller passing an
 * optional value through (`{ fps: options.fps }`, a form field left empty) means "not given", and
 * a plain spread put undefined where a number was expected.
 *
 * @example withDefaults({ fps: 24, scale: 1 }, { fps: undefined, scale: 2 }) // { fps: 24, scale: 2 }
 */
export function withDefaults<T extends object>(defaults: T, options: Partial<T>): T {
  return { ...defaults, ...(Object.fromEntries(Object.entries(options).filter(([, v]) => v !== undefined)) as Partial<T>) };
}
