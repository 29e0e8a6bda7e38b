#!/usr/bin/env python3
# SPDX-License-Identifier: Apache-2.0
"""Packs an ASE scene's snippets as ATEK-EFM WebDataset shards, with real torch.

The samples are what ATEK's EFM preprocessing writes (facebookresearch/ATEK:
atek/data_preprocess/atek_data_sample.py, atek_wds_writer.py, processors/, sample_builders/
efm_sample_builder.py): AtekDataSample.to_flatten_dict() keys (lower-cased, "mfcd#camera-rgb+",
"mtd#", "msdpd#" prefixes), convert_atek_sample_dict_to_wds_dict() (per-frame JPEGs, semi-dense
points stacked with "+stacked" and "points_world_lengths", tensors as torch.save ".pth", strings as
".txt", gt_data as ".json"), and webdataset's ShardWriter naming (shards-%04d.tar, 8 samples per
shard, members "<key>.<field>"). Dtypes as ATEK's processors make them: poses float32 [F, 3, 4],
timestamps int64 ns, points float32 sorted by inv_dist_std per frame with one NaN point for a
frame without observations, calibration float64 (projection_params rescaled to the stored image
size, t_device_camera [3, 4]), camera_valid_radius float32 [1].

Usage: write_atek_shards.py ASE_SCENE_DIR OUT_DIR [--corrupt KIND]
KIND breaks the first sample (for the reader's error tests): missing (no ts_world_device),
dtype (float64 timestamps), shape (lengths of another count), nan_pose, truncate (cut the tar).
"""
import argparse
import csv
import gzip
import io
import json
import os
import tarfile

import torch
from PIL import Image

FRAMES, STRIDE, RESOLUTION, PER_SHARD = 20, 10, 240, 8


def read_csv(path):
    opener = gzip.open if path.endswith('.gz') else open
    with opener(path, 'rt') as f:
        return list(csv.DictReader(f))


def quaternion_matrix(w, x, y, z):
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def matrix3x4(w, x, y, z, t):
    rotation = quaternion_matrix(w, x, y, z)
    return [rotation[r] + [t[r]] for r in range(3)]


def save(tensor):
    buffer = io.BytesIO()
    torch.save(tensor, buffer)  # webdataset's encoder for ".pth"
    return buffer.getvalue()


def rgb_camera(scene):
    calibration = json.load(open(os.path.join(scene, 'calibration.json')))
    camera = next(c for c in calibration['CameraCalibrations'] if c['Label'] == 'camera-rgb')
    width = camera['ImageSize'][0]
    scale = RESOLUTION / width  # projectaria_tools CameraCalibration.rescale
    params = list(camera['Projection']['Params'])
    params[0] *= scale
    params[1] = scale * (params[1] + 0.5) - 0.5
    params[2] = scale * (params[2] + 0.5) - 0.5
    w, (x, y, z) = camera['T_Device_Camera']['UnitQuaternion']
    return {
        'projection_params': torch.tensor(params, dtype=torch.float64),
        't_device_camera': torch.tensor(
            matrix3x4(w, x, y, z, camera['T_Device_Camera']['Translation']), dtype=torch.float64),
        'camera_valid_radius': torch.tensor([camera['ValidRadius'] * scale], dtype=torch.float32),
    }


def jpeg():
    buffer = io.BytesIO()
    Image.new('RGB', (RESOLUTION, RESOLUTION), (90, 120, 150)).save(buffer, 'JPEG', quality=100)
    return buffer.getvalue()


def objects(scene):
    """The scene's static objects as ATEK's obb3 processor stores them: box-centred frames
    T_world_objcenter = T_world_object * Trans((min + max) / 2) and full extents (max - min)."""
    poses_path = os.path.join(scene, 'scene_objects.csv')
    if not os.path.exists(poses_path):
        return []
    boxes = {int(r['object_uid']): r for r in read_csv(os.path.join(scene, '3d_bounding_box.csv'))}
    classes_path = os.path.join(scene, 'object_instances_to_classes.json')
    classes = json.load(open(classes_path)) if os.path.exists(classes_path) else {}
    out = []
    for r in read_csv(poses_path):
        uid = int(r['object_uid'])
        b = boxes[uid]
        low = [float(b[f'p_local_obj_{a}min[m]']) for a in 'xyz']
        high = [float(b[f'p_local_obj_{a}max[m]']) for a in 'xyz']
        centre = [(l + h) / 2 for l, h in zip(low, high)]
        rotation = quaternion_matrix(float(r['q_wo_w']), float(r['q_wo_x']), float(r['q_wo_y']),
                                     float(r['q_wo_z']))
        t = [float(r['t_wo_x[m]']), float(r['t_wo_y[m]']), float(r['t_wo_z[m]'])]
        t_centre = [t[i] + sum(rotation[i][k] * centre[k] for k in range(3)) for i in range(3)]
        out.append((uid, classes.get(str(uid), ''), [h - l for l, h in zip(low, high)],
                    [rotation[i] + [t_centre[i]] for i in range(3)]))
    return sorted(out)


def gt_data(objs, timestamp_ns):
    """EFM GT at one timestamp of the sample (every object: visibility is not simulated):
    gt_data.json keeps the non-tensor leaves, the tensors go to gt_data#<path joined by '+'>.pth."""
    if not objs:
        return {'gt_data.json': b'{}'}
    prefix = f'gt_data#efm_gt+{timestamp_ns}+camera-rgb+'
    names = [o[1] for o in objs]
    return {
        'gt_data.json': json.dumps({'efm_gt': {str(timestamp_ns): {'camera-rgb': {
            'category_names': names}}}}).encode(),
        prefix + 'instance_ids.pth': save(torch.tensor([o[0] for o in objs], dtype=torch.int64)),
        prefix + 'category_ids.pth': save(torch.tensor(
            [sorted(set(names)).index(n) for n in names], dtype=torch.int64)),
        prefix + 'object_dimensions.pth': save(torch.tensor([o[2] for o in objs]).float()),
        prefix + 'ts_world_object.pth': save(torch.tensor([o[3] for o in objs]).float()),
    }


def samples(scene):
    poses = read_csv(os.path.join(scene, 'trajectory.csv'))
    points = {int(p['uid']): p for p in read_csv(os.path.join(scene, 'semidense_points.csv.gz'))}
    seen_at = {}
    for row in read_csv(os.path.join(scene, 'semidense_observations.csv.gz')):
        seen_at.setdefault(int(row['frame_tracking_timestamp_us']), []).append(int(row['uid']))
    camera, image = rgb_camera(scene), jpeg()
    objs = objects(scene)
    sequence = os.path.basename(os.path.normpath(scene))
    for start in range(0, len(poses) - FRAMES + 1, STRIDE):
        frames = poses[start:start + FRAMES]
        stamps_ns = torch.tensor([int(p['tracking_timestamp_us']) * 1000 for p in frames],
                                 dtype=torch.int64)
        ts_world_device = torch.tensor(
            [matrix3x4(float(p['qw_world_device']), float(p['qx_world_device']),
                       float(p['qy_world_device']), float(p['qz_world_device']),
                       [float(p['tx_world_device']), float(p['ty_world_device']),
                        float(p['tz_world_device'])]) for p in frames]).float()
        points_world, dist_std, inv_dist_std = [], [], []
        for p in frames:
            uids = seen_at.get(int(p['tracking_timestamp_us']))
            if not uids:  # MpsSemiDenseProcessor: one NaN point for a frame without observations
                points_world.append(torch.full((1, 3), float('nan')))
                dist_std.append(torch.tensor([float('nan')]))
                inv_dist_std.append(torch.tensor([float('nan')]))
                continue
            rows = sorted(((float(points[u]['inv_dist_std']),
                            [float(points[u]['px_world']), float(points[u]['py_world']),
                             float(points[u]['pz_world'])],
                            float(points[u]['dist_std'])) for u in uids), key=lambda r: r[0])
            points_world.append(torch.stack([torch.tensor(r[1], dtype=torch.float64).float()
                                             for r in rows]))
            dist_std.append(torch.tensor([r[2] for r in rows]))
            inv_dist_std.append(torch.tensor([r[0] for r in rows]))
        sample = {
            'mfcd#camera-rgb+capture_timestamps_ns.pth': save(stamps_ns),
            'mfcd#camera-rgb+frame_ids.pth': save(torch.arange(start, start + FRAMES)),
            'mfcd#camera-rgb+exposure_durations_s.pth': save(torch.full((FRAMES,), 0.004)),
            'mfcd#camera-rgb+gains.pth': save(torch.ones(FRAMES)),
            'mfcd#camera-rgb+camera_label.txt': b'camera-rgb',
            'mfcd#camera-rgb+origin_camera_label.txt': b'camera-slam-left',
            'mfcd#camera-rgb+camera_model_name.txt': b'CameraModelType.FISHEYE624',
            'mtd#ts_world_device.pth': save(ts_world_device),
            'mtd#capture_timestamps_ns.pth': save(stamps_ns),
            'mtd#gravity_in_world.pth': save(torch.tensor([0.0, 0.0, -9.81])),
            'msdpd#capture_timestamps_ns.pth': save(stamps_ns),
            'msdpd#points_world+stacked.pth': save(torch.cat(points_world, dim=0)),
            'msdpd#points_dist_std+stacked.pth': save(torch.cat(dist_std, dim=0)),
            'msdpd#points_inv_dist_std+stacked.pth': save(torch.cat(inv_dist_std, dim=0)),
            'msdpd#points_world_lengths.pth': save(torch.tensor([len(p) for p in points_world],
                                                                dtype=torch.int64)),
            'sequence_name.txt': sequence.encode(),
        }
        sample.update(gt_data(objs, int(stamps_ns[FRAMES // 2])))
        for name, tensor in camera.items():
            sample[f'mfcd#camera-rgb+{name}.pth'] = save(tensor)
        for i in range(FRAMES):
            sample[f'mfcd#camera-rgb+images_{i}.jpeg'] = image
        yield sample


def corrupt(sample, kind):
    if kind == 'missing':
        del sample['mtd#ts_world_device.pth']
    elif kind == 'dtype':
        sample['mtd#capture_timestamps_ns.pth'] = save(torch.zeros(FRAMES, dtype=torch.float64))
    elif kind == 'shape':
        sample['msdpd#points_world_lengths.pth'] = save(torch.zeros(3, dtype=torch.int64))
    elif kind == 'nan_pose':
        poses = torch.zeros(FRAMES, 3, 4)
        poses[:, 0, 0] = float('nan')
        sample['mtd#ts_world_device.pth'] = save(poses)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument('scene')
    parser.add_argument('out')
    parser.add_argument('--corrupt', choices=['missing', 'dtype', 'shape', 'nan_pose', 'truncate'])
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    prefix = 'AriaSyntheticEnvironment_' + os.path.basename(os.path.normpath(args.scene))
    shard = None
    for index, sample in enumerate(samples(args.scene)):
        if index == 0 and args.corrupt and args.corrupt != 'truncate':
            corrupt(sample, args.corrupt)
        if index % PER_SHARD == 0:
            if shard:
                shard.close()
            shard = tarfile.open(os.path.join(args.out, f'shards-{index // PER_SHARD:04d}.tar'), 'w')
        key = f'{prefix}_AtekDataSample_{index:06d}'
        for field, data in sample.items():
            info = tarfile.TarInfo(f'{key}.{field}')
            info.size, info.mode, info.mtime = len(data), 0o444, 0
            info.uname = info.gname = 'bigdata'
            shard.addfile(info, io.BytesIO(data))
    shard.close()
    if args.corrupt == 'truncate':
        path = os.path.join(args.out, 'shards-0000.tar')
        data = open(path, 'rb').read()
        open(path, 'wb').write(data[: len(data) // 3])


if __name__ == '__main__':
    main()
