#!/usr/bin/env bash
# Static checks, run by scripts/test.sh: every C++ file is formatted as .clang-format says
# (clang-format), and every library source passes .clang-tidy's checks (clang-tidy, likely bugs
# and needless copies; the tests and the Python bindings are not checked). Needs the build's
# compile_commands.json (scripts/build.sh makes it). Ends with `lint_findings: N`; exits 1 when
# N > 0. `scripts/lint.sh --fix-format` reformats the files instead of checking them.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${MBTRACK_BUILD_DIR:-$root/build}"
cd "$root"
mapfile -t files < <(git ls-files '*.cc' '*.h' 2>/dev/null || find src include bench fuzz tools tests -name '*.cc' -o -name '*.h')
if [ "${1:-}" = "--fix-format" ]; then
  clang-format -i "${files[@]}"
  echo "lint: reformatted ${#files[@]} files"
  exit 0
fi
[ -f "$build/compile_commands.json" ] || { echo "lint: no $build/compile_commands.json (run scripts/build.sh)" >&2; exit 1; }
findings=0
unformatted=$(clang-format --dry-run "${files[@]}" 2>&1 | grep -c 'warning:' || true)
if [ "$unformatted" -gt 0 ]; then
  clang-format --dry-run "${files[@]}" 2>&1 | grep 'warning:' | cut -d: -f1 | sort | uniq -c | sort -rn | head -n 20 >&2
  echo "lint: $unformatted lines differ from .clang-format (scripts/lint.sh --fix-format)" >&2
  findings=$((findings + unformatted))
fi
mapfile -t sources < <(printf '%s\n' "${files[@]}" | grep -E '^src/.*\.cc$' | grep -v '_test\.cc$' | grep -v '^src/python/')
tidy_log="$(mktemp)"
trap 'rm -f "$tidy_log"' EXIT
printf '%s\n' "${sources[@]}" | xargs -P "${MBTRACK_LINT_JOBS:-2}" -n 4 clang-tidy -p "$build" --quiet >"$tidy_log" 2>&1 || true
tidy=$(grep -cE '(error|warning): .*\[[a-z-]+.*\]$' "$tidy_log" || true)
if [ "$tidy" -gt 0 ]; then
  grep -E -A3 '(error|warning): .*\[[a-z-]+.*\]$' "$tidy_log" | head -n 60 >&2
  findings=$((findings + tidy))
fi
echo "lint_format_files: ${#files[@]}"
echo "lint_tidy_files: ${#sources[@]}"
echo "lint_findings: $findings"
[ "$findings" -eq 0 ]
