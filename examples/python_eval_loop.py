"""trajfuse inside a Python evaluation loop, the way Trajectron++ users write
one: for each scene, for each timestep, gather the agents present, predict with
numpy arrays in and out, score against the ground truth.

  PYTHONPATH=build-lib/python /usr/bin/python3 examples/python_eval_loop.py \
      --samples heldout.jsonl --fusion-model fusion.json \
      [--baseline cv | --baseline context_net --checkpoint context_net.json |
       --baseline file --predictions baseline.jsonl]

Samples are the trajfuse samples JSONL (`trajfuse import`, `trajfuse simulate`);
any source of (N, 8, 2) histories and (N, 6, 2) futures works the same way.
"""
import argparse
import collections
import json

import numpy as np

import trajfuse


def load_scenes(path):
    """scene -> timestep -> list of samples (the agents present at that step)."""
    scenes = collections.defaultdict(lambda: collections.defaultdict(list))
    with open(path) as f:
        for line in f:
            s = json.loads(line)
            scenes[s["scene"]][s["t"]].append(s)
    return scenes


def ade_fde(pred, truth):
    err = np.linalg.norm(pred - truth, axis=-1)  # (N, T)
    return err.mean(axis=1), err[:, -1]


def main():
    ap = argparse.ArgumentParser(description="trajfuse in a per-scene, per-timestep evaluation loop")
    ap.add_argument("--samples", required=True)
    ap.add_argument("--fusion-model", help="fusion checkpoint (trajfuse train-fusion); "
                                           "without it the most probable EKF mode is scored")
    ap.add_argument("--baseline", default="cv", choices=["cv", "context_net", "file"])
    ap.add_argument("--checkpoint", default="", help="for context_net")
    ap.add_argument("--predictions", default="", help="for file: baseline predictions JSONL")
    args = ap.parse_args()

    baseline = trajfuse.Predictor(args.baseline, args.checkpoint, file=args.predictions)
    fusion = trajfuse.FusionModel.load(args.fusion_model) if args.fusion_model else None
    scores = collections.defaultdict(list)  # method -> per-agent ADEs, FDEs

    for scene, steps in sorted(load_scenes(args.samples).items()):
        for t, agents in sorted(steps.items()):
            agents = [a for a in agents if len(a["future"]) == 6]  # scored agents need a full future
            if not agents:
                continue
            histories = np.array([a["history"] for a in agents], dtype=np.float64)  # (N, 8, 2)
            futures = np.array([a["future"] for a in agents], dtype=np.float64)     # (N, 6, 2)
            # Neighbours, map and ego plan travel as the sample's own dicts.
            context = [{k: v for k, v in a.items() if k not in ("history", "future")} for a in agents]

            modes, probs = baseline.predict(histories, context=context)  # (N, K, 6, 2), (N, K)
            c0 = modes[np.arange(len(agents)), probs.argmax(axis=1)]      # most probable mode
            results = {"baseline": c0}
            if fusion is not None:
                _, fused = fusion.fuse(histories, c0)
                results["fused"] = fused
            else:
                cand = trajfuse.candidates(histories)
                best = cand["mode_probs"].argmax(axis=1)
                results["ekf_most_probable"] = cand["candidates"][np.arange(len(agents)), best]
            for name, pred in results.items():
                ade, fde = ade_fde(pred, futures)
                scores[name].append((ade, fde))

    for name, parts in scores.items():
        ade = np.concatenate([p[0] for p in parts])
        fde = np.concatenate([p[1] for p in parts])
        print("%-18s agents %6d  ADE %.4f m  FDE %.4f m" % (name, ade.size, ade.mean(), fde.mean()))


if __name__ == "__main__":
    main()
