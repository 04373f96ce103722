#!/usr/bin/env bash
# bench/nn_compare.sh: the Progressive Mask Transformer's forward pass on our kernels
# (include/s2m/nn/progressive_mask_transformer.hpp) against onnxruntime on the same ONNX graph, the
# same weights and the same window: T = 81 (frames 0-9 and 80 known, 10-79 generated), batch 1, one
# thread, models d256_l6 (d_model 256, 8 heads, 6 layers, FFN 512) and d128_l4 (128/4/4/512), 1 and
# 3 passes. Prints to stdout a JSON array, one object per (model, passes); progress goes to stderr.
#
#   ours_native          bench_nn (Google Benchmark), built -O3 -march=native (S2M_NATIVE_ARCH=ON)
#   ort_native           onnxruntime-node, CPU execution provider, 1 intra-op and 1 inter-op thread,
#                        graphOptimizationLevel 'all'
#   ours_wasm, ort_web   our kernels built by Emscripten (-O3 -msimd128 -fexceptions, as the wasm build)
#                        and onnxruntime-web's wasm backend (1 thread, SIMD), under node
#   *_chromium           the same two in headless Chromium (playwright-core), single-threaded
# Times in ms (medians of all the rounds' runs), GFLOP/s = 2 x multiply-adds x passes / time (one pass's multiply-adds from
# progressive_mask_transformer::multiply_adds(81) for every runtime), ratios = ours / onnxruntime.
# Every output is checked against every other and against torch's (tools/train/model.py): more than
# 1e-3 apart anywhere and the script fails.
#
# Runs scripts/setup.sh --train (the packages plus torch and onnx for tools/train/model.py); installs bench/nn's npm packages (npm ci). Builds into build-nnbench-native/
# and build-nnbench-wasm/ (-j ${JOBS:-1}); the random-weight models go into ${S2M_NN_DIR:-build/nn}.
# Environment: NN_ROUNDS (3) rounds of NN_RUNS (17) timed runs per runtime and figure (bench_nn:
# repetitions), each round after a warm-up of NN_WARMUP (10) runs and NN_WARMUP_MS (2000) ms at
# least (see bench/nn/common.mjs); NN_MODELS (d256_l6,d128_l4), NN_PASSES (1,3).
# Time it on a quiet machine: the JSON records the CPUs' busy share just before and after the runs.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
JOBS=${JOBS:-1}
NN_DIR=${S2M_NN_DIR:-build/nn}
NATIVE=build-nnbench-native
WASM=build-nnbench-wasm
OUT=$WASM/results
export NN_RUNS=${NN_RUNS:-17} NN_WARMUP=${NN_WARMUP:-10} NN_WARMUP_MS=${NN_WARMUP_MS:-2000}
NN_ROUNDS=${NN_ROUNDS:-3}
export NN_MODELS=${NN_MODELS:-d256_l6,d128_l4} NN_PASSES=${NN_PASSES:-1,3}
GB_MIN_TIME=0.1 GB_WARMUP=0.5
IFS=, read -r -a models <<<"$NN_MODELS"
IFS=, read -r -a passes <<<"$NN_PASSES"
log() { echo "nn_compare: $*" >&2; }

scripts/setup.sh --train >&2
for tool in cmake ninja c++ emcc node npm /usr/bin/python3 /usr/bin/chromium; do
  command -v "$tool" >/dev/null || { log "$tool not found (scripts/setup.sh installs it)"; exit 1; }
done
/usr/bin/python3 -c 'import torch, onnx' 2>/dev/null ||
  { log "tools/train/model.py needs torch and onnx: apt-get install -y python3-torch python3-onnx"; exit 1; }

# 1. The models: random weights (seed 0), their ONNX exports and the window every runtime is given
#    (with torch's output), remade when missing or older than model.py.
mkdir -p "$NN_DIR"
for m in "${models[@]}"; do
  files=("$NN_DIR/$m.safetensors" "$NN_DIR/${m}_inputs.safetensors")
  for p in "${passes[@]}"; do files+=("$NN_DIR/${m}_r$p.onnx"); done
  stale=0
  for f in "${files[@]}"; do [ -f "$f" ] && [ "$f" -nt tools/train/model.py ] || stale=1; done
  if [ "$stale" -eq 1 ]; then
    log "tools/train/model.py --random $m"
    /usr/bin/python3 tools/train/model.py --random "$m" --out "$NN_DIR/$m" --passes "${passes[@]}" \
      --inputs "$NN_DIR/${m}_inputs.safetensors" 2> >(grep -v TracerWarning | grep -v 'logits = logits \*' >&2) >/dev/null
  fi
done

# 2. npm packages (onnxruntime-node's postinstall would download GPU files: skipped).
stamp=bench/nn/node_modules/.s2m-lock
if [ ! -f "$stamp" ] || ! cmp -s bench/nn/package-lock.json "$stamp"; then
  log "npm ci (bench/nn)"
  ONNXRUNTIME_NODE_INSTALL=skip npm --prefix bench/nn ci --no-audit --no-fund --loglevel=error >/dev/null
  cp bench/nn/package-lock.json "$stamp"
fi

# 3. Native: bench_nn, and pmt_bench with the same flags (CMake's Release -O3 -DNDEBUG, -march=native).
newer() {  # newer TARGET SOURCES...: is any source (or header of include/s2m/nn, core) newer than TARGET?
  local t=$1; shift
  [ ! -f "$t" ] && return 0
  [ -n "$(find "$@" include/s2m/nn include/s2m/core -newer "$t" -print -quit)" ]
}
log "building bench_nn ($NATIVE, -j $JOBS)"
cmake -S . -B "$NATIVE" -G Ninja -DCMAKE_BUILD_TYPE=Release -DS2M_NATIVE_ARCH=ON -DS2M_BUILD_BENCH=ON \
  -DS2M_BUILD_TESTS=OFF -DS2M_BUILD_TOOLS=OFF -DS2M_BUILD_WASM=OFF >/dev/null
cmake --build "$NATIVE" -j "$JOBS" --target bench_nn >/dev/null
if newer "$NATIVE/pmt_bench" bench/nn/pmt_bench.cpp; then
  log "building $NATIVE/pmt_bench"
  c++ -std=c++20 -O3 -DNDEBUG -march=native -Iinclude -isystem /usr/include/eigen3 bench/nn/pmt_bench.cpp -o "$NATIVE/pmt_bench"
fi

# 4. WebAssembly: pmt_bench.mjs + .wasm (Debian's emcc needs NODE_PATH; the overlay keeps /usr/include out).
export NODE_PATH=/usr/share/nodejs
mkdir -p "$WASM"
if newer "$WASM/pmt_bench.wasm" bench/nn/pmt_bench.cpp; then
  log "building $WASM/pmt_bench.mjs (emcc -O3 -msimd128)"
  overlay=$(scripts/emscripten-overlay.sh "$WASM/overlay")
  emcc -std=c++20 -O3 -DNDEBUG -msimd128 -fexceptions -Iinclude -isystem "$overlay/include/eigen3" -isystem "$overlay/include" \
    bench/nn/pmt_bench.cpp -o "$WASM/pmt_bench.mjs" \
    -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createPmtBench -sALLOW_MEMORY_GROWTH=1 -sINITIAL_MEMORY=64MB \
    -sENVIRONMENT=web,worker -sEXPORTED_FUNCTIONS=_malloc,_free -sEXPORTED_RUNTIME_METHODS=HEAPU8,HEAPF32,UTF8ToString
fi
# The page's folder for Chromium: links to the page, the module, onnxruntime-web's dist/ and the models.
www=$WASM/www
mkdir -p "$www"
ln -sfn "$ROOT/bench/nn/page.html" "$www/index.html"
ln -sfn "$ROOT/bench/nn/common.mjs" "$www/common.mjs"
ln -sfn "$ROOT/$WASM/pmt_bench.mjs" "$www/pmt_bench.mjs"
ln -sfn "$ROOT/$WASM/pmt_bench.wasm" "$www/pmt_bench.wasm"
ln -sfn "$ROOT/bench/nn/node_modules/onnxruntime-web/dist" "$www/ort"
ln -sfn "$(cd "$NN_DIR" && pwd -P)" "$www/nn"

rm -rf "$OUT"
mkdir -p "$OUT/check"

# 5. The graph runs in onnxruntime at all, and gives torch's output.
log "checking the ONNX graphs in onnxruntime-node"
NN_RUNS=0 node bench/nn/run_node.mjs ort-node "$NN_DIR" "$OUT/check"
node bench/nn/report.mjs "$OUT/check" --check

# 6. The machine: how busy its CPUs are just before the runs (2 s of /proc/stat).
busy() {
  local a b
  read -r -a a < <(grep '^cpu ' /proc/stat); sleep 2; read -r -a b < <(grep '^cpu ' /proc/stat)
  local idle=$(( (b[4] + b[5]) - (a[4] + a[5]) )) total=0 i
  for i in 1 2 3 4 5 6 7 8; do total=$(( total + b[i] - a[i] )); done
  awk -v i="$idle" -v t="$total" 'BEGIN { printf "%.3f", (t > 0 ? 1 - i / t : 0) }'
}
busy_before=$(busy)
load_before=$(cut -d' ' -f1-3 /proc/loadavg)
start=$(date -u +%FT%TZ)
if awk -v b="$busy_before" 'BEGIN { exit !(b > 0.1) }'; then
  log "WARNING: the CPUs were ${busy_before} busy before the runs: the timings are not of a quiet machine"
fi

# 7. The runs: NN_ROUNDS rounds, each every runtime in turn (a fresh process, its own warm-up, NN_RUNS
#    timed runs), so that a disturbance of a few seconds hits one round of one runtime, not a figure;
#    report.mjs takes the median of all the rounds' runs together.
for round in $(seq 1 "$NN_ROUNDS"); do
  dir=$OUT/round$round
  mkdir -p "$dir"
  log "round $round of $NN_ROUNDS: bench_nn ($NN_RUNS repetitions of ${GB_MIN_TIME} s per benchmark)"
  S2M_NN_DIR=$NN_DIR "$NATIVE/bench/bench_nn" --benchmark_filter='^pmt/' --benchmark_repetitions="$NN_RUNS" \
    --benchmark_min_time=$GB_MIN_TIME --benchmark_min_warmup_time=$GB_WARMUP --benchmark_format=json \
    --benchmark_out="$dir/bench_nn.json" --benchmark_out_format=json >/dev/null
  log "round $round: pmt_bench (native): outputs, single runs as a cross-check"
  {
    echo '{"runtime": "ours-native", "results": ['
    sep=""
    for m in "${models[@]}"; do
      for p in "${passes[@]}"; do
        r=$("$NATIVE/pmt_bench" "$NN_DIR/$m.safetensors" "$NN_DIR/${m}_inputs.safetensors" "$p" \
              "$dir/ours-native_${m}_r$p.f32" "$NN_WARMUP" "$NN_RUNS")
        echo "$sep{\"model\": \"$m\", \"passes\": $p, ${r:1}"
        sep=","
      done
    done
    echo ']}'
  } >"$dir/ours-native.json"
  for rt in ort-node ours-wasm ort-web; do
    log "round $round: $rt (node)"
    node --no-experimental-fetch bench/nn/run_node.mjs "$rt" "$NN_DIR" "$dir" --module "$WASM/pmt_bench.mjs"
  done
  log "round $round: Chromium: ours-wasm, ort-web"
  node bench/nn/run_chromium.mjs "$www" "$dir"
done

busy_after=$(busy)
cat >"$OUT/context.json" <<EOF
{"start_utc": "$start", "end_utc": "$(date -u +%FT%TZ)", "cpu_busy_before": $busy_before, "cpu_busy_after": $busy_after,
 "loadavg_before": "$load_before", "loadavg_after": "$(cut -d' ' -f1-3 /proc/loadavg)",
 "cpu": "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')", "nproc": $(nproc),
 "rounds": $NN_ROUNDS, "runs_per_round": $NN_RUNS, "gb_min_time": $GB_MIN_TIME, "gb_warmup": $GB_WARMUP}
EOF

# 8. The report (fails when the outputs disagree).
node bench/nn/report.mjs "$OUT"
