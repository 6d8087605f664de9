#!/usr/bin/env python3
"""Trajectron++ predictions -> trajfuse baseline predictions JSONL.

Run it in your Trajectron++ environment (python3 with numpy; Trajectron++'s
own classes only if your pickle holds its Node objects). See docs/datasets.md.

Input: the dict that Trajectron++'s ``trajectron.predict(scene, timesteps, ph, ...)``
returns, ``{timestep: {node: samples}}``, saved with pickle (or as JSON with
string node keys), either for one scene (give --scene) or as
``{scene_name: {timestep: {node: samples}}}``.

- timestep: key frame index within the scene (0 = the scene's first key
  frame); the sample's "now". trajfuse time t_ms = timestep * 500.
- node: a Trajectron++ Node (``.id``, ``.type.name``), or its string
  ``"VEHICLE/<instance_token>"``, or the bare instance token. Only VEHICLE
  nodes are written; the robot node ``ego`` is skipped.
- samples: positions in the scene's frame, any of these shapes:
  [1, S, T, 2] (predict's output), [S, 1, T, 2], [S, T, 2], [T, 2].
  Each of the S samples becomes one mode with probability 1 / S (Trajectron++'s
  samples are equally likely; with gmm_mode / z_mode S = 1). T >= --horizon;
  only the first --horizon steps are kept.
- scene name: "scene-0061" or Trajectron++'s numeric "61" (-> "scene-0061").
- offset: Trajectron++'s nuScenes preprocessing shifts each scene by
  (x_min, y_min); the offset is added back so positions are global, as in
  trajfuse's samples (--offset X Y, or --offsets FILE with {scene: [x, y]}).

Output, one line per (scene, timestep, node), sorted:
  {"id": "<scene>/<instance_token>/<timestep*500>", "modes": [[[x, y] x T] x S], "probs": [1/S x S]}
"""
import argparse
import json
import os
import pickle
import sys

import numpy as np

DT_MS = 500
HORIZON = 6


class InputError(Exception):
    pass


def scene_name(name):
    """'61' or 61 -> 'scene-0061'; names already spelled out stay."""
    text = str(name)
    return "scene-%04d" % int(text) if text.isdigit() else text


def node_identity(node):
    """(type name or None, node id) for a Node object or its string form."""
    if hasattr(node, "id"):
        node_type = getattr(node, "type", None)
        return (getattr(node_type, "name", None) if node_type is not None else None), str(node.id)
    text = str(node)
    if "/" in text:
        node_type, node_id = text.split("/", 1)
        return node_type, node_id
    return None, text


def modes_of(samples, horizon, where):
    a = np.asarray(samples, dtype=float)
    if a.ndim == 4:
        if a.shape[0] == 1:
            a = a[0]
        elif a.shape[1] == 1:
            a = a[:, 0]
        else:
            raise InputError("%s: a 4-d samples array must be [1, S, T, 2] or [S, 1, T, 2], got %s" % (where, a.shape))
    if a.ndim == 2:
        a = a[np.newaxis]
    if a.ndim != 3 or a.shape[2] != 2:
        raise InputError("%s: samples must end in [T, 2], got shape %s" % (where, np.shape(samples)))
    if a.shape[1] < horizon:
        raise InputError("%s: %d predicted steps, need %d" % (where, a.shape[1], horizon))
    a = a[:, :horizon]
    if not np.all(np.isfinite(a)):
        raise InputError("%s: non-finite predicted position" % where)
    return a


def convert(predictions, scene, offset=(0.0, 0.0), horizon=HORIZON, dt_ms=DT_MS):
    """One scene's {timestep: {node: samples}} -> list of trajfuse prediction records."""
    name = scene_name(scene)
    ox, oy = float(offset[0]), float(offset[1])
    records = []
    for timestep, nodes in predictions.items():
        ts = int(timestep)
        for node, samples in nodes.items():
            node_type, node_id = node_identity(node)
            if node_id == "ego" or (node_type is not None and node_type != "VEHICLE"):
                continue
            where = "scene %s timestep %d node %s" % (name, ts, node_id)
            modes = modes_of(samples, horizon, where)
            count = modes.shape[0]
            records.append({
                "id": "%s/%s/%d" % (name, node_id, ts * dt_ms),
                "modes": [[[float(p[0]) + ox, float(p[1]) + oy] for p in mode] for mode in modes],
                "probs": [1.0 / count] * count,
            })
    return records


def sort_key(record):
    scene, node, t = record["id"].rsplit("/", 2)
    return scene, int(t), node


def write_jsonl(records, path):
    """Sorted, one JSON object a line, written to a temporary name and renamed."""
    records = sorted(records, key=sort_key)
    ids = [r["id"] for r in records]
    if len(set(ids)) != len(ids):
        raise InputError("two predictions for one sample id")
    tmp = "%s.tmp-%d" % (path, os.getpid())
    with open(tmp, "w") as out:
        for r in records:
            out.write(json.dumps(r, allow_nan=False, separators=(",", ":")) + "\n")
    os.replace(tmp, path)
    return len(records)


def load(path):
    if path.endswith(".json"):
        with open(path) as f:
            return json.load(f)
    with open(path, "rb") as f:
        return pickle.load(f)


def is_single_scene(predictions):
    """{timestep: {...}} has integer (or digit-string) timestep keys with dict values of arrays."""
    for key, value in predictions.items():
        if not isinstance(value, dict):
            raise InputError("top-level values must be dicts")
        inner = next(iter(value.values()), None)
        return not isinstance(inner, dict)
    return True


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--predictions", required=True, help="pickle (.pkl) or JSON (.json) of the prediction dict")
    ap.add_argument("--scene", help="scene name when the file holds one scene's dict")
    ap.add_argument("--offset", nargs=2, type=float, metavar=("X", "Y"), help="scene offset (x_min, y_min)")
    ap.add_argument("--offsets", help="JSON {scene: [x_min, y_min]} for a multi-scene file")
    ap.add_argument("--horizon", type=int, default=HORIZON)
    ap.add_argument("--out", required=True, help="predictions JSONL for trajfuse (baseline 'file')")
    args = ap.parse_args(argv)
    try:
        predictions = load(args.predictions)
        if not isinstance(predictions, dict):
            raise InputError("%s: expected a dict" % args.predictions)
        offsets = {}
        if args.offsets:
            with open(args.offsets) as f:
                offsets = {scene_name(k): v for k, v in json.load(f).items()}
        if is_single_scene(predictions):
            if not args.scene:
                raise InputError("%s holds one scene's {timestep: {node: samples}}: give --scene" % args.predictions)
            offset = args.offset or offsets.get(scene_name(args.scene), (0.0, 0.0))
            records = convert(predictions, args.scene, offset, args.horizon)
        else:
            records = []
            for scene, per_scene in predictions.items():
                offset = offsets.get(scene_name(scene), args.offset or (0.0, 0.0))
                records += convert(per_scene, scene, offset, args.horizon)
        count = write_jsonl(records, args.out)
    except (InputError, OSError, ValueError, pickle.UnpicklingError) as e:
        print("trajectron_predictions: error: %s" % e, file=sys.stderr)
        return 2
    print("trajectron_predictions: %d predictions -> %s" % (count, args.out), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
