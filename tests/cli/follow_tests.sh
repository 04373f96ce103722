#!/usr/bin/env bash
# s2m follow as a user runs it: BVH and report out, the report's segments tile every frame, the
# planned trajectory has one point per frame; bad trajectories and options are one-line errors.
#   follow_tests.sh CASE S2M WORKDIR
set -uo pipefail
case_=$1 s2m=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
. "$(dirname "$0")/lib.sh"

case "$case_" in
follow_basic)
  printf '{"points": [[0, 0, 0], [3, 0, 3.3], [6, 3.3, 3.3]]}' >"$work/t.json"
  "$s2m" follow --trajectory "$work/t.json" --out "$work/o.bvh" --report "$work/r.json" --seed 3 || fail "follow failed"
  "$s2m" info "$work/o.bvh" >"$work/info.json" || fail "the output BVH does not read back"
  python3 - "$work/r.json" "$work/info.json" <<'PY' || fail "report check"
import json, sys
r = json.load(open(sys.argv[1])); info = json.load(open(sys.argv[2]))
n = r["frame_count"]
assert n == 181 and info["frames"] == n, (n, info["frames"])
seg = r["segments"]; assert seg[0]["start_frame"] == 0 and seg[-1]["end_frame"] == n
assert all(a["end_frame"] == b["start_frame"] for a, b in zip(seg, seg[1:])), "segments do not tile"
assert all(s["content"] in ("walk", "walk-turn-left", "walk-turn-right", "run", "dash") for s in seg)
assert len(r["planned_trajectory"]) == n
q = r["quality"]; assert q["trajectory_error"] < 0.5 and q["joint_jump"] < 0.35, q
PY
  # Same seed, same motion.
  "$s2m" follow --trajectory "$work/t.json" --out "$work/o2.bvh" --seed 3 || fail "second run failed"
  cmp -s "$work/o.bvh" "$work/o2.bvh" || fail "the same seed gave a different motion"
  # --start and --text.
  "$s2m" follow --trajectory "$work/t.json" --start dataset-1_walk_normal_001:5 --text "walk proudly" --out "$work/o3.bvh" \
    --report "$work/r3.json" || fail "follow --start --text failed"
  # The default database has two proud walks, both straight: turning takes of other styles are added
  # so the bend can be followed, and the proud ones are preferred: most frames are proud.
  python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
proud = sum(s['end_frame'] - s['start_frame'] for s in r['segments'] if s['style'] == 'proud')
assert proud * 2 > r['frame_count'], r['segments']" "$work/r3.json" || fail "--text 'walk proudly' did not prefer proud takes"
  ;;
follow_errors)
  printf '{"points": [[0, 0, 0], [0, 1, 1]]}' >"$work/bad.json"
  expect_error 2 "$work/bad.json: /points/1/0" "$s2m" follow --trajectory "$work/bad.json" --out "$work/o.bvh"
  [ ! -e "$work/o.bvh" ] || fail "a failed follow left an output"
  printf '{"points": [[0, 0, 0]' >"$work/broken.json"
  expect_error 2 "$work/broken.json:1" "$s2m" follow --trajectory "$work/broken.json" --out "$work/o.bvh"
  printf '{"points": [[0, 0, 0], [1, 1, 0]]}' >"$work/t.json"
  expect_error 2 "--start" "$s2m" follow --trajectory "$work/t.json" --start nosuchclip:3 --out "$work/o.bvh"
  expect_error 2 "--start" "$s2m" follow --trajectory "$work/t.json" --start dataset-1_walk_normal_001:99999 --out "$work/o.bvh"
  expect_error 2 "--start" "$s2m" follow --trajectory "$work/t.json" --start 12 --out "$work/o.bvh"
  expect_error 2 "$work/missing.json" "$s2m" follow --trajectory "$work/missing.json" --out "$work/o.bvh"
  expect_error 2 "usage" "$s2m" follow --out "$work/o.bvh"
  [ ! -e "$work/o.bvh" ] || fail "a failed follow left an output"
  ;;
*) fail "unknown case $case_" ;;
esac
echo "ok $case_"
