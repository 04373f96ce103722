#!/usr/bin/env bash
# s2m convert to binary glTF as a user runs it, checked by real clients: the Khronos validator (npm
# gltf-validator in web_demo/node_modules) and Blender 3.4's importer (Debian's blender, headless).
# Both are installed by scripts/setup.sh; a missing one fails the test rather than skipping it.
#   gltf_tests.sh CASE S2M WORKDIR FIXTURES CMU_DIR
set -uo pipefail
case_=$1 s2m=$2 work=$3 fixtures=$4 cmu=$5
rm -rf "$work" && mkdir -p "$work"
here=$(cd "$(dirname "$0")" && pwd)
. "$here/lib.sh"

# takes: the good BVH fixtures (0 frames, 1 frame, two roots, ...) and the CMU takes where present.
takes=("$fixtures"/bvh/good/*.bvh)
if [ -d "$cmu" ]; then takes+=("$cmu"/*.bvh); else echo "note: $cmu not available; fixtures only"; fi

# joints_frames TAKE: "JOINTS FRAMES" from s2m info.
joints_frames() {
  "$s2m" info "$1" | node -e 'const j = JSON.parse(require("fs").readFileSync(0, "utf8")); console.log(j.joints, j.frames)'
}

case "$case_" in
gltf_validate)
  command -v node >/dev/null || fail "node not found (scripts/setup.sh)"
  globs=()
  for take in "${takes[@]}"; do
    out="$work/$(basename "$take" .bvh).glb"
    "$s2m" convert --in "$take" --out "$out" || fail "convert $take"
    globs+=("$out")
  done
  # An upper-case extension is GLB too.
  "$s2m" convert --in "$fixtures/bvh/good/minimal.bvh" --out "$work/upper.GLB" --copyright "test data" || fail "convert to .GLB"
  head -c 4 "$work/upper.GLB" | grep -q '^glTF$' || fail "upper.GLB is not a GLB file"
  globs+=("$work/upper.GLB")
  node "$here/validate_gltf.mjs" "${globs[@]}" >"$work/report.txt"; rc=$?
  cat "$work/report.txt"
  [ "$rc" -eq 0 ] || fail "the glTF validator reported errors (or could not run)"
  [ "$(grep -c ': 0 errors,' "$work/report.txt")" -eq "${#globs[@]}" ] || fail "not every file was validated"
  warnings=$(sed -n 's/.*: 0 errors, \([0-9]*\) warnings.*/\1/p' "$work/report.txt" | awk '{s += $1} END {print s + 0}')
  echo "validated ${#globs[@]} GLB files: 0 errors, $warnings warnings"

  # Errors: one line naming the output, exit 2, nothing left behind.
  expect_error 2 "$work/missing/x.glb" "$s2m" convert --in "$fixtures/bvh/good/minimal.bvh" --out "$work/missing/x.glb"
  mkdir "$work/taken.glb"
  expect_error 2 "$work/taken.glb" "$s2m" convert --in "$fixtures/bvh/good/minimal.bvh" --out "$work/taken.glb"
  expect_error 2 "$work/x.fbx" "$s2m" convert --in "$fixtures/bvh/good/minimal.bvh" --out "$work/x.fbx"
  expect_error 2 "--out-unit" "$s2m" convert --in "$fixtures/bvh/good/minimal.bvh" --out "$work/y.glb" --out-unit cm
  [ ! -e "$work/x.fbx" ] && [ ! -e "$work/y.glb" ] || fail "a failed convert left an output"
  ! ls "$work" | grep -q partial || fail "a failed convert left a partial file: $(ls "$work")"
  ;;
gltf_blender)
  command -v blender >/dev/null || fail "blender not found (scripts/setup.sh installs Debian's blender)"
  n=0
  for take in "$fixtures/bvh/good/minimal.bvh" "$fixtures/bvh/good/two_roots.bvh" \
              "$fixtures/bvh/good/no_frames.bvh" "$fixtures/bvh/good/roles.bvh" "$cmu"/*.bvh; do
    [ -f "$take" ] || continue
    out="$work/$(basename "$take" .bvh).glb"
    "$s2m" convert --in "$take" --out "$out" || fail "convert $take"
    read -r joints frames < <(joints_frames "$take") || fail "s2m info $take"
    blender -b --factory-startup --python-exit-code 1 --python "$here/blender_import_glb.py" -- "$out" "$joints" "$frames" \
      >"$work/blender.log" 2>&1 || { cat "$work/blender.log"; fail "blender import of $out"; }
    grep '^blender: ' "$work/blender.log"
    n=$((n + 1))
  done
  echo "blender imported $n GLB files"
  ;;
*) fail "unknown case $case_" ;;
esac
echo "ok $case_"
