#!/usr/bin/env bash
# check_core_isolation.sh — the OS-free libraries (firmware/core, firmware/protocol, firmware/app's node) include only Eigen,
# freestanding-friendly standard headers and each other; they link only Eigen (and the HAL's plain headers).
# Usage: check_core_isolation.sh <source_dir> <core link libs> <protocol link libs>
# Exit 0 when clean; otherwise prints every offending line and exits 1.
set -u
src=$1; core_libs=$2; proto_libs=$3
status=0

# Standard headers that need no OS, no heap-by-design and no I/O. Anything else is rejected.
allowed_std='array|cstdint|cstddef|cmath|limits|numbers|type_traits|algorithm|utility|bit|cstring|climits|cfloat|concepts|initializer_list|iterator|span|optional|tuple'

# check_dir <dir> <allowed project prefixes> [extra allowed std headers for this dir only]
check_dir() {
  local dir=$1 allowed_project=$2 extra_std=${3:-}
  while IFS= read -r hit; do
    file=${hit%%:*}; rest=${hit#*:}; line=${rest%%:*}; text=${rest#*:}
    inc=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*([<"])([^>"]+)[>"].*/\1\2/' <<<"$text")
    kind=${inc:0:1}; name=${inc:1}
    ok=0
    if [[ $kind == '<' ]]; then
      [[ $name =~ ^Eigen/ ]] && ok=1
      [[ $name =~ ^($allowed_std)$ ]] && ok=1
      [[ -n $extra_std && $name =~ ^($extra_std)$ ]] && ok=1
    else
      [[ $name =~ ^($allowed_project)/ ]] && ok=1
    fi
    if [[ $ok -eq 0 ]]; then
      echo "FORBIDDEN include in OS-free code: $file:$line: $text"
      status=1
    fi
  done < <(grep -rnE '^[[:space:]]*#[[:space:]]*include' "$dir" --include='*.hpp' --include='*.cpp' --include='*.h')
}

check_dir "$src/firmware/core" 'core'
check_dir "$src/firmware/protocol" 'core|protocol|hal/CanFrame.hpp|hal'
# firmware/app may use <atomic> (lock-free telemetry hand-off, app/SpscRing.hpp); core and protocol may not.
check_dir "$src/firmware/app" 'core|protocol|hal|app' 'atomic'

# Link check: the core links Eigen only; private build-flag targets arrive as private:<name>.
for lib in $core_libs; do
  case $lib in
    Eigen3::Eigen|private:auv_warnings|private:auv_embedded_flags) ;;
    *) echo "FORBIDDEN link dependency of auv_core: $lib"; status=1 ;;
  esac
done
for lib in $proto_libs; do
  case $lib in
    auv_core|auv_hal_headers|Eigen3::Eigen|private:auv_warnings|private:auv_embedded_flags) ;;
    *) echo "FORBIDDEN link dependency of auv_protocol: $lib"; status=1 ;;
  esac
done

# Language rules: no exceptions, no dynamic-size Eigen, no heap. Comments are stripped before matching.
pattern='\bthrow\b|\btry[[:space:]]*\{|\bcatch[[:space:]]*\(|(^|[^[:alnum:]_])new[[:space:]]+[[:alpha:]_:]|\bdelete[[:space:]]+[[:alpha:]_]|\b(malloc|calloc|realloc|free)[[:space:]]*\(|Eigen::Dynamic|\b(Matrix|Vector)X[dfi]\b|std::(vector|string|map|function|shared_ptr|unique_ptr|list|deque)\b'
while IFS= read -r f; do
  while IFS= read -r hit; do
    echo "FORBIDDEN construct in OS-free code: $f:$hit"; status=1
  done < <(sed -E 's#//.*$##' "$f" | grep -nE "$pattern")
done < <(find "$src/firmware/core" "$src/firmware/protocol" "$src/firmware/app" -name '*.hpp' -o -name '*.cpp')

[[ $status -eq 0 ]] && echo "core isolation: OK (includes, links, constructs)"
exit $status
