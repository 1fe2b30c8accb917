#!/usr/bin/env bash
# Trains the shipped FFD and the results tables' runs on the bare GPU machine (CUDA, LibTorch,
# CMake; none of our Debian packages): docs/results.md says which run made which number.
#   bash scripts/device_train.sh prepare   build ffdtb (renders) and ffd_train, render datasets, bench
#                                          (build and render alone are steps too; ONLY="a b" and
#                                          RENDER_ARGS="..." narrow and extend the renders)
#   bash scripts/device_train.sh launch    start every training run in the background (setsid);
#                                          each fits $BUDGET seconds (time_budget_s, default 1200)
#   bash scripts/device_train.sh status    progress of each run
#   bash scripts/device_train.sh finish    predict + COCO AP on the test sets, bundle into $OUT
#   bash scripts/device_train.sh ship      the shipped model (assets/models/README.md), alone on the
#                                          machine, with its test-set AP, into $OUT
#   bash scripts/device_train.sh crossings the sim-only and real-only models of issue 14, into $OUT
#                                          (crossings_start and crossings_finish split it over two
#                                          device calls: the runs train in the background between;
#                                          crossings_quick fits them into one call)
# The same runs work on a CPU machine through `ffdtb render-dataset --format packed` and
# `ffdtb train` (device=cpu), only slower. Datasets, runs and logs live under $FFDTB_WORK.
set -euo pipefail
cd "$(dirname "$0")/.."
work="${FFDTB_WORK:-/tmp/ffdtb-train}"
data="$work/data"
runs="$work/runs"
deps=/tmp/ffdtb-deps/usr/lib/x86_64-linux-gnu
egl=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
mkdir -p "$data" "$runs"

ffdtb() { LD_LIBRARY_PATH="$deps" __EGL_VENDOR_LIBRARY_FILENAMES="$egl" "$work/b/bin/ffdtb" "$@"; }
ffd_train() { LD_LIBRARY_PATH="$deps" "$work/det/ffd_train" "$@"; }

# name preset split images [first_scene]. The train sets render as four shards of 1000 images each
# (scene ranges 250 apart, 8 or 10 views a scene: disjoint), one process each, so the 16 cores render
# them at once; training reads the shards as one list.
DATASETS=(
  "tree_val tree val 100" "harvest_val harvest val 100"
  "tree_test tree test 300" "harvest_test harvest test 300"
  "harvest_small harvest train 150" "harvest_bases25 harvest train 25"
)
for k in 0 1 2 3; do
  DATASETS+=("tree_train$k tree train 1000 $((k * 250))" "harvest_train$k harvest train 1000 $((k * 250))")
done
# $SHARDS narrows them (e.g. SHARDS="0 1": 2000 images a family) where device time is short.
SHARDS="${SHARDS:-0 1 2 3}"
shards() {  # $1 family, $2 file (data or base): the shards' files, comma separated
  local k list=""
  for k in $SHARDS; do list+="${list:+,}$data/${1}_train$k/$2.safetensors"; done
  echo "$list"
}

# name key=value... (assets/models/ffd_train.yaml holds the recipe). Every run trains for the same
# wall-clock budget; its iteration count is fixed after 30 iterations and logged (time_budget_s).
# The 16 CPU cores prepare the samples: data_threads per run, most for the shipped model.
d="$data"
budget="${BUDGET:-1200}"
MAIN="batch_size=32 val_every=5 checkpoint_every=5 time_budget_s=$budget"
SMALL="train_data=$d/harvest_small/data.safetensors val_data=$d/harvest_val/data.safetensors batch_size=16 val_every=50 checkpoint_every=50 time_budget_s=$budget data_threads=1"
SS="synthesis_bases=$d/harvest_bases25/base.safetensors"
NOAUG="augment_colour_p=0 mirror=false augment_rotate_deg=0 augment_translate_px=0 augment_scale=0"
RUNS=(
  "both $MAIN data_threads=5 train_data=$(shards tree data),$(shards harvest data) val_data=$d/tree_val/data.safetensors,$d/harvest_val/data.safetensors synthesis_bases=$(shards tree base),$(shards harvest base)"
  "tree $MAIN data_threads=3 train_data=$(shards tree data) val_data=$d/tree_val/data.safetensors synthesis_bases=$(shards tree base)"
  "harvest $MAIN data_threads=3 train_data=$(shards harvest data) val_data=$d/harvest_val/data.safetensors synthesis_bases=$(shards harvest base)"
  "abl_colour_scale $SMALL mirror=false augment_rotate_deg=0"
  "abl_mirror $SMALL augment_rotate_deg=0"
  "abl_rotate $SMALL"
  "abl_synthesis $SMALL $SS"
  "abl_synthesis_only $SMALL $SS $NOAUG"
  "tile16 $SMALL $SS model.tile_size=16"
  "tile64 $SMALL $SS model.tile_size=64"
  "softmax $SMALL $SS model.ccgc_gate=softmax"
)

build() {  # ffdtb and ffd_train side by side (ffd_train once device_build.sh unpacked the debs)
  bash scripts/device_build.sh "$work/b" >"$work/build_ffdtb.log" 2>&1 &
  local ffdtb_build=$! tp
  tp=$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)')
  rm -f "$work/b.log"
  while [ ! -f "$work/b.log" ] && kill -0 $ffdtb_build 2>/dev/null; do sleep 1; done  # debs unpacked
  if ! { cmake -S detector -B "$work/det" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$tp;/tmp/ffdtb-deps/usr" >"$work/build_det.log" 2>&1 &&
    ninja -C "$work/det" ffd_train >>"$work/build_det.log" 2>&1; }; then
    tail -30 "$work/build_det.log"
    exit 1
  fi
  wait $ffdtb_build || { tail -30 "$work/build_ffdtb.log"; exit 1; }
  echo "built ffdtb and ffd_train"
}

# Renders every set of $DATASETS (or those named in $ONLY, space separated) not rendered yet.
render() {
  local pids=()
  for spec in "${DATASETS[@]}"; do
    read -r name preset split images first <<<"$spec"
    [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $name "* ]] && continue
    [ -f "$data/$name/data.safetensors" ] && continue
    # shellcheck disable=SC2086
    ffdtb render-dataset --preset "$preset" --split "$split" --images "$images" --format packed \
      --first-scene "${first:-0}" --backend egl --out "$data/$name" --overwrite ${RENDER_ARGS:-} >"$data/$name.log" 2>&1 &
    pids+=($!)
  done
  for p in "${pids[@]}"; do wait "$p"; done
  for spec in "${DATASETS[@]}"; do
    read -r name _ <<<"$spec"
    [ -n "${ONLY:-}" ] && [[ " $ONLY " != *" $name "* ]] && continue
    grep -E "^wrote" "$data/$name.log" || { tail -5 "$data/$name.log"; exit 1; }
  done
}

prepare() {
  build
  render
  ffd_train bench device=cuda | tee "$work/bench_train_step.txt"
  ffd_train bench-data assets/models/ffd_train.yaml train_data="$(shards harvest data)" \
    synthesis_bases="$(shards harvest base)" data_threads=5 threads=1 |
    tee "$work/bench_data.txt"
}

launch() {
  for spec in "${RUNS[@]}"; do
    read -r name rest <<<"$spec"
    # shellcheck disable=SC2086
    LD_LIBRARY_PATH="$deps" setsid nohup "$work/det/ffd_train" train assets/models/ffd_train.yaml device=cuda threads=1 \
      out_dir="$runs/$name" $rest >"$runs/$name.log" 2>&1 </dev/null &
  done
  sleep 2
  echo "launched ${#RUNS[@]} runs"
}

status() {
  for spec in "${RUNS[@]}"; do
    read -r name _ <<<"$spec"
    printf '%-20s %s\n' "$name" "$(tail -c 400 "$runs/$name.log" | tr '\r' '\n' | grep -v '^$' | tail -1)"
  done
  nvidia-smi --query-gpu=utilization.gpu,memory.used --format=csv,noheader || true
}

wait_all() {  # until every run wrote its weights, at most $1 seconds
  local deadline=$((SECONDS + ${1:-600}))
  while [ $SECONDS -lt $deadline ]; do
    local left=0
    for spec in "${RUNS[@]}"; do
      read -r name _ <<<"$spec"
      [ -f "$runs/$name/ffd.safetensors" ] || left=$((left + 1))
    done
    [ $left -eq 0 ] && return 0
    sleep 10
  done
  echo "wait_all: $left runs still training"
}

# COCO AP of run $1's weights on test set $2, files into folder $3, one summary line printed.
score_run() {
  local name=$1 t=$2 r=$3
  ffd_train predict "$runs/$name/ffd.safetensors" "$data/$t/data.safetensors" "$r/${name}_$t.dt.json" device=cuda >/dev/null
  ffdtb eval-detections --gt "$data/$t/annotations.json" --dt "$r/${name}_$t.dt.json" \
    --out "$r/${name}_$t.eval.json" >"$r/${name}_$t.eval.txt"
  printf '%-20s %-13s %s\n' "$name" "$t" "$(sed -n 4p "$r/${name}_$t.eval.txt")"
}

# Issue 14's crossings (docs/results.md, "Real photos"): on one GPU at once, for $BUDGET seconds each
#   sim   renders only (both families, synthesis, sensor augmentation): the sim-to-real model
#   sim_fast  the same with the lighter backbone of $FAST_ARCH (issue 18: 9.1 ms a frame on the
#         2-core CPU against 21.4 ms, `ffdtb bench detector`), a candidate to ship
#   real  real_apples/train only (no render, no synthesis): the real-to-sim model and the paper's
#         own setting
# real_apples/train is the public AppleBBCH81 set (CC BY 4.0; ../shared/data/real_apples/README.md,
# https://doi.org/10.5281/zenodo.10245367 for the originals), copied to .devdata/real_train (a
# git-ignored folder named in the device call's carry) and packed here by scripts/coco_pack.py,
# since the GPU machine has no OpenCV for C++. Both runs use the recipe in
# assets/models/ffd_train.yaml; the real-photo AP is measured afterwards on the CPU with
# `ffdtb detect` on assets/data/real_apples_val (JPEGs need OpenCV).
FAST_ARCH="model.backbone_layers=1,2,2,3,3 model.backbone_channels=16,32,64,128,128"
CROSS_COMMON="device=cuda threads=1 batch_size=32 val_every=0 checkpoint_every=0 time_budget_s=$budget model.tile_size=16"
cross_launch() {  # name key=value...: one crossing run in the background, outliving the device call
  local name=$1
  shift
  # shellcheck disable=SC2086
  LD_LIBRARY_PATH="$deps" setsid nohup "$work/det/ffd_train" train assets/models/ffd_train.yaml $CROSS_COMMON \
    out_dir="$runs/$name" "$@" >"$runs/$name.log" 2>&1 </dev/null &
}
# The real run starts at once (it needs no renders), the sim run once the renders are done.
crossings_start() {
  [ -f "$data/real_train/data.safetensors" ] ||
    python3 scripts/coco_pack.py "${REAL_TRAIN:-.devdata/real_train}" "$data/real_train/data.safetensors"
  cross_launch real data_threads=4 synthesis_p=0 train_data="$d/real_train/data.safetensors"
  # Train shards domain-randomised, test sets as the scenes come (the shipped model's test sets);
  # --ideal as this machine has no OpenCV for the camera look: the trainer's sensor augmentation
  # stands in for it.
  local k shards_list=""
  for k in $SHARDS; do shards_list+=" tree_train$k harvest_train$k"; done
  (ONLY="tree_test harvest_test" RENDER_ARGS="--ideal" render) &
  local tests=$!
  ONLY="$shards_list" RENDER_ARGS="--randomize --ideal" render
  wait $tests
  local sim_data
  sim_data="train_data=$(shards tree data),$(shards harvest data) synthesis_bases=$(shards tree base),$(shards harvest base)"
  # shellcheck disable=SC2086
  cross_launch sim data_threads=6 $sim_data
  # shellcheck disable=SC2086
  cross_launch sim_fast data_threads=6 $sim_data $FAST_ARCH
  echo "crossings: the three runs training"
}
crossings_finish() {
  local out="${OUT:-$work/out}" r="$work/results"
  mkdir -p "$out" "$r"
  local deadline=$((SECONDS + ${WAIT_S:-86400}))  # scores what has finished by then
  while [ $SECONDS -lt $deadline ] && { pgrep -f "device_train.sh crossings_start" >/dev/null ||
    pgrep -f "out_dir=$runs/(sim|sim_fast|real)( |$)" >/dev/null; }; do sleep 5; done
  for name in sim sim_fast real; do
    [ -f "$runs/$name/ffd.safetensors" ] || { tail -5 "$runs/$name.log"; continue; }
    for t in tree_test harvest_test; do
      score_run "$name" "$t" "$r"
    done
    cp "$runs/$name/ffd.safetensors" "$out/ffd_$name.safetensors"
    tail -c 2000 "$runs/$name.log" >"$r/$name.log.tail"
    cp "$runs/$name/train_log.jsonl" "$r/$name.train_log.jsonl" 2>/dev/null || true
  done
  tar -C "$work" -czf "$out/crossings.tgz" results
  ls -la "$out"
}
crossings() {
  crossings_start
  crossings_finish
}
# The real-only crossing alone, for the last minutes of device time: ffd_train built from
# detector/ only while the photos are packed, trained until $DEADLINE s (default 300) after the
# script started, its weights and log into $OUT (scored on the CPU afterwards).
crossing_real_quick() {
  local out="${OUT:-$work/out}" end="${DEADLINE:-300}" tp pack
  mkdir -p "$out" /tmp/ffdtb-deps "$data/real_train"
  python3 scripts/coco_pack.py "${REAL_TRAIN:-.devdata/real_train}" "$data/real_train/data.safetensors" \
    >"$work/pack.log" 2>&1 &
  pack=$!
  for f in .devdeps/debs/*.deb; do dpkg -x "$f" /tmp/ffdtb-deps; done
  tp=$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)')
  if ! { cmake -S detector -B "$work/det" -G Ninja -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_PREFIX_PATH="$tp;/tmp/ffdtb-deps/usr" >"$work/build_det.log" 2>&1 &&
    ninja -C "$work/det" ffd_train >>"$work/build_det.log" 2>&1; }; then
    tail -30 "$work/build_det.log"
    exit 1
  fi
  wait $pack || { cat "$work/pack.log"; exit 1; }
  echo "built and packed at $SECONDS s"
  # shellcheck disable=SC2086
  ffd_train train assets/models/ffd_train.yaml $CROSS_COMMON out_dir="$runs/real" data_threads=15 \
    synthesis_p=0 train_data="$data/real_train/data.safetensors" time_budget_s=$((end - SECONDS - 15)) \
    >"$runs/real.log" 2>&1 || { tail -c 1500 "$runs/real.log"; exit 1; }
  tail -c 1500 "$runs/real.log" | tr '\r' '\n' | grep -v '^$' | tail -3
  cp "$runs/real/ffd.safetensors" "$out/ffd_real.safetensors"
  cp "$runs/real/train_log.jsonl" "$out/real.train_log.jsonl" 2>/dev/null || true
}

# The three crossing runs inside one device call, for when device time is short: every run
# trains until $DEADLINE seconds (default 560) after the script started, and their weights and
# logs go to $OUT; they are scored afterwards on the CPU (docs/results.md, "Real photos"). Two
# train shards a family (2000 images each) unless $SHARDS says otherwise.
crossings_quick() {
  local out="${OUT:-$work/out}" end="${DEADLINE:-560}"
  mkdir -p "$out"
  SHARDS="${SHARDS_QUICK:-0 1}"
  left() { echo $((end - SECONDS - 20)); }  # s of training that still ends in time
  build
  [ -f "$data/real_train/data.safetensors" ] ||
    python3 scripts/coco_pack.py "${REAL_TRAIN:-.devdata/real_train}" "$data/real_train/data.safetensors"
  cross_launch real data_threads=4 synthesis_p=0 train_data="$d/real_train/data.safetensors" \
    time_budget_s="$(left)"
  local k shards_list=""
  for k in $SHARDS; do shards_list+=" tree_train$k harvest_train$k"; done
  ONLY="$shards_list" RENDER_ARGS="--randomize --ideal" render
  local sim_data
  sim_data="train_data=$(shards tree data),$(shards harvest data)"
  sim_data+=" synthesis_bases=$(shards tree base),$(shards harvest base)"
  # shellcheck disable=SC2086
  cross_launch sim data_threads=6 $sim_data time_budget_s="$(left)"
  # shellcheck disable=SC2086
  cross_launch sim_fast data_threads=6 $sim_data $FAST_ARCH time_budget_s="$(left)"
  echo "crossings_quick: training until ${end} s ($(left) s left)"
  while [ $SECONDS -lt $((end + 15)) ] && pgrep -f "out_dir=$runs/(sim|sim_fast|real)( |$)" >/dev/null; do
    sleep 5
  done
  for name in sim sim_fast real; do
    tail -c 1500 "$runs/$name.log" | tr '\r' '\n' | grep -v '^$' | tail -3
    [ -f "$runs/$name/ffd.safetensors" ] && cp "$runs/$name/ffd.safetensors" "$out/ffd_$name.safetensors"
    cp "$runs/$name/train_log.jsonl" "$out/$name.train_log.jsonl" 2>/dev/null || true
  done
  ls -la "$out"
}

# The three crossing runs over several back-to-back device calls (the machine stays warm 30 s
# between them; the runs outlive each call through setsid). All three start together once the
# renders are done, so the rate each fixes its length from (time_budget_s) holds to the end; they
# finish $END s (default 1350) after the first call started. Each call ends after $CALL_S s
# (default 570) with the newest weights (final, else the last epoch's checkpoint) and logs in $OUT.
#   call 1: END=1350 bash scripts/device_train.sh crossings_long
#   call 2..: bash scripts/device_train.sh crossings_watch    (BENCH=1: GPU figures once done)
CROSS_NAMES="sim sim_fast real"
crossings_long() {
  date +%s >"$work/t0"
  local end="${END:-1350}" k shards_list="" pack
  mkdir -p "$data/real_train"
  python3 scripts/coco_pack.py "${REAL_TRAIN:-.devdata/real_train}" "$data/real_train/data.safetensors" \
    >"$work/pack.log" 2>&1 &
  pack=$!
  build
  wait $pack || { cat "$work/pack.log"; exit 1; }
  for k in $SHARDS; do shards_list+=" tree_train$k harvest_train$k"; done
  ONLY="$shards_list" RENDER_ARGS="--randomize --ideal" render
  local budget_s=$((end - $(elapsed) - 30)) sim_data
  echo "rendered at $(elapsed) s; each run trains $budget_s s"
  sim_data="train_data=$(shards tree data),$(shards harvest data)"
  sim_data+=" synthesis_bases=$(shards tree base),$(shards harvest base)"
  local every="checkpoint_every=1 time_budget_s=$budget_s"
  # shellcheck disable=SC2086
  cross_launch real data_threads=4 synthesis_p=0 train_data="$d/real_train/data.safetensors" $every
  # shellcheck disable=SC2086
  cross_launch sim data_threads=6 $sim_data $every
  # shellcheck disable=SC2086
  cross_launch sim_fast data_threads=6 $sim_data $FAST_ARCH $every
  sleep 5
  crossings_watch
}
elapsed() { echo $(($(date +%s) - $(cat "$work/t0"))); }
crossings_watch() {
  local out="${OUT:-$work/out}" stop=${CALL_S:-570} name  # s since this call began
  mkdir -p "$out"
  while [ $SECONDS -lt "$stop" ] && pgrep -f "out_dir=$runs/(sim|sim_fast|real)( |$)" >/dev/null; do
    sleep 10
  done
  for name in $CROSS_NAMES; do
    printf '%-9s %s\n' "$name" "$(tail -c 600 "$runs/$name.log" | tr '\r' '\n' | grep -v '^$' | tail -2 | tr '\n' ' ')"
    if [ -f "$runs/$name/ffd.safetensors" ]; then
      cp "$runs/$name/ffd.safetensors" "$out/ffd_$name.safetensors"
    elif [ -f "$runs/$name/checkpoint.safetensors" ]; then
      cp "$runs/$name/checkpoint.safetensors" "$out/checkpoint_$name.safetensors"
    fi
  done
  (cd "$runs" && tar -czf "$out/crossings_logs.tgz" ./*.log ./*/train_log.jsonl "$data"/*.log 2>/dev/null) || true
  echo "at $(elapsed) s since the first call"
  if [ "${BENCH:-0}" = 1 ] && [ -f "$runs/sim_fast/ffd.safetensors" ]; then
    local w="$runs/sim_fast/ffd.safetensors"
    ffd_train reference "$w" "$work/reference.safetensors" batch=4 >/dev/null
    { ffd_train bench-infer weights="$w" device=cuda batches=1,64 iterations=200
      python3 scripts/ffd_pytorch_eager.py --weights "$w" --reference "$work/reference.safetensors" \
        --device cuda --batches 1,64 --iterations 200; } 2>&1 | tee "$out/bench_gpu.txt"
    for scene in orchard farm; do
      ffdtb bench render --scene $scene --backend egl 2>&1 | tail -8 | tee -a "$out/bench_gpu.txt"
    done
  fi
  nvidia-smi --query-gpu=utilization.gpu,memory.used --format=csv,noheader || true
}

# GPU inference speed of the shipped model (issue 6): LibTorch CUDA and PyTorch eager on the same
# weights and GPU, after the training runs have stopped.
bench_gpu() {
  local w="$runs/both/ffd.safetensors" r="$work/results"
  mkdir -p "$r"
  [ -f "$w" ] || { echo "bench_gpu: no $w"; return 0; }
  ffd_train reference "$w" "$work/reference.safetensors" batch=4 >/dev/null
  { ffd_train bench-infer weights="$w" device=cuda batches=1,64 iterations=200
    python3 scripts/ffd_pytorch_eager.py --weights "$w" --reference "$work/reference.safetensors" \
      --device cuda --batches 1,64 --iterations 200; } 2>&1 | tee "$r/bench_gpu_inference.txt"
}

finish() {
  local out="${OUT:-$work/out}" r="$work/results"
  mkdir -p "$out" "$r"
  for spec in "${RUNS[@]}"; do
    read -r name _ <<<"$spec"
    [ -f "$runs/$name/ffd.safetensors" ] || { echo "$name: no weights (still training?)"; continue; }
    local tests="tree_test harvest_test"
    [[ $name == abl_* || $name == tile* || $name == softmax ]] && tests="harvest_test"
    for t in $tests; do
      score_run "$name" "$t" "$r"
    done
    cp "$runs/$name/train_log.jsonl" "$r/${name}.train_log.jsonl"
    cp "$runs/$name.log" "$r/${name}.log"
  done
  cp "$work"/bench_train_step.txt "$work"/bench_data.txt "$data"/*.log "$r/" 2>/dev/null || true
  tar -C "$work" -czf "$out/results.tgz" results
  for name in both tree harvest; do
    [ -f "$runs/$name/ffd.safetensors" ] && cp "$runs/$name/ffd.safetensors" "$out/ffd_$name.safetensors"
  done
  ls -la "$out"
}

# The shipped assets/models/ffd_default.safetensors: both families, 16 px tiles, the length its
# 290 s time budget fixed on one H100 (7886 iterations, saved in the weights), every CPU core on
# the data pipeline.
ship() {
  local out="${OUT:-$work/out}" r="$runs/both16"
  mkdir -p "$out"
  ffd_train train assets/models/ffd_train.yaml device=cuda threads=1 data_threads=15 batch_size=32 \
    val_every=100 checkpoint_every=100 max_iterations=7886 model.tile_size=16 out_dir="$r" \
    train_data="$(shards tree data),$(shards harvest data)" \
    val_data="$d/tree_val/data.safetensors,$d/harvest_val/data.safetensors" \
    synthesis_bases="$(shards tree base),$(shards harvest base)" \
    >"$runs/both16.log" 2>&1
  for t in tree_test harvest_test; do
    ffd_train predict "$r/ffd.safetensors" "$data/$t/data.safetensors" "$out/both16_$t.dt.json" device=cuda >/dev/null
    ffdtb eval-detections --gt "$data/$t/annotations.json" --dt "$out/both16_$t.dt.json" \
      --out "$out/both16_$t.eval.json" | sed -n 4,5p
  done
  cp "$r/ffd.safetensors" "$out/ffd_default.safetensors"
  cp "$runs/both16.log" "$r/train_log.jsonl" "$out/"
}

"${1:?usage: device_train.sh prepare|launch|status|wait_all [SECONDS]|bench_gpu|finish|ship|build|render|crossings|crossings_start|crossings_finish|crossings_quick|crossing_real_quick|crossings_long|crossings_watch}" "${@:2}"
