# Imports headeye's exports into Blender (headless) with Blender's own
# importers and reports what Blender made of them, for the C++ test to
# compare with the model's frames.
#
#   blender -b --factory-startup --python-exit-code 1 \
#       --python blender_readback.py -- OUT.json FILE.gltf|FILE.glb|FILE.bvh...
#
# For each file: the objects (glTF nodes become empties) or bones (BVH
# becomes an armature) named head, leftEye, rightEye, their parents and rest
# offsets from the head in Blender's Z-up world, and for every key of the
# animation the head's yaw and each eye's yaw relative to the head, in
# degrees, read from the evaluated scene (frame_set), not from the file.
# Blender's importers turn the files' Y-up into Z-up, so a yaw about the
# files' +Y is a rotation about Blender's +Z.

import builtins
import json
import math
import os
import sys

import bpy

# Blender 3.4's BVH importer opens its file with mode 'rU', which Python 3.11
# rejects ('U' was removed); universal newlines are the default anyway.
_open = builtins.open


def _open_without_u(file, mode='r', *args, **kwargs):
    if isinstance(mode, str) and 'U' in mode:
        mode = mode.replace('U', '') or 'r'
    return _open(file, mode, *args, **kwargs)


builtins.open = _open_without_u

JOINTS = ('head', 'leftEye', 'rightEye')


def yaw_deg(quaternion):
    """Angle of a rotation about +Z, degrees (the quaternion is pure yaw)."""
    q = quaternion.normalized()
    return math.degrees(2.0 * math.atan2(q.z, q.w))


def off_axis(quaternion):
    q = quaternion.normalized()
    return max(abs(q.x), abs(q.y))


def reset_scene():
    bpy.ops.wm.read_factory_settings(use_empty=True)


def read_gltf(path):
    reset_scene()
    result = bpy.ops.import_scene.gltf(filepath=path)
    if result != {'FINISHED'}:
        raise RuntimeError(f'glTF import of {path} returned {result}')
    scene = bpy.context.scene
    objects = {name: bpy.data.objects.get(name) for name in JOINTS}
    missing = [n for n, o in objects.items() if o is None]
    if missing:
        raise RuntimeError(f'{path}: no objects {missing}')
    head = objects['head']
    frames = set()
    for obj in objects.values():
        if obj.animation_data is None or obj.animation_data.action is None:
            raise RuntimeError(f'{path}: {obj.name} has no animation')
        for fcurve in obj.animation_data.action.fcurves:
            frames.update(k.co.x for k in fcurve.keyframe_points)
    frames = sorted(frames)
    out = {
        'importer': 'import_scene.gltf',
        'scene_fps': scene.render.fps / scene.render.fps_base,
        'key_frames': frames,
        'nodes': {},
        'head_yaw_deg': [],
        'eye_yaw_deg': {'leftEye': [], 'rightEye': []},
        'max_off_axis': 0.0,
    }
    for name, obj in objects.items():
        out['nodes'][name] = {
            'parent': obj.parent.name if obj.parent else None,
        }
    scene.frame_set(int(math.floor(frames[0])))
    for frame in frames:
        whole = int(math.floor(frame))
        scene.frame_set(whole, subframe=frame - whole)
        head_q = head.matrix_world.to_quaternion()
        out['head_yaw_deg'].append(yaw_deg(head_q))
        out['max_off_axis'] = max(out['max_off_axis'], off_axis(head_q))
        for eye in ('leftEye', 'rightEye'):
            rel = head.matrix_world.inverted() @ objects[eye].matrix_world
            out['eye_yaw_deg'][eye].append(yaw_deg(rel.to_quaternion()))
            out['max_off_axis'] = max(out['max_off_axis'],
                                      off_axis(rel.to_quaternion()))
    scene.frame_set(int(math.floor(frames[0])))
    for eye in ('leftEye', 'rightEye'):
        rel = head.matrix_world.inverted() @ objects[eye].matrix_world
        out['nodes'][eye]['offset_from_head'] = list(rel.to_translation())
    return out


def read_bvh(path):
    reset_scene()
    result = bpy.ops.import_anim.bvh(filepath=path, frame_start=1,
                                     use_fps_scale=False)
    if result != {'FINISHED'}:
        raise RuntimeError(f'BVH import of {path} returned {result}')
    scene = bpy.context.scene
    armatures = [o for o in bpy.data.objects if o.type == 'ARMATURE']
    if len(armatures) != 1:
        raise RuntimeError(f'{path}: expected one armature, got {armatures}')
    arm = armatures[0]
    bones = {name: arm.pose.bones.get(name) for name in JOINTS}
    missing = [n for n, b in bones.items() if b is None]
    if missing:
        raise RuntimeError(f'{path}: no bones {missing}')
    action = arm.animation_data.action if arm.animation_data else None
    if action is None:
        raise RuntimeError(f'{path}: the armature has no animation')
    first, last = (int(round(x)) for x in action.frame_range)
    out = {
        'importer': 'import_anim.bvh',
        'scene_fps': scene.render.fps / scene.render.fps_base,
        'key_frames': list(range(first, last + 1)),
        'nodes': {},
        'head_yaw_deg': [],
        'eye_yaw_deg': {'leftEye': [], 'rightEye': []},
        'max_off_axis': 0.0,
    }
    world = arm.matrix_world

    def delta(name):
        # World-space rotation of a bone from its rest pose.
        pose = (world @ bones[name].matrix).to_3x3().normalized()
        rest = (world @ bones[name].bone.matrix_local).to_3x3().normalized()
        return (pose @ rest.inverted()).to_quaternion()

    for name, bone in bones.items():
        out['nodes'][name] = {
            'parent': bone.parent.name if bone.parent else None,
        }
    head_rest = world @ bones['head'].bone.head_local
    for eye in ('leftEye', 'rightEye'):
        offset = (world @ bones[eye].bone.head_local) - head_rest
        out['nodes'][eye]['offset_from_head'] = list(offset)
    for frame in out['key_frames']:
        scene.frame_set(frame)
        head_q = delta('head')
        out['head_yaw_deg'].append(yaw_deg(head_q))
        out['max_off_axis'] = max(out['max_off_axis'], off_axis(head_q))
        for eye in ('leftEye', 'rightEye'):
            rel = head_q.inverted() @ delta(eye)
            out['eye_yaw_deg'][eye].append(yaw_deg(rel))
            out['max_off_axis'] = max(out['max_off_axis'], off_axis(rel))
    return out


def main():
    argv = sys.argv[sys.argv.index('--') + 1:] if '--' in sys.argv else []
    if len(argv) < 2:
        raise SystemExit('usage: blender -b --python blender_readback.py -- '
                         'OUT.json FILE...')
    out_path, files = argv[0], argv[1:]
    report = {'blender': bpy.app.version_string, 'files': {}}
    for path in files:
        ext = os.path.splitext(path)[1].lower()
        reader = read_bvh if ext == '.bvh' else read_gltf
        report['files'][os.path.basename(path)] = reader(path)
    with _open(out_path, 'w') as f:
        json.dump(report, f)


main()
