# Shared by the CLI test scripts (sourced; they set $work first).
fail() { echo "FAIL: $*" >&2; exit 1; }

# expect_error STATUS WHERE-REGEX CMD...: runs CMD, checks the status, that stderr is exactly one line
# `error: WHERE: WHAT` with WHERE matching the regex, and that nothing was printed on stdout.
expect_error() {
  local want=$1 where=$2; shift 2
  "$@" >"$work/out" 2>"$work/err"; local rc=$?
  [ "$rc" -eq "$want" ] || fail "$* exited $rc, expected $want; stderr: $(cat "$work/err")"
  [ "$(wc -l <"$work/err")" -eq 1 ] || fail "$*: expected one line on stderr, got: $(cat "$work/err")"
  grep -Eq "^error: ${where}: .+" "$work/err" || fail "$*: stderr '$(cat "$work/err")' does not match 'error: ${where}: ...'"
  [ ! -s "$work/out" ] || fail "$*: printed on stdout although it failed"
}
