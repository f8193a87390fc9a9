#!/usr/bin/env bash
# Runs clang-tidy (configuration: the repository's .clang-tidy) over every source file of base/,
# dem/, fem/, coupling/ and app/, in parallel. Exits non-zero if clang-tidy prints any warning or error.
#
#   tests/format/run_clang_tidy.sh [file...]   (paths from the repository root; default: every
#                                               .cpp/.cc of those four directories)
#
# Environment: CLANG_TIDY (default clang-tidy), BUILD_DIR (default <root>/build-tidy), JOBS
# (default nproc). Only a configure is needed: clang-tidy reads compile_commands.json and the
# header that configure generates (generated/dem/contact/model_headers.hpp); nothing is built.
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd -P)"
build="${BUILD_DIR:-${root}/build-tidy}"
tidy="${CLANG_TIDY:-clang-tidy}"
jobs="${JOBS:-$(nproc)}"

command -v "${tidy}" >/dev/null || { echo "run_clang_tidy: ${tidy} not found" >&2; exit 2; }

cmake -S "${root}" -B "${build}" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON >/dev/null
[[ -f "${build}/compile_commands.json" ]] ||
  { echo "run_clang_tidy: no ${build}/compile_commands.json" >&2; exit 2; }

cd "${root}"
if (($# > 0)); then
  files=("$@")
else
  # Only files in the compile database (fem/ is left out of it where deal.II is missing).
  mapfile -t files < <(find base dem fem coupling app -type f \( -name '*.cpp' -o -name '*.cc' \) |
    sort | while read -r f; do
      grep -qF "\"${root}/${f}\"" "${build}/compile_commands.json" && echo "${f}"
    done)
fi
((${#files[@]} > 0)) || { echo "run_clang_tidy: no files" >&2; exit 2; }

log="$(mktemp)"
trap 'rm -f "${log}"' EXIT
# One clang-tidy per file; each one's output is written in one piece, so that lines of parallel
# runs do not interleave, less the "N warnings generated." count (mostly suppressed ones from
# system headers). -DPULVIS_NO_SIMD_CLONES: clang refuses GCC's flatten + target_clones on the
# pair kernel (dem/engine/pair_kernel.cpp); without the clones the code analysed is the same.
set +e
printf '%s\0' "${files[@]}" |
  xargs -0 -P "${jobs}" -I{} sh -c 'out="$("$0" --quiet --extra-arg=-DPULVIS_NO_SIMD_CLONES \
    -p "$1" "$2" 2>&1)"; rc=$?; printf "%s\n" "${out}" |
    grep -Ev "^[0-9]+ (warnings?|errors?)( and [0-9]+ errors?)? generated\.$|^$"; exit ${rc}' \
    "${tidy}" "${build}" {} |
  tee "${log}"
rc=${PIPESTATUS[1]}
set -e

# clang-tidy prints each diagnostic of a header once per translation unit: count unique ones.
n_warn=$({ grep -E '^[^ ]+:[0-9]+:[0-9]+: warning: ' "${log}" || true; } | sort -u | wc -l)
n_err=$({ grep -E '^[^ ]+:[0-9]+:[0-9]+: error: ' "${log}" || true; } | sort -u | wc -l)
if ((n_warn + n_err > 0 || rc != 0)); then
  echo "run_clang_tidy: ${n_warn} warning(s), ${n_err} error(s) in ${#files[@]} file(s)" \
    "(clang-tidy exit status ${rc})"
  exit 1
fi
echo "run_clang_tidy: clean, ${#files[@]} file(s)"
