import type { Verb } from './verb.ts';
import { liftVerb } from './verbs/lift.ts';

/** Every verb of `flipbook3d`, in the order the help lists them. Add a verb: one file in verbs/, one line here. */
export const VERBS: readonly Verb[] = [liftVerb];
