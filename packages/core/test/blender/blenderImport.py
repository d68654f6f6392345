"""Imports Flipbook3D's BVH and glTF exports in Blender and dumps every bone head per frame.

Run: blender -b --factory-startup --python-exit-code 2 --python blenderImport.py -- IN.json OUT.json
IN.json: {"bvh": path, "gltf": path, "fps": n, "frames": n}
OUT.json: {"bvh": {bone: [[x, y, z] per frame]}, "gltf": {...}} in Blender world coordinates (Z up).
"""
import builtins
import json
import sys

import bpy
import numpy as np

# Blender 3.4's BVH importer opens files with mode 'rU', which Python 3.11 refuses.
_open = builtins.open


def _open_without_u(file, mode='r', *args, **kwargs):
    return _open(file, mode.replace('U', ''), *args, **kwargs)


builtins.open = _open_without_u
# Blender 3.4's glTF importer still uses np.bool, removed in NumPy 1.24.
if not hasattr(np, 'bool'):
    np.bool = bool


def clear_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def armature():
    arms = [o for o in bpy.context.scene.objects if o.type == 'ARMATURE']
    if len(arms) != 1:
        raise RuntimeError(f'expected one armature, found {len(arms)}')
    return arms[0]


def sample(arm, first_frame, count):
    scene = bpy.context.scene
    out = {b.name: [] for b in arm.pose.bones}
    for f in range(count):
        scene.frame_set(first_frame + f)
        for b in arm.pose.bones:
            p = arm.matrix_world @ b.head
            out[b.name].append([p.x, p.y, p.z])
    return out


def main():
    args = sys.argv[sys.argv.index('--') + 1:]
    with _open(args[0]) as f:
        job = json.load(f)
    result = {}

    clear_scene()
    bpy.context.scene.render.fps = int(round(job['fps']))
    bpy.ops.import_anim.bvh(filepath=job['bvh'], frame_start=1, use_fps_scale=False, rotate_mode='NATIVE',
                            axis_forward='-Z', axis_up='Y', global_scale=1.0)
    result['bvh'] = sample(armature(), 1, job['frames'])

    clear_scene()
    bpy.context.scene.render.fps = int(round(job['fps']))
    bpy.ops.import_scene.gltf(filepath=job['gltf'])
    arm = armature()
    action = arm.animation_data.action
    result['gltf'] = sample(arm, int(round(action.frame_range[0])), job['frames'])

    with _open(args[1], 'w') as f:
        json.dump(result, f)


main()
