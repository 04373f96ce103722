#!/usr/bin/env bash
# plan_tests.sh TEST S2M WORKDIR FIXTURES: one test of `s2m plan` (registered by CMake).
set -uo pipefail
test=$1 s2m=$2 work=$3 fixtures=$4
rm -rf "$work" && mkdir -p "$work"
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"

case $test in
plan_default_story)
  # The default story's schedule on the default scene: every action in order, frames tiling the
  # timeline, one trajectory point per frame, steps no longer than the fastest speed allows, the run
  # at a running speed and the slow walk slower than the walk that fills the way to the dances.
  "$s2m" plan --schedule "$fixtures/schedule/default_story.json" >"$work/plan.json" || fail "plan exited $?"
  node -e '
    const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const bad = (m) => { console.error(m); process.exit(1); };
    const a = j.actions;
    if (a.length !== 8) bad("expected 8 actions, got " + a.length);
    if (j.planned_trajectory.length !== j.frame_count) bad("trajectory points != frame_count");
    if (Math.abs(j.frame_count - Math.round(j.duration * j.fps)) > 0) bad("frame_count != duration * fps");
    let frame = 0;
    for (const x of a) {
      if (x.start_frame !== frame) bad("action " + x.index + " starts at " + x.start_frame + ", expected " + frame);
      if (!(x.t_begin <= x.t_arrive && x.t_arrive <= x.t_end)) bad("action " + x.index + " times out of order");
      frame = x.end_frame;
    }
    if (frame !== j.frame_count) bad("actions end at " + frame + ", not " + j.frame_count);
    const run = a[2], slow = a[6], dance = a[0];
    if (!run.locomotion || run.content !== "run" || !(run.speed > 1.5 && run.speed < 3)) bad("run: " + JSON.stringify(run));
    if (!slow.locomotion || slow.content !== "walk" || slow.pace !== "slow" || !(slow.speed < dance.speed))
      bad("walk slowly: " + JSON.stringify(slow) + " vs the filler walk " + dance.speed);
    if (dance.locomotion || !(dance.t_arrive > 0) || Math.abs(dance.t_end - dance.t_arrive - 8) > 1e-3) bad("dance: " + JSON.stringify(dance));
    if (a[4].locomotion || a[4].target !== null) bad("eat: " + JSON.stringify(a[4]));
    if (Math.abs(a[5].t_end - a[5].t_begin - 2.5) > 1e-3) bad("bow lasts its 2.5 s");
    const t = j.planned_trajectory;
    for (let i = 1; i < t.length; i++)
      if (Math.hypot(t[i][0] - t[i-1][0], t[i][1] - t[i-1][1]) > run.speed / j.fps + 1e-3) bad("jump at frame " + i);
    const end = t[t.length - 1], mb = a[0].target;
    if (Math.hypot(end[0] - mb[0], end[1] - mb[1]) > 1e-3) bad("does not end back at the modest buildings");
  ' "$work/plan.json" || fail "check of the plan"
  ;;
plan_errors)
  printf '{"actions": [{"text": "run", "location": "the moon"}]}' >"$work/moon.json"
  expect_error 2 "$(printf '%s' "$work/moon.json" | sed 's/[.]/\\./g'): /actions/0/location" "$s2m" plan --schedule "$work/moon.json"
  grep -q "unknown location 'the moon'" "$work/err" || fail "the error does not name the location"
  expect_error 2 "$(printf '%s' "$fixtures/schedule/bad_duration.json" | sed 's/[.]/\\./g'): /actions/0/duration" \
    "$s2m" plan --schedule "$fixtures/schedule/bad_duration.json"
  expect_error 2 "--fps" "$s2m" plan --schedule "$fixtures/schedule/nulls.json" --fps 0
  printf '{"actions": [{"text": "walk", "location": "food cart", "duration": 600}]}' >"$work/slow.json"
  "$s2m" plan --schedule - <"$work/slow.json" >"$work/slow.out" || fail "plan from stdin exited $?"
  grep -q "outside the" "$work/slow.out" || fail "no warning for a clamped speed: $(head -c 400 "$work/slow.out")"
  ;;
schedule_default)
  # The built-in story's schedule, and the same story from a file and from stdin; then its plan.
  "$s2m" schedule >"$work/s.json" || fail "schedule exited $?"
  node -e '
    const j = JSON.parse(require("fs").readFileSync(process.argv[1], "utf8"));
    const got = j.actions.map(a => a.text + "@" + (a.location || "-")).join(" | ");
    const want = "dance@modest buildings | dance@trees | run@food cart | wave@- | eat@- | bow@- | walk slowly@modest buildings | wave goodbye with both hands@modest buildings";
    if (got !== want) { console.error("got  " + got + "\nwant " + want); process.exit(1); }
    if (!j.actions[4].unmatched || j.warnings.length !== 1) { console.error("eat is not reported"); process.exit(1); }
  ' "$work/s.json" || fail "default schedule"
  printf 'Anna jogged to the pier and waved with both hands for ten seconds.' >"$work/story.txt"
  "$s2m" schedule --story "$work/story.txt" >"$work/a.json" || fail "schedule --story exited $?"
  "$s2m" schedule --story - <"$work/story.txt" >"$work/b.json" || fail "schedule --story - exited $?"
  cmp -s "$work/a.json" "$work/b.json" || fail "file and stdin differ"
  grep -q '"location":"dock"' "$work/a.json" || fail "the pier is the dock: $(cat "$work/a.json")"
  grep -q '"duration":10' "$work/a.json" || fail "ten seconds: $(cat "$work/a.json")"
  "$s2m" plan --schedule "$work/a.json" >"$work/plan.json" || fail "plan of the schedule exited $?"
  ;;
schedule_errors)
  expect_error 2 "$(printf '%s' "$work/none.txt" | sed 's/[.]/\\./g')" "$s2m" schedule --story "$work/none.txt"
  printf '{"locations": 3}' >"$work/bad_scene.json"
  expect_error 2 ".*bad_scene\\.json: /locations" "$s2m" schedule --scene "$work/bad_scene.json"
  printf 'The sun was shining.' | "$s2m" schedule --story - >"$work/empty.json" || fail "a story with no action exited $?"
  grep -q '"actions":\[\]' "$work/empty.json" || fail "expected no actions: $(cat "$work/empty.json")"
  ;;
schedule_llm)
  # Against a real HTTP server on 127.0.0.1 that answers like a chat-completions endpoint: a good
  # answer, JSON inside prose, an invalid answer then a good one, a wrong schema, a 500 and a timeout.
  # Each ends in a schedule (the LLM's or the rule-based fallback's, with a warning), never a hang,
  # and the key never appears in any output.
  key="s2m-test-key-$RANDOM$RANDOM"
  python3 "$(dirname "${BASH_SOURCE[0]}")/fake_llm.py" "$work/port" "$work/server.log" "$key" &
  server=$!
  trap 'kill $server 2>/dev/null' EXIT
  for _ in $(seq 100); do [ -s "$work/port" ] && break; sleep 0.05; done
  [ -s "$work/port" ] || fail "the fake LLM server did not start"
  url="http://127.0.0.1:$(cat "$work/port")/v1"
  printf 'We ran to the hot dog stand and waved goodbye.' >"$work/story.txt"
  run_llm() {   # run_llm SCENARIO [more options]: stdout to $work/SCENARIO.json, stderr to .err
    local scenario=$1; shift
    S2M_LLM_API_KEY=$key timeout 30 "$s2m" schedule --story "$work/story.txt" \
      --llm "$url" --model "$scenario" "$@" >"$work/$scenario.json" 2>"$work/$scenario.err" ||
      fail "$scenario: exited $?: $(cat "$work/$scenario.err")"
    ! grep -q "$key" "$work/$scenario.json" "$work/$scenario.err" || fail "$scenario: the key appears in the output"
  }
  check() {   # check SCENARIO EXPECT(llm|fallback) WARNING-REGEX
    node -e '
      const [file, expect, warning] = process.argv.slice(1);
      const j = JSON.parse(require("fs").readFileSync(file, "utf8"));
      // The server answer has a 4 s wave; the rule-based fallback gives no duration and keeps the sentence.
      const llm = j.actions.length === 2 && j.actions[0].location === "food cart" && j.actions[1].duration === 4 && !j.actions[0].sentence;
      if ((expect === "llm") !== llm) { console.error("expected the " + expect + " schedule: " + JSON.stringify(j).slice(0, 300)); process.exit(1); }
      if (warning && !j.warnings.some(w => new RegExp(warning).test(w))) { console.error("no warning /" + warning + "/: " + JSON.stringify(j.warnings)); process.exit(1); }
      if (!warning && j.warnings.length) { console.error("unexpected warnings: " + JSON.stringify(j.warnings)); process.exit(1); }
    ' "$work/$1.json" "$2" "${3:-}" || fail "$1"
  }
  run_llm good && check good llm
  grep -q "^good 1 auth=ok path=/v1/chat/completions" "$work/server.log" || fail "the key was not sent as a bearer token"
  run_llm prose && check prose llm
  run_llm invalid-then-good && check invalid-then-good llm "first answer was invalid"
  run_llm wrong-schema && check wrong-schema fallback "LLM scheduler failed .*/actions: missing"
  [ "$(grep -c '^wrong-schema' "$work/server.log")" -eq 2 ] || fail "a bad answer is retried exactly once"
  run_llm error500 && check error500 fallback "HTTP 500"
  start=$(date +%s)
  run_llm timeout --llm-timeout 1 && check timeout fallback "LLM scheduler failed"
  [ $(( $(date +%s) - start )) -le 3 ] || fail "the 1 s timeout took $(( $(date +%s) - start )) s"
  expect_error 2 "--llm" "$s2m" schedule --llm "ftp://x" --model m
  expect_error 2 "--llm-timeout" "$s2m" schedule --llm "$url" --model good --llm-timeout 0
  ;;
*) fail "unknown test $test" ;;
esac
