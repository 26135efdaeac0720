#!/usr/bin/env bash
# End-to-end tests of the mbtrack command-line tool: exit codes, messages and outputs.
# Run by ctest with MBTRACK set to the binary.
set -u
fail=0
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# expect_fail NAME PATTERN CMD...: CMD must exit non-zero (not crash) and print PATTERN.
expect_fail() {
  local name="$1" pattern="$2"; shift 2
  local out rc
  out="$("$@" 2>&1)"; rc=$?
  if [ $rc -eq 0 ] || [ $rc -ge 128 ] || ! grep -qiE "$pattern" <<<"$out"; then
    echo "FAIL $name: rc=$rc, wanted /$pattern/, got: $out"; fail=1
  else
    echo "ok   $name"
  fi
}
# expect_ok NAME CMD...: CMD must exit 0.
expect_ok() {
  local name="$1"; shift
  local out
  if ! out="$("$@" 2>&1)"; then echo "FAIL $name: $out"; fail=1; else echo "ok   $name"; fi
}

expect_ok version "$MBTRACK" --version
expect_fail no_command "subcommand" "$MBTRACK"

for f in "$(dirname "$0")"/cli_tests/*.sh; do
  [ -e "$f" ] || continue
  # shellcheck source=/dev/null
  source "$f"
done
exit $fail
