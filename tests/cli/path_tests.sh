#!/usr/bin/env bash
# path_tests.sh TEST S2M WORKDIR FIXTURES: one test of `s2m path` (registered by CMake).
set -uo pipefail
test=$1 s2m=$2 work=$3 fixtures=$4
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
regex_quote() { printf '%s' "$1" | sed 's/[.[\*^$()+?{}|]/\\&/g'; }

# check_path FILE.json FROM_X FROM_Z TO_X TO_Z RADIUS SCENE: the JSON's shape, its ends, and that every
# point keeps the radius from the scene's obstacles and walls and the length is the curve's.
check_path() {
  node -e '
    const fs = require("fs");
    const [file, fx, fz, tx, tz, radius, sceneFile] = process.argv.slice(1);
    const j = JSON.parse(fs.readFileSync(file, "utf8"));
    const scene = JSON.parse(fs.readFileSync(sceneFile, "utf8"));
    const p = j.points, r = Number(radius);
    const bad = (m) => { console.error(m, JSON.stringify(j).slice(0, 400)); process.exit(1); };
    if (typeof j.length !== "number" || !Array.isArray(p) || p.length < 2) bad("not {length, points}");
    const near = (a, x, z) => Math.hypot(a[0] - x, a[1] - z) < 1e-5;
    if (!near(p[0], j.from[0], j.from[1]) || !near(p[p.length - 1], j.to[0], j.to[1])) bad("ends are not from/to");
    if (!j.warnings.length && (!near(p[0], +fx, +fz) || !near(p[p.length - 1], +tx, +tz))) bad("moved without a warning");
    let poly = 0;
    for (let i = 1; i < p.length; i++) poly += Math.hypot(p[i][0] - p[i - 1][0], p[i][1] - p[i - 1][1]);
    // Chords of 5 cm along arcs are shorter than the arcs by well under 1%.
    if (!(poly <= j.length + 1e-5 && poly >= 0.99 * j.length)) bad("length " + j.length + " vs polyline " + poly);
    const clearance = ([x, z]) => {
      let d = Infinity;
      const b = scene.bounds;
      if (b) d = Math.min(x - b.min[0], b.max[0] - x, z - b.min[1], b.max[1] - z);
      for (const o of scene.obstacles || []) {
        const dx = x - o.center[0], dz = z - o.center[1];
        if (o.shape === "circle") { d = Math.min(d, Math.hypot(dx, dz) - o.radius); continue; }
        const a = (o.yaw_deg || 0) * Math.PI / 180;
        const u = Math.abs(Math.cos(a) * dx + Math.sin(a) * dz) - o.size[0] / 2;
        const v = Math.abs(-Math.sin(a) * dx + Math.cos(a) * dz) - o.size[1] / 2;
        d = Math.min(d, Math.hypot(Math.max(u, 0), Math.max(v, 0)) + Math.min(Math.max(u, v), 0));
      }
      return d;
    };
    for (const q of p) if (clearance(q) < r - 2e-6) bad("point " + q + " is " + clearance(q) + " from an obstacle");
  ' "$@" || fail "check of $1"
}

case $test in
path_default)
  default_scene=$fixtures/../../data/default_scene.json
  "$s2m" path --to "food cart" >"$work/a.json" || fail "path --to 'food cart' exited $?"
  check_path "$work/a.json" 0 0 10 -4 0.3 "$default_scene"
  "$s2m" path --from "modest buildings" --to "hot dog stand" --radius 0.5 >"$work/b.json" || fail "path by alias"
  check_path "$work/b.json" -3 10.5 10 -4 0.5 "$default_scene"
  "$s2m" path --from=-20,-20 --to dock >"$work/c.json" || fail "path to the dock"
  check_path "$work/c.json" -20 -20 3 -24 0.3 "$default_scene"
  # The fountain's location is closer to it than the radius: moved, with a warning.
  "$s2m" path --from 0,0 --to fountain >"$work/d.json" || fail "path to the fountain"
  check_path "$work/d.json" 0 0 -9 -4.8 0.3 "$default_scene"
  grep -q '"warnings":\["--to ' "$work/d.json" || fail "no warning for a moved goal: $(cat "$work/d.json")"
  ;;
path_scene)
  yard=$fixtures/scene/good/yard.json
  "$s2m" path --scene "$yard" --from -8,-8 --to 8,8 >"$work/a.json" || fail "yard exited $?"
  check_path "$work/a.json" -8 -8 8 8 0.3 "$yard"
  "$s2m" path --scene "$yard" --from 0,0 --to shed --radius 0 >"$work/b.json" || fail "radius 0"
  check_path "$work/b.json" 0 0 5 5 0 "$yard"
  "$s2m" path --scene "$yard" --from 2,-3 --to 12,0 >"$work/c.json" || fail "from inside an obstacle"
  check_path "$work/c.json" 2 -3 9.7 0 0.3 "$yard"
  node -e 'const j = JSON.parse(require("fs").readFileSync(process.argv[1])); if (j.warnings.length !== 2) process.exit(1)' \
    "$work/c.json" || fail "expected two warnings: $(cat "$work/c.json")"
  ;;
path_usage)
  yard=$fixtures/scene/good/yard.json
  walled=$fixtures/scene/good/walled.json
  expect_error 2 "usage" "$s2m" path
  expect_error 2 "usage" "$s2m" path --scene "$yard" --from 0,0
  expect_error 2 "--from" "$s2m" path --scene "$yard" --from 1,x --to 2,2
  expect_error 2 "--from" "$s2m" path --scene "$yard" --from "no such place" --to 2,2
  expect_error 2 "--to" "$s2m" path --scene "$yard" --to 3
  expect_error 2 "--to" "$s2m" path --scene "$yard" --to 1,2,3
  expect_error 2 "--to" "$s2m" path --scene "$yard" --to nan,0
  expect_error 2 "--radius" "$s2m" path --scene "$yard" --to 2,2 --radius -1
  expect_error 2 "--radius" "$s2m" path --scene "$yard" --to 2,2 --radius big
  expect_error 2 "--spacing" "$s2m" path --scene "$yard" --to 2,2 --spacing 0
  expect_error 2 "/nonexistent/scene\.json" "$s2m" path --scene /nonexistent/scene.json --to 2,2
  expect_error 2 "--to" "$s2m" path --scene "$walled" --to north
  grep -q "cannot be reached" "$work/err" || fail "unreachable: $(cat "$work/err")"
  "$s2m" path --scene "$walled" --to "south east" >/dev/null || fail "walled: the reachable side"
  expect_error 2 "$(regex_quote "$walled")" "$s2m" path --scene "$walled" --to 3,-3 --radius 6
  ;;
path_malformed)
  n=0
  for bad in "$fixtures"/scene/bad/*.json; do
    "$s2m" path --scene "$bad" --to 1,1 >"$work/out" 2>"$work/err"; rc=$?
    [ "$rc" -eq 2 ] || fail "$bad exited $rc, expected 2; stderr: $(cat "$work/err")"
    [ "$(wc -l <"$work/err")" -eq 1 ] || fail "$bad: expected one line on stderr, got: $(cat "$work/err")"
    want=$(node -e '
      try { const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
            if (j && j._expected_error) console.log(j._expected_error); } catch (e) {}' "$bad")
    if [ -n "$want" ]; then
      [ "$(cat "$work/err")" = "error: $bad: $want" ] || fail "$bad: got '$(cat "$work/err")', expected 'error: $bad: $want'"
    else  # not JSON, or not a scene: the line or the root
      grep -Eq "^error: $(regex_quote "$bad")(:[0-9]+|: /)?: .+" "$work/err" || fail "$bad: '$(cat "$work/err")'"
    fi
    [ ! -s "$work/out" ] || fail "$bad: printed on stdout"
    n=$((n + 1))
  done
  [ "$n" -ge 50 ] || fail "only $n malformed scene fixtures"
  echo "$n malformed scenes: exit 2, one line naming the file and JSON pointer (or line)"
  ;;
*) fail "unknown test $test" ;;
esac
