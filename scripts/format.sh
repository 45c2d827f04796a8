#!/usr/bin/env bash
# Formats every C++ file of the project with .clang-format.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cd "${SIL_ROOT}"
find include src tools test bench nodes -name '*.h' -o -name '*.cpp' 2>/dev/null | xargs clang-format -i
