#!/usr/bin/env bash
# Regenerates the seed corpus tests/fuzz/corpus/ (tests/fuzz/README.md) from
# the repository's configs and a short simulation, with a built trajfuse and
# fuzz_nuscenes (for the fixture's tables):
#   tests/fuzz/make-corpus.sh BUILD_DIR FUZZ_BUILD_DIR
# Seeds are kept small (a few records, networks of 8 hidden units): libFuzzer
# mutates faster on short inputs, and every field kind is still present.
set -euo pipefail
build=${1:?usage: make-corpus.sh BUILD_DIR FUZZ_BUILD_DIR}
fuzz_build=${2:?usage: make-corpus.sh BUILD_DIR FUZZ_BUILD_DIR}
root=$(cd "$(dirname "$0")/../.." && pwd)
cli="$build/apps/trajfuse"
out="$root/tests/fuzz/corpus"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
rm -rf "$out"
mkdir -p "$out"/{fuzz_samples,fuzz_predictions,fuzz_checkpoints,fuzz_configs,fuzz_tracks_csv,fuzz_nuscenes}

# A selector byte, then a file: the seeds of the targets that serve several readers.
seed() { { printf "\\x$(printf %02x "$2")"; cat "$3"; } > "$out/$1/$4"; }

# Samples, baseline predictions and fused records of a 20 s highway run.
"$cli" simulate --scenario "$root/scenarios/highway.yaml" --seed 1 --duration 20 --out "$work/sim" --quiet > /dev/null
head -n 40 "$work/sim/samples.jsonl" > "$work/all.jsonl"
head -n 30 "$work/all.jsonl" > "$work/train.jsonl"
tail -n 10 "$work/all.jsonl" > "$work/heldout.jsonl"
head -n 3 "$work/sim/samples.jsonl" > "$out/fuzz_samples/highway.jsonl"
cp "$root/examples/histories.jsonl" "$out/fuzz_samples/histories.jsonl"
"$cli" predict --predictor cv --samples "$work/all.jsonl" --out "$work/cv.jsonl" > /dev/null
head -n 3 "$work/cv.jsonl" > "$out/fuzz_predictions/cv.jsonl"

# Checkpoints of both kinds with 8 hidden units, trained one epoch.
sed 's/hidden: \[128, 128\]/hidden: [8]/' "$root/configs/fusion.yaml" > "$work/fusion.yaml"
sed 's/hidden: \[128, 128\]/hidden: [8]/' "$root/configs/context_net.yaml" > "$work/context_net.yaml"
"$cli" train-fusion --config "$work/fusion.yaml" --train "$work/train.jsonl" --heldout "$work/heldout.jsonl" \
  --baseline "$work/cv.jsonl" --epochs 1 --out "$work/fusion.json" --quiet > /dev/null
"$cli" train-baseline --config "$work/context_net.yaml" --train "$work/train.jsonl" --heldout "$work/heldout.jsonl" \
  --epochs 1 --out "$work/context_net.json" --quiet > /dev/null
seed fuzz_checkpoints 0 "$work/fusion.json" fusion.json
seed fuzz_checkpoints 1 "$work/context_net.json" context_net.json
"$cli" fuse --model "$work/fusion.json" --samples "$work/train.jsonl" --baseline "$work/cv.jsonl" --out "$work/fused.jsonl" --quiet
head -n 3 "$work/fused.jsonl" > "$out/fuzz_predictions/fused.jsonl"

# Every config reader, in fuzz_configs.cpp's order, on the shipped file.
configs=(predictor.yaml fusion.yaml context_net.yaml baselines.yaml import.yaml eval.yaml eval.yaml sim.yaml
  closed_loop.yaml ../scenarios/highway.yaml regression.yaml stress.yaml run.yaml sweeps/smoke.yaml)
for i in "${!configs[@]}"; do
  seed fuzz_configs "$i" "$root/configs/${configs[$i]}" "$(printf %02d "$i")-$(basename "${configs[$i]}")"
done
seed fuzz_configs 9 "$root/scenarios/conflict_highway_brake.yaml" 09-conflict_highway_brake.yaml

# Track CSV (the simulation's, 12 rows) and a generic INTERACTION-style CSV.
head -n 13 "$work/sim/tracks.csv" > "$work/tracks.csv"
seed fuzz_tracks_csv 0 "$work/tracks.csv" tracks.csv
printf 'track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n' > "$work/generic.csv"
for k in 0 1 2 3 4 5 6 7 8 9 10 11; do
  printf '1,%d,%d,car,%d.0,0.5,10.0,0.0,0.0,4.5,1.8\n2,%d,%d,car,0.0,%d.5,0.0,5.0,1.5708,4.2,1.7\n' \
    "$k" $((k * 100)) "$k" "$k" $((k * 100)) "$k" >> "$work/generic.csv"
done
seed fuzz_tracks_csv 1 "$work/generic.csv" generic.csv

# The nuScenes fixture's tables, one seed per table (fuzz_nuscenes writes them on its first input).
printf "\\x00" > "$work/empty"
mkdir -p "$work/nu"
TMPDIR="$work/nu" "$fuzz_build/tests/fuzz/fuzz_nuscenes" "$work/empty" > /dev/null 2>&1
tables=(category attribute instance log scene sample sensor calibrated_sensor sample_data ego_pose sample_annotation)
for i in "${!tables[@]}"; do
  seed fuzz_nuscenes "$i" "$(ls -d "$work"/nu/trajfuse-fuzz-*)/nuscenes/v1.0-mini/${tables[$i]}.json" "${tables[$i]}.json"
done
du -sh "$out"
