#!/usr/bin/env python3
"""The pipeline's quality and speed table (issue 9) over tests/fixtures/pipeline_stories/: every story
through `s2m generate --batch` (one process, database loaded once), then per story the spec's quality
measures, whether every expected place was reached in order, which expected actions got an acceptable
content, and the generation time per second of animation.

  tools/eval/eval_stories.py --s2m build/bin/s2m --out build/eval/stories [--stories FILE]

Matching expected actions to generated ones: in order (a longest common subsequence), an expected
action matches a generated one when the content played for most of that action's frames (its in-place
frames, or its moving frames for locomotion) is one the story set accepts for it. An expected action
with no acceptable content (the database has no such motion) counts as right when the scheduler or
the retrieval reported it as unmatched. A place counts as reached when the report's arrival for an
action at that location is within the pipeline's tolerance (1 m); places must be reached in the
order the story names them.
"""
import argparse
import json
import os
import subprocess
import sys
from collections import Counter


def majority_content(report, index, moving):
    frames = Counter()
    for s in report["segments"]:
        if s["action"] == index and s["moving"] == moving:
            frames[s["content"]] += s["end_frame"] - s["start_frame"]
    if not frames and moving is False:
        return majority_content(report, index, True)
    return frames.most_common(1)[0][0] if frames else None


def align(expected, report):
    """LCS of expected actions and generated actions under 'acceptable content'."""
    acts = report["actions"]
    def ok(e, a):
        if not e["contents"]:
            return not a["matched"]
        c = majority_content(report, a["index"], a["locomotion"])
        return c in e["contents"]
    n, m = len(expected), len(acts)
    best = [[0] * (m + 1) for _ in range(n + 1)]
    for i in range(n - 1, -1, -1):
        for j in range(m - 1, -1, -1):
            best[i][j] = max(best[i + 1][j], best[i][j + 1], best[i + 1][j + 1] + 1 if ok(expected[i], acts[j]) else 0)
    pairs, i, j = [], 0, 0
    while i < n and j < m:
        if ok(expected[i], acts[j]) and best[i][j] == best[i + 1][j + 1] + 1:
            pairs.append((i, j)); i += 1; j += 1
        elif best[i + 1][j] >= best[i][j + 1]:
            i += 1
        else:
            j += 1
    return pairs


def places_in_order(expected, report):
    """Expected places (in order, repeats of the current place dropped) against the report's reached
    arrivals, as a subsequence."""
    want = []
    for e in expected:
        if e["location"] and (not want or want[-1] != e["location"]):
            want.append(e["location"])
    acts = {a["index"]: a for a in report["actions"]}
    got = [acts[a["action"]]["location"] for a in report.get("arrivals", []) if a["reached"]]
    k = 0
    for place in got:
        if k < len(want) and place == want[k]:
            k += 1
    return k, len(want)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--s2m", default="build/bin/s2m")
    ap.add_argument("--stories", default="tests/fixtures/pipeline_stories/stories.json")
    ap.add_argument("--out", default="build/eval/stories")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--blend", default="inertial", help="s2m generate --blend (inertial, none, slerp, pmt)")
    a = ap.parse_args()
    stories = json.load(open(a.stories))
    base = os.path.dirname(os.path.abspath(a.stories))
    os.makedirs(a.out, exist_ok=True)
    batch = os.path.join(a.out, "batch.jsonl")
    with open(batch, "w") as f:
        for s in stories:
            f.write(json.dumps({"id": s["id"], "story": s["story"], "scene": os.path.join(base, s["scene"]), "seed": a.seed}) + "\n")
    r = subprocess.run([a.s2m, "generate", "--quiet", "--batch", batch, "--out-dir", a.out, "--no-gltf", "--blend", a.blend],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
    rows, total = [], Counter()
    for s in stories:
        path = os.path.join(a.out, s["id"] + ".report.json")
        if not os.path.exists(path):
            rows.append({"id": s["id"], "failed": True}); continue
        rep = json.load(open(path))
        exp = s["expected"]
        pairs = align(exp, rep)
        reached, places = places_in_order(exp, rep)
        seconds = rep["frame_count"] / rep["fps"]
        q = rep["quality"]
        row = {"id": s["id"], "scene": os.path.basename(s["scene"]).removesuffix(".json"), "actions": len(exp),
               "acceptable": len(pairs), "places": places, "reached": reached, "seconds": round(seconds, 1),
               "ms_per_s": round(rep["timing_ms"]["total"] / seconds, 2), **q,
               "missed": [exp[i]["text"] for i in range(len(exp)) if i not in {p[0] for p in pairs}]}
        rows.append(row)
        for k in ("actions", "acceptable", "places", "reached"):
            total[k] += row[k]
        total["seconds"] += seconds
        total["ms"] += rep["timing_ms"]["total"]
    ok_rows = [x for x in rows if not x.get("failed")]
    summary = {
        "stories": len(stories), "generated": len(ok_rows),
        "acceptable_share": round(total["acceptable"] / max(total["actions"], 1), 4),
        "places_reached_in_order": f'{total["reached"]}/{total["places"]}',
        "all_places_reached": all(x["reached"] == x["places"] for x in ok_rows),
        "max_physics_error": max((x["physics_error"] for x in ok_rows), default=0),
        "max_foot_skating": max((x["foot_skating"] for x in ok_rows), default=0),
        "max_joint_jump": max((x["joint_jump"] for x in ok_rows), default=0),
        "ms_per_second": round(total["ms"] / max(total["seconds"], 1e-9), 2),
    }
    json.dump({"summary": summary, "stories": rows}, open(os.path.join(a.out, "stories.json"), "w"), indent=1)
    print("| story | scene | actions acceptable | places reached in order | trajectory error (m) | physics error (m) | foot skating | joint jump (m) | animation (s) | ms per s |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for x in rows:
        if x.get("failed"):
            print(f'| {x["id"]} | failed | | | | | | | | |'); continue
        print(f'| {x["id"]} | {x["scene"]} | {x["acceptable"]}/{x["actions"]} | {x["reached"]}/{x["places"]} | '
              f'{x["trajectory_error"]:.3f} | {x["physics_error"]:.4f} | {x["foot_skating"]:.4f} | {x["joint_jump"]:.3f} | '
              f'{x["seconds"]} | {x["ms_per_s"]} |')
    print()
    print(json.dumps(summary))
    for x in ok_rows:
        if x["missed"]:
            print(f'{x["id"]}: no acceptable content for {x["missed"]}', file=sys.stderr)
    return 0 if len(ok_rows) == len(stories) else 1


if __name__ == "__main__":
    sys.exit(main())
