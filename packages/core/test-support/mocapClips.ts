/// <reference types="node" />
/**
 * Test and benchmark helper: the shared CMU clips listed in `shared/data/mocap/index.csv`.
 * Lives outside `src/` because it reads files (node:fs); core itself stays pure.
 * `shared/` sits beside the repository clone (`<repo>/../shared`), locally and in CI.
 */
import { existsSync, readFileSync } from 'node:fs';
import { dirname, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

/** Skeleton naming family of a clip, by its source repository (see SOURCES.md). */
export type MocapFamily = 'cgspeed-motionbuilder' | 'cgspeed-3dsmax' | 'daz' | 'iclone' | 'asf-names' | 'makehuman';

/** One row of index.csv, with the fields tests and benchmarks use. */
export interface MocapClip {
  /** Path relative to the mocap folder, e.g. `yuki-koyama__bvh11/cmu_131_01_start_walk_stop.bvh`. */
  file: string;
  /** Absolute path. */
  path: string;
  family: MocapFamily;
  description: string;
  frames: number;
  /** Seconds per frame in the file's header (wrong for the salsa and MakeHuman files). */
  headerFrameTime: number;
  /** The real capture rate, frames per second. */
  trueFps: number;
  /** Joints and End Sites, per index.csv. */
  joints: number;
  endSites: number;
  channels: number;
  root: string;
  sizeBytes: number;
}

const repoRoot = resolve(dirname(fileURLToPath(import.meta.url)), '../../..');
/** The mocap folder: `<repo>/../shared/data/mocap`. */
export const MOCAP_DIR = resolve(repoRoot, '../shared/data/mocap');

/** Family of a clip by its file path: the source repository fixes the rig, except DragonForged's RL_BoneRoot variant (same CC names). */
function familyOf(file: string): MocapFamily {
  if (file.startsWith('yuki-koyama__bvh11/')) return 'cgspeed-3dsmax';
  if (file.startsWith('facebookresearch__fairmotion/') || file.startsWith('TMoCo__InverseKinematics/')) return 'cgspeed-motionbuilder';
  if (file.startsWith('papagina__')) return 'daz';
  if (file.startsWith('DragonForgedTheArtist__')) return 'iclone';
  if (file.endsWith('_asfnames.bvh')) return 'asf-names';
  if (file.endsWith('_makehuman.bvh')) return 'makehuman';
  throw new Error(`mocapClips: no family known for ${file}`);
}

/** Splits one CSV line with double-quoted fields ("" escapes a quote). */
function splitCsvLine(line: string): string[] {
  const fields: string[] = [];
  let field = '';
  let quoted = false;
  for (let i = 0; i < line.length; i++) {
    const ch = line[i];
    if (quoted) {
      if (ch === '"' && line[i + 1] === '"') {
        field += '"';
        i++;
      } else if (ch === '"') quoted = false;
      else field += ch;
    } else if (ch === '"') quoted = true;
    else if (ch === ',') {
      fields.push(field);
      field = '';
    } else field += ch;
  }
  fields.push(field);
  return fields;
}

/** Every clip in index.csv, in its order. Throws if the shared folder is missing. */
export function listMocapClips(): MocapClip[] {
  const index = resolve(MOCAP_DIR, 'index.csv');
  if (!existsSync(index)) throw new Error(`mocapClips: ${index} not found (shared/ must sit beside the repo)`);
  const [header, ...rows] = readFileSync(index, 'utf8').split(/\r?\n/).filter((l) => l.trim() !== '');
  const names = splitCsvLine(header);
  return rows.map((row) => {
    const cells = splitCsvLine(row);
    const get = (name: string): string => {
      const i = names.indexOf(name);
      if (i < 0 || cells[i] === undefined) throw new Error(`mocapClips: index.csv has no column "${name}"`);
      return cells[i];
    };
    const file = get('file');
    return {
      file,
      path: resolve(MOCAP_DIR, file),
      family: familyOf(file),
      description: get('description'),
      frames: Number(get('frames')),
      headerFrameTime: Number(get('header_frame_time_s')),
      trueFps: Number(get('true_fps')),
      joints: Number(get('joints')),
      endSites: Number(get('end_sites')),
      channels: Number(get('channels')),
      root: get('root'),
      sizeBytes: Number(get('size_bytes')),
    };
  });
}

/** The text of a clip. */
export function readMocapClip(clip: MocapClip): string {
  return readFileSync(clip.path, 'utf8');
}
