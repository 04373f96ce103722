#!/usr/bin/env bash
# The main job on the built-in defaults: installs what is missing, builds, and runs
# `s2m generate`: the built-in story on the built-in scene with the built-in database, written to
# out.bvh (Bandai skeleton, centimeters), out.glb (binary glTF, meters) and out.report.json; then
# prints the story's schedule as it was acted out.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/bin/s2m generate
node -e '
  const r = require("./out.report.json");
  console.log(`out.bvh, out.glb, out.report.json: ${r.frame_count} frames at ${r.fps} fps (${(r.frame_count / r.fps).toFixed(1)} s), ` +
              `generated in ${r.timing_ms.total.toFixed(0)} ms`);
  for (const a of r.actions) {
    const frames = {};
    for (const s of r.segments) if (s.action === a.index && s.moving === a.locomotion) frames[s.content] = (frames[s.content] || 0) + s.end_frame - s.start_frame;
    const played = Object.entries(frames).sort((x, y) => y[1] - x[1]).map(([c]) => c).slice(0, 2).join(", ");
    console.log(`  ${(a.start_frame / r.fps).toFixed(1).padStart(6)}-${(a.end_frame / r.fps).toFixed(1).padStart(6)} s  ${a.text}` +
                (a.location ? ` @ ${a.location}` : "") + (a.matched ? `  (${played})` : "  [no such motion: standing]"));
  }
  const q = r.quality;
  console.log(`quality: trajectory error ${q.trajectory_error} m, physics error ${q.physics_error} m, foot skating ${q.foot_skating}, largest joint jump ${q.joint_jump} m`);
  for (const w of r.warnings) console.log(`warning: ${w}`);
'
