import type { Verb } from './verb.ts';
import { exportVerb } from './verbs/export.ts';
import { fromBvhVerb } from './verbs/fromBvh.ts';
import { importKeypointsVerb } from './verbs/importKeypoints.ts';
import { liftVerb } from './verbs/lift.ts';

/** Every verb of `flipbook3d`, in the order the help lists them. Add a verb: one file in verbs/, one line here. */
export const VERBS: readonly Verb[] = [liftVerb, exportVerb, fromBvhVerb, importKeypointsVerb];
