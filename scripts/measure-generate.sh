#!/usr/bin/env bash
# Speed and memory of `s2m generate` (issue 9): the built-in story, and the same story told 60 times
# over (one story 60 times longer), each with its outputs streamed to files. Prints, per run, the
# seconds of animation, the wall time of the whole process (loading the database and lexicon
# included) and of the pipeline alone (the report's timing_ms.total), and the peak resident memory
# (GNU time's "Maximum resident set size"); then the ratio of the peaks.
#   scripts/measure-generate.sh [S2M]     (default build/bin/s2m; one thread: the program has no other)
set -euo pipefail
cd "$(dirname "$0")/.."
s2m=${1:-build/bin/s2m}
work=${WORK:-build/measure-generate}
rm -rf "$work" && mkdir -p "$work"
"$s2m" schedule >/dev/null   # warm the file cache
python3 - "$work" <<'PY'
import json, sys
text = json.load(open("tests/fixtures/stories/01-default-story.json"))["story"]   # the built-in story
open(f"{sys.argv[1]}/story1.txt", "w").write(text)
open(f"{sys.argv[1]}/story60.txt", "w").write("\n".join([text] * 60))
PY
for n in 1 60; do
  /usr/bin/time -v "$s2m" generate --quiet --story "$work/story$n.txt" --out "$work/out$n.bvh" 2>"$work/time$n.txt"
done
python3 - "$work" <<'PY'
import json, re, sys
w = sys.argv[1]
rows = []
for n in (1, 60):
    t = open(f"{w}/time{n}.txt").read()
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1))
    m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (?:(\d+):)?(\d+):([\d.]+)", t)
    wall = int(m.group(1) or 0) * 3600 + int(m.group(2)) * 60 + float(m.group(3))
    r = json.load(open(f"{w}/out{n}.report.json"))
    secs = r["frame_count"] / r["fps"]
    rows.append({"story": f"default x{n}", "animation_s": round(secs, 1), "frames": r["frame_count"],
                 "process_wall_s": round(wall, 3), "pipeline_ms": round(r["timing_ms"]["total"], 1),
                 "pipeline_ms_per_animation_s": round(r["timing_ms"]["total"] / secs, 2), "peak_rss_mb": round(rss / 1024, 1)})
print("| story | animation (s) | frames | process wall (s) | pipeline (ms) | ms per s of animation | peak memory (MB) |")
print("|---|---|---|---|---|---|---|")
for x in rows:
    print(f'| {x["story"]} | {x["animation_s"]} | {x["frames"]} | {x["process_wall_s"]} | {x["pipeline_ms"]} | '
          f'{x["pipeline_ms_per_animation_s"]} | {x["peak_rss_mb"]} |')
print(json.dumps({"runs": rows, "peak_ratio": round(rows[1]["peak_rss_mb"] / rows[0]["peak_rss_mb"], 3)}))
PY
