"""Imports a BVH clip in Blender and exports it again with the BVH exporter's default settings.

Run: blender -b --factory-startup --python-exit-code 2 --python blenderExport.py -- IN.bvh OUT.bvh
The clip is imported Y up (Blender's own space is Z up, so OUT's (x, y, z) is IN's (x, -z, y)),
one scene frame per clip frame, and every scene frame is exported.
"""
import builtins
import sys

import bpy

# Blender 3.4's BVH importer opens files with mode 'rU', which Python 3.11 refuses.
_open = builtins.open


def _open_without_u(file, mode='r', *args, **kwargs):
    return _open(file, mode.replace('U', ''), *args, **kwargs)


builtins.open = _open_without_u


def main():
    source, target = sys.argv[sys.argv.index('--') + 1:]
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_anim.bvh(filepath=source, axis_forward='-Z', axis_up='Y', global_scale=1.0,
                            use_fps_scale=False, update_scene_fps=True, update_scene_duration=True)
    scene = bpy.context.scene
    # Only the frame range is given: root_transform_only and the rest keep their defaults.
    bpy.ops.export_anim.bvh(filepath=target, frame_start=scene.frame_start, frame_end=scene.frame_end)


main()
