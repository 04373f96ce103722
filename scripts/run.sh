#!/usr/bin/env bash
# The main job on the built-in defaults: installs what is missing, builds, and runs s2m.
# Until the story-to-motion pipeline (s2m generate) lands, the main job runs the stages that exist on
# the built-in story, scene and database: the schedule of the story (out.schedule.json) and its
# timeline with the planned trajectory (out.plan.json), then reads a real take and writes it back
# (out.bvh).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
build/bin/s2m schedule >out.schedule.json
build/bin/s2m plan --schedule out.schedule.json >out.plan.json
node -e '
  const s = require("./out.schedule.json"), p = require("./out.plan.json");
  console.log("schedule of the built-in story (out.schedule.json):");
  for (const a of p.actions)
    console.log(`  ${a.t_begin.toFixed(1).padStart(6)}-${a.t_end.toFixed(1).padStart(6)} s  ${a.text}` +
                (a.location ? ` @ ${a.location}` : "") + (a.locomotion ? ` (${a.content}, ${a.speed} m/s)` : "") +
                (s.actions[a.index].unmatched ? "  [no such motion in the database]" : ""));
  console.log(`timeline: ${p.duration} s, ${p.frame_count} frames at ${p.fps} fps (out.plan.json)`);
'
take=../shared/data/cmu-sample/131_03.bvh
if [ -f "$take" ]; then
  build/bin/s2m convert --in "$take" --out out.bvh
  build/bin/s2m info out.bvh
fi
