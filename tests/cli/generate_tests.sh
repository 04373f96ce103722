#!/usr/bin/env bash
# s2m generate as a user runs it: the built-in defaults give out.bvh, out.glb and out.report.json
# with the default story's expected schedule; the report is complete (segments tile every frame);
# a seed gives the same motion twice; bad input is one line `error: WHERE: WHAT`, exit 2, no file;
# batch mode runs the good records, reports the bad ones, and shards split the lines.
#   generate_tests.sh CASE S2M WORKDIR
set -uo pipefail
case_=$1 s2m=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

# check_report REPORT BVH [any]: the report's invariants, against the BVH's frame count; the quality
# bounds too unless "any" (slerp transitions slide the feet: that baseline is measured, not bounded).
check_report() {
  "$s2m" info "$2" >"$work/info.json" || fail "$2 does not read back"
  python3 - "$1" "$work/info.json" "${3:-}" <<'PY' || fail "report check of $1"
import json, sys
r = json.load(open(sys.argv[1])); info = json.load(open(sys.argv[2]))
n = r["frame_count"]
assert n > 0 and info["frames"] == n, (n, info["frames"])
assert r["fps"] == 30 and info["fps"] == 30
seg = r["segments"]
assert seg[0]["start_frame"] == 0 and seg[-1]["end_frame"] == n, "segments do not cover the motion"
assert all(a["end_frame"] == b["start_frame"] for a, b in zip(seg, seg[1:])), "segments do not tile"
assert all(s["end_frame"] > s["start_frame"] for s in seg), "an empty segment"
assert all(s["clip"] and s["source"] in ("retrieved", "standing", "transition") for s in seg)
acts = r["actions"]
assert acts[0]["start_frame"] == 0 and acts[-1]["end_frame"] == n
assert all(a["end_frame"] == b["start_frame"] for a, b in zip(acts, acts[1:])), "actions do not tile"
assert all(0 <= s["action"] < len(acts) for s in seg)
assert len(r["planned_trajectory"]) == n
assert set(r["timing_ms"]) >= {"schedule", "path", "retrieval", "blend", "total"}
q = r["quality"]
assert sys.argv[3] == "any" or q["trajectory_error"] < 0.5 and q["physics_error"] <= 0.03 and q["foot_skating"] < 0.05 and q["joint_jump"] < 0.35, q
PY
}

case "$case_" in
generate_default)
  # No arguments: the built-in story, scene and database, written in the current folder.
  (cd "$work" && "$s2m" generate --quiet) || fail "generate with no arguments failed"
  for f in out.bvh out.glb out.report.json; do [ -s "$work/$f" ] || fail "$f was not written"; done
  ! ls "$work" | grep -q partial || fail "a temporary file was left: $(ls "$work")"
  check_report "$work/out.report.json" "$work/out.bvh"
  # The spec's expected schedule of the default story on the default scene.
  python3 - "$work/out.report.json" <<'PY' || fail "the default story's schedule"
import json, sys
r = json.load(open(sys.argv[1]))
want = [("dance", "modest buildings"), ("dance", "trees"), ("run", "food cart"), ("wave", None), ("eat", None),
        ("bow", None), ("walk slowly", "modest buildings"), ("wave goodbye with both hands", None)]
acts = r["actions"]
assert len(acts) == len(want), [a["text"] for a in acts]
for a, (text, place) in zip(acts, want):
    assert a["text"].startswith(text), (a["text"], text)
    if place: assert a["location"] == place, (a, place)
    assert a["reached"], a
# eat: no such motion; reported and stood out.
eat = acts[4]
assert not eat["matched"] and any("eat" in w for w in r["warnings"]), r["warnings"]
assert all(s["source"] == "standing" for s in r["segments"] if s["action"] == 4 and not s["moving"])
# Each in-place action plays clips of its content.
ok = {0: "dance", 1: "dance", 3: ("wave", "bye"), 5: "bow", 7: ("wave", "bye")}
for i, c in ok.items():
    frames = [(s["end_frame"] - s["start_frame"], s["content"]) for s in r["segments"] if s["action"] == i and not s["moving"]]
    good = sum(k for k, content in frames if content.startswith(c))
    assert good >= 0.9 * sum(k for k, _ in frames), (i, frames)
PY
  node "$here/validate_gltf.mjs" "$work/out.glb" >"$work/validate.txt" || { cat "$work/validate.txt"; fail "out.glb does not validate"; }
  grep -q ': 0 errors,' "$work/validate.txt" || fail "validator: $(cat "$work/validate.txt")"
  # The same seed gives the same motion; --out names the others; --no-gltf and --no-report.
  "$s2m" generate --quiet --out "$work/again.bvh" --no-gltf --no-report || fail "second run"
  cmp -s "$work/out.bvh" "$work/again.bvh" || fail "the same seed gave a different motion"
  [ ! -e "$work/again.glb" ] && [ ! -e "$work/again.report.json" ] || fail "--no-gltf/--no-report wrote files"
  "$s2m" generate --quiet --seed 5 --out "$work/s5.bvh" || fail "--seed 5"
  [ -s "$work/s5.glb" ] && [ -s "$work/s5.report.json" ] || fail "--out s5.bvh did not name the GLB and report"
  ! cmp -s "$work/out.bvh" "$work/s5.bvh" || fail "seed 5 gave the same motion as seed 0"
  # --blend slerp: the cuts become transition segments; every other frame is the cut motion's.
  "$s2m" generate --quiet --blend slerp --out "$work/slerp.bvh" --no-gltf || fail "--blend slerp"
  check_report "$work/slerp.report.json" "$work/slerp.bvh" any
  "$s2m" generate --quiet --blend none --out "$work/none.bvh" --no-gltf --no-report || fail "--blend none"
  # --blend pmt: the network's transitions in the same places (the spec's "method" field).
  "$s2m" generate --quiet --blend pmt --out "$work/pmt.bvh" --no-gltf || fail "--blend pmt"
  check_report "$work/pmt.report.json" "$work/pmt.bvh" any
  expect_error 2 "--weights" "$s2m" generate --quiet --blend inertial --weights w.safetensors --out "$work/x.bvh"
  expect_error 2 "$work/none.safetensors" "$s2m" generate --quiet --blend pmt --weights "$work/none.safetensors" --out "$work/x.bvh"
  for m in slerp pmt; do
  python3 - "$work/$m.report.json" "$work/$m.bvh" "$work/none.bvh" $m <<'PY' || fail "$m transitions"
import json, sys
r = json.load(open(sys.argv[1]))
gen = [s for s in r["segments"] if s["source"] == "transition"]
assert gen and all(s["transition"] == s["method"] == sys.argv[4] for s in gen), "no transition segments of " + sys.argv[4]
inside = set(f for s in gen for f in range(s["start_frame"], s["end_frame"]))
a = open(sys.argv[2]).read().split("MOTION")[1].strip().split("\n")[2:]
b = open(sys.argv[3]).read().split("MOTION")[1].strip().split("\n")[2:]
assert len(a) == len(b) == r["frame_count"]
# The Hips' position channels (values 6..8: joint_Root has 6 channels) outside the transitions are
# the cut motion's; rotations are compared in the doctest (Euler angles written near the previous
# frame's may differ in form after a transition while the pose is the same).
hips = lambda line: line.split()[6:9]
same = sum(1 for f in range(len(a)) if f not in inside and hips(a[f]) == hips(b[f]))
assert same == len(a) - len(inside), (same, len(a), len(inside))
PY
  done
  # --blend none cuts; a ready schedule; a story on standard input.
  "$s2m" generate --quiet --blend none --out "$work/cut.bvh" --no-gltf || fail "--blend none"
  grep -q '"blend":"none"' "$work/cut.report.json" || fail "the report does not say blend none"
  printf '{"actions": [{"text": "walk", "location": "fountain"}, {"text": "bow"}]}' >"$work/s.json"
  "$s2m" generate --quiet --schedule "$work/s.json" --out "$work/sched.bvh" || fail "--schedule"
  check_report "$work/sched.report.json" "$work/sched.bvh"
  echo "She walked to the bench and sat down. Then she waved." | "$s2m" generate --quiet --story - --out "$work/stdin.bvh" \
    || fail "--story -"
  check_report "$work/stdin.report.json" "$work/stdin.bvh"
  ;;
generate_errors)
  printf '' >"$work/empty.txt"
  printf '   \n\t\n' >"$work/blank.txt"
  printf 'ab\0cd' >"$work/nul.txt"
  printf 'caf\xe9 au lait' >"$work/latin1.txt"
  printf '{"actions": [{"text": "walk", "location": "the moon"}]}' >"$work/place.json"
  printf '{"actions": [{"text": "walk", "duration": -1}]}' >"$work/negative.json"
  printf '{"actions": [' >"$work/broken.json"
  head -c 4000 "$here/../../data/default.s2mdb" >"$work/truncated.s2mdb"
  printf 'S2MDB garbage' >"$work/garbage.s2mdb"
  o="$work/x.bvh"
  expect_error 2 "$work/empty.txt" "$s2m" generate --quiet --story "$work/empty.txt" --out "$o"
  expect_error 2 "$work/blank.txt" "$s2m" generate --quiet --story "$work/blank.txt" --out "$o"
  expect_error 2 "$work/nul.txt@2" "$s2m" generate --quiet --story "$work/nul.txt" --out "$o"
  expect_error 2 "$work/latin1.txt@3" "$s2m" generate --quiet --story "$work/latin1.txt" --out "$o"
  expect_error 2 "$work/place.json: /actions/0/location" "$s2m" generate --quiet --schedule "$work/place.json" --out "$o"
  expect_error 2 "$work/negative.json: /actions/0/duration" "$s2m" generate --quiet --schedule "$work/negative.json" --out "$o"
  expect_error 2 "$work/broken.json.*" "$s2m" generate --quiet --schedule "$work/broken.json" --out "$o"
  expect_error 2 "$work/truncated.s2mdb@.*" "$s2m" generate --quiet --db "$work/truncated.s2mdb" --out "$o"
  expect_error 2 "$work/garbage.s2mdb.*" "$s2m" generate --quiet --db "$work/garbage.s2mdb" --out "$o"
  expect_error 2 "$work/nothere.json" "$s2m" generate --quiet --scene "$work/nothere.json" --out "$o"
  expect_error 2 "--blend" "$s2m" generate --quiet --blend smooth --out "$o"
  expect_error 2 "--schedule" "$s2m" generate --quiet --story "$work/empty.txt" --schedule "$work/place.json" --out "$o"
  expect_error 2 "--out" "$s2m" generate --quiet --out "$work/x.txt"
  expect_error 2 "--shard" "$s2m" generate --quiet --batch "$work/empty.txt" --out-dir "$work/d" --shard 2/2
  expect_error 2 "--out-dir" "$s2m" generate --quiet --shard 0/2
  expect_error 2 "$work/missing/x.bvh" "$s2m" generate --quiet --out "$work/missing/x.bvh"
  [ -z "$(ls "$work" | grep -E '^x\.|partial')" ] || fail "a failed generate left a file: $(ls "$work")"
  ;;
generate_batch)
  cd "$work"
  cat >batch.jsonl <<'JSONL'
{"id": "walker", "story": "She walked to the fountain and bowed.", "seed": 1}
this is not JSON
{"id": "runner", "story": "He ran to the food cart, then waved.", "scene": null}

{"id": "walker", "story": "A repeated id."}
{"id": "../escape", "story": "She walked."}
{"id": "lost", "story": "She walked to the fountain.", "scene": "no-such-scene.json"}
{"id": "dancer", "story": "They danced happily near the trees.", "seed": 2}
{"story": "no id"}
JSONL
  "$s2m" generate --quiet --batch batch.jsonl --out-dir all 2>err.txt; rc=$?
  [ "$rc" -eq 2 ] || fail "a batch with bad records exited $rc, expected 2"
  for id in walker runner dancer; do
    for ext in bvh glb report.json; do [ -s "all/$id.$ext" ] || fail "all/$id.$ext missing"; done
    check_report "all/$id.report.json" "all/$id.bvh"
  done
  [ "$(ls all | wc -l)" -eq 9 ] || fail "unexpected outputs: $(ls all)"
  for line in 2 5 6 7 9; do grep -q "^error: batch.jsonl:$line: " err.txt || fail "line $line not reported: $(cat err.txt)"; done
  grep -q "batch: 3 done, 5 failed" err.txt || fail "summary: $(cat err.txt)"
  # Shards: together they make the same files as one run, each record once.
  for i in 0 1 2; do "$s2m" generate --quiet --batch batch.jsonl --out-dir shards --shard $i/3 2>/dev/null; done
  for id in walker runner dancer; do cmp -s "all/$id.bvh" "shards/$id.bvh" || fail "shard output of $id differs"; done
  [ "$(ls shards | wc -l)" -eq 9 ] || fail "shards wrote: $(ls shards)"
  "$s2m" generate --quiet --batch batch.jsonl --out-dir one --shard 1/3 2>/dev/null
  # Lines 1, 4, 7 (0-based): not JSON, the repeated id (ids are checked within one run), dancer.
  [ -s one/dancer.bvh ] && [ ! -e one/runner.bvh ] || fail "shard 1/3 wrote: $(ls one)"
  ;;
inbetween)
  # A motion of our own to cut into: the built-in story, BVH only.
  "$s2m" generate --quiet --no-gltf --no-report --out "$work/take.bvh" || fail "generate"
  for m in slerp inertial pmt; do
    "$s2m" inbetween --input "$work/take.bvh" --start 100 --length 30 --method $m --out "$work/$m.bvh" || fail "inbetween $m"
    python3 - "$work/take.bvh" "$work/$m.bvh" <<'PY' || fail "inbetween $m: frames outside the transition"
import sys
rows = lambda p: open(p).read().split("Frame Time:")[1].split("\n")[1:]
a, b = rows(sys.argv[1]), rows(sys.argv[2])
assert len(a) == len(b), (len(a), len(b))
changed = [f for f in range(len(a)) if a[f] != b[f]]
assert changed and min(changed) >= 100 and max(changed) < 130, (changed[:3], changed[-3:])
assert open(sys.argv[1]).read().split("MOTION")[0] == open(sys.argv[2]).read().split("MOTION")[0], "the hierarchy changed"
PY
  done
  "$s2m" info "$work/inertial.bvh" >/dev/null || fail "the output does not read back"
  expect_error 2 "$work/take.bvh: --start" "$s2m" inbetween --input "$work/take.bvh" --start 1 --length 5 --out "$work/x.bvh"
  expect_error 2 "$work/take.bvh: --length" "$s2m" inbetween --input "$work/take.bvh" --start 100 --length 99999 --out "$work/x.bvh"
  expect_error 2 "--length" "$s2m" inbetween --input "$work/take.bvh" --start 100 --length 0 --out "$work/x.bvh"
  expect_error 2 "--start" "$s2m" inbetween --input "$work/take.bvh" --start -3 --length 5 --out "$work/x.bvh"
  # The network: 10 context frames, at most 70 to generate; its weights file checked.
  expect_error 2 "$work/take.bvh: --start" "$s2m" inbetween --input "$work/take.bvh" --start 9 --length 5 --method pmt --out "$work/x.bvh"
  expect_error 2 "$work/take.bvh: --length" "$s2m" inbetween --input "$work/take.bvh" --start 100 --length 71 --method pmt --out "$work/x.bvh"
  expect_error 2 "--weights" "$s2m" inbetween --input "$work/take.bvh" --start 100 --length 5 --weights w.safetensors --out "$work/x.bvh"
  printf 'not a weights file' >"$work/bad.safetensors"
  expect_error 2 "$work/bad.safetensors@0" "$s2m" inbetween --input "$work/take.bvh" --start 100 --length 5 --method pmt --weights "$work/bad.safetensors" --out "$work/x.bvh"
  expect_error 2 "--method" "$s2m" inbetween --input "$work/take.bvh" --start 100 --length 5 --method cubic --out "$work/x.bvh"
  expect_error 2 "$work/none.bvh" "$s2m" inbetween --input "$work/none.bvh" --start 100 --length 5 --out "$work/x.bvh"
  [ ! -e "$work/x.bvh" ] || fail "a failed inbetween left an output"
  ;;
*) fail "unknown case $case_" ;;
esac
echo "ok $case_"
