"""Builds small character rigs unlike the CMU clips, animates them and exports each with the BVH
exporter's default settings, with every bone's world head and tail per frame beside it.

Run: blender -b --factory-startup --python-exit-code 2 --python blenderRigs.py -- OUTDIR
Writes OUTDIR/<rig>.bvh and OUTDIR/<rig>.json ({"frames": [{bone: {"head", "tail"}}]}, Blender's
world space, Z up), for the rigs:
- connected: hips 1 m up, every other bone connected to its parent, so only the root has
  position channels;
- root-walks-hips: a root bone on the floor, the hips (not connected) walking above it, the rest
  connected: the hips' channels walk 2 m;
- twist-bone: thighs and shoulders not connected, plus a bone whose head sits on the hips' head.
"""
import math
import os
import sys

import bpy
import json
from mathutils import Euler, Vector

FRAMES = 20


def biped(connected):
    # (name, parent, head, tail, connected to its parent)
    return [
        ('hips', None, (0, 0, 1.0), (0, 0, 1.1), False),
        ('spine', 'hips', (0, 0, 1.1), (0, 0, 1.3), True),
        ('chest', 'spine', (0, 0, 1.3), (0, 0, 1.45), True),
        ('head', 'chest', (0, 0, 1.45), (0, 0, 1.7), True),
        ('upper_arm.L', 'chest', (0, 0, 1.45) if connected else (0.18, 0, 1.42), (0.45, 0, 1.42), connected),
        ('forearm.L', 'upper_arm.L', (0.45, 0, 1.42), (0.70, 0, 1.42), True),
        ('upper_arm.R', 'chest', (0, 0, 1.45) if connected else (-0.18, 0, 1.42), (-0.45, 0, 1.42), connected),
        ('forearm.R', 'upper_arm.R', (-0.45, 0, 1.42), (-0.70, 0, 1.42), True),
        ('thigh.L', 'hips', (0, 0, 1.1) if connected else (0.1, 0, 0.95), (0.1, 0.01, 0.52), connected),
        ('shin.L', 'thigh.L', (0.1, 0.01, 0.52), (0.1, 0, 0.08), True),
        ('thigh.R', 'hips', (0, 0, 1.1) if connected else (-0.1, 0, 0.95), (-0.1, 0.01, 0.52), connected),
        ('shin.R', 'thigh.R', (-0.1, 0.01, 0.52), (-0.1, 0, 0.08), True),
    ]


RIGS = {
    'connected': (biped(True), 'hips'),
    'root-walks-hips': ([('root', None, (0, 0, 0), (0, 0.3, 0), False)] + [(n, p or 'root', h, t, c) for (n, p, h, t, c) in biped(True)], 'hips'),
    'twist-bone': (biped(False) + [('hips_twist', 'hips', (0, 0, 1.0), (0, 0.1, 1.0), False)], 'hips'),
}

# Bone: (axis, amplitude in degrees, phase) of a swing about its own axis.
SWINGS = {'hips': (1, 10, 0), 'spine': (0, 8, 0.5), 'chest': (2, 12, 1), 'head': (0, 15, 0.3),
          'upper_arm.L': (2, 40, 0), 'forearm.L': (2, 30, 0.7), 'upper_arm.R': (2, 40, math.pi), 'forearm.R': (0, 25, 1.7),
          'thigh.L': (0, 30, 0), 'shin.L': (0, 35, 0.8), 'thigh.R': (0, 30, math.pi), 'shin.R': (0, 35, math.pi + 0.8),
          'hips_twist': (2, 20, 0.4)}


def build(name, bones, walker, out):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.frame_start, scene.frame_end = 1, FRAMES
    arm = bpy.data.armatures.new(name)
    obj = bpy.data.objects.new(name, arm)
    scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    bpy.ops.object.mode_set(mode='EDIT')
    for (bone, parent, head, tail, connected) in bones:
        edit = arm.edit_bones.new(bone)
        edit.head, edit.tail = Vector(head), Vector(tail)
        if parent:
            edit.parent = arm.edit_bones[parent]
            edit.use_connect = connected
    bpy.ops.object.mode_set(mode='POSE')
    for f in range(1, FRAMES + 1):
        s = (f - 1) / (FRAMES - 1)
        phase = 4 * math.pi * s
        for pose in obj.pose.bones:
            pose.rotation_mode = 'XYZ'
            angles = [0.0, 0.0, 0.0]
            if pose.name in SWINGS:
                axis, amplitude, shift = SWINGS[pose.name]
                angles[axis] = math.radians(amplitude) * math.sin(phase + shift)
            pose.rotation_euler = Euler(angles, 'XYZ')
            pose.keyframe_insert('rotation_euler', frame=f)
            if pose.name == walker:
                # Two metres along +Y with a sway and a bob; a pose location is in the bone's rest axes.
                pose.location = pose.bone.matrix_local.to_3x3().inverted() @ Vector((0.05 * math.sin(phase), 2.0 * s, 0.03 * math.sin(2 * phase)))
                pose.keyframe_insert('location', frame=f)
    bpy.ops.object.mode_set(mode='OBJECT')
    frames = []
    for f in range(1, FRAMES + 1):
        scene.frame_set(f)
        frames.append({p.name: {'head': list(obj.matrix_world @ p.head), 'tail': list(obj.matrix_world @ p.tail)} for p in obj.pose.bones})
    with open(os.path.join(out, name + '.json'), 'w') as file:
        json.dump({'frames': frames}, file)
    obj.select_set(True)
    bpy.ops.export_anim.bvh(filepath=os.path.join(out, name + '.bvh'), frame_start=1, frame_end=FRAMES)


def main():
    out = sys.argv[sys.argv.index('--') + 1]
    for name, (bones, walker) in RIGS.items():
        build(name, bones, walker, out)


main()
