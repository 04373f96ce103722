#!/usr/bin/env bash
# cli_tests.sh TEST S2M WORKDIR [ARGS...]: one test of the s2m program (registered by CMake).
set -uo pipefail
test=$1 s2m=$2 work=$3
shift 3
rm -rf "$work" && mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_error STATUS WHERE-REGEX CMD...: runs CMD, checks the status and that stderr is exactly one
# line `error: WHERE: WHAT` with WHERE matching the regex.
expect_error() {
  local want=$1 where=$2; shift 2
  "$@" >"$work/out" 2>"$work/err"; local rc=$?
  [ "$rc" -eq "$want" ] || fail "$* exited $rc, expected $want; stderr: $(cat "$work/err")"
  [ "$(wc -l <"$work/err")" -eq 1 ] || fail "$*: expected one line on stderr, got: $(cat "$work/err")"
  grep -Eq "^error: ${where}: .+" "$work/err" || fail "$*: stderr '$(cat "$work/err")' does not match 'error: ${where}: ...'"
}

case $test in
usage)
  fixtures=$1
  "$s2m" --help >/dev/null || fail "--help"
  "$s2m" --version | grep -Eq '^[0-9]+\.[0-9]+\.[0-9]+' || fail "--version"
  expect_error 2 "usage" "$s2m"
  expect_error 2 "usage" "$s2m" no-such-command
  expect_error 2 "usage" "$s2m" convert --out "$work/x.bvh"
  expect_error 2 "usage" "$s2m" info
  expect_error 2 "--unit" "$s2m" info --unit furlong "$fixtures/bvh/good/minimal.bvh"
  expect_error 2 "$work/x.glb" "$s2m" convert --in "$fixtures/bvh/good/minimal.bvh" --out "$work/x.glb"
  expect_error 2 "/nonexistent.bvh" "$s2m" info /nonexistent.bvh
  [ ! -e "$work/x.bvh" ] && [ ! -e "$work/x.glb" ] || fail "an output file was left behind"
  ;;
info)
  fixtures=$1
  "$s2m" info "$fixtures/bvh/good/minimal.bvh" >"$work/info.json" || fail "info exited $?"
  node -e '
    const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const ok = j.joints === 3 && j.frames === 3 && j.fps === 30 && j.channels === 12 &&
               j.meters_per_unit === 0.01 && j.joint_names.join() === "Hips,Spine,Leg";
    if (!ok) { console.error("unexpected info:", j); process.exit(1); }' "$work/info.json" || fail "info JSON"
  ;;
malformed)
  fixtures=$1
  n=0
  for bad in "$fixtures"/bvh/bad/*.bvh; do
    for cmd in "convert --in $bad --out $work/out.bvh" "info $bad"; do
      # shellcheck disable=SC2086
      expect_error 2 "$(printf '%s' "$bad" | sed 's/[.[\*^$()+?{}|]/\\&/g'):[0-9]+" "$s2m" $cmd
    done
    [ -z "$(ls -A "$work" | grep -v -e '^out$' -e '^err$')" ] || fail "$bad left files behind: $(ls "$work")"
    n=$((n + 1))
  done
  [ "$n" -ge 20 ] || fail "only $n malformed fixtures"
  echo "$n malformed fixtures: exit 2, file:line error, no output"
  ;;
convert_fixtures)
  fixtures=$1
  for good in "$fixtures"/bvh/good/*.bvh; do
    out="$work/$(basename "$good")"
    "$s2m" convert --in "$good" --out "$out" || fail "convert $good"
    "$s2m" convert --in "$out" --out "$out.again.bvh" || fail "convert $out"
    cmp -s "$out" "$out.again.bvh" || fail "converting twice changed $good"
  done
  ;;
convert_realdata)
  ds1=$1/dataset/Bandai-Namco-Research-Motiondataset-1/data cmu=$2
  n=0
  for take in "$ds1"/*.bvh "$cmu"/*.bvh; do
    [ -f "$take" ] || continue
    "$s2m" convert --in "$take" --out "$work/$(basename "$take")" || fail "convert $take"
    n=$((n + 1))
  done
  echo "converted $n takes"
  ;;
*) fail "unknown test $test" ;;
esac
