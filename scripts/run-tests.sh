#!/usr/bin/env bash
# Set-up, build, and the whole test suite (CTest over the Catch2 tests).
#   scripts/run-tests.sh             the Release build in build/
#   scripts/run-tests.sh --sanitize  also a build with AddressSanitizer and UndefinedBehaviorSanitizer
#                                    (no recovery: the first report fails the test) in build-sanitize/,
#                                    and the suite again on it
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
sanitize=0
case "${1:-}" in
  "") ;;
  --sanitize) sanitize=1 ;;
  *) echo "usage: scripts/run-tests.sh [--sanitize]" >&2; exit 2 ;;
esac
"$root/scripts/build.sh"
ctest --test-dir "$root/build" --output-on-failure -j "$(nproc)"
if [ "$sanitize" = 1 ]; then
  flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  cmake -S "$root" -B "$root/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_C_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
  cmake --build "$root/build-sanitize" -j "$(nproc)"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$root/build-sanitize" --output-on-failure -j "$(nproc)"
fi
