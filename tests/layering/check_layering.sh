#!/usr/bin/env bash
# The include graph against the layering of docs/architecture.md: each module includes only the
# modules it may depend on, nobody includes another module's internal/ headers (but for the shared
# common/internal/, and that from .cc files and internal/ headers only), and public headers include
# only the standard library, Eigen and Ferry's own headers.
# Usage: check_layering.sh SOURCE_DIR   (exit 1 and one line per violation when the graph breaks a rule)
set -euo pipefail
cd "$1"

# The "depends on" column of docs/architecture.md (apps/ wires everything and is not checked).
declare -A allowed=(
  [common]=""
  [geometry]="common"
  [scenario]="common geometry"
  [ltl]="common"
  [dynamics]="common geometry scenario"
  [navfn]="common geometry scenario dynamics"
  [verify]="common geometry scenario"
  [viz]="common geometry scenario ltl"
  [campaign]="common scenario viz"
  [planning_bridge]="common scenario ltl"
  [pipeline]="common geometry scenario ltl planning_bridge dynamics navfn verify"
)

violations=0
report() { echo "layering: $*"; violations=$((violations + 1)); }

for module in "${!allowed[@]}"; do
  [ -d "$module" ] || { report "$module/: module folder missing"; continue; }
  while IFS=: read -r file line include; do
    target=${include%%/*}
    if [ "$target" != "$module" ] && [[ " ${allowed[$module]} " != *" $target "* ]]; then
      report "$file:$line: $module/ must not include $include ($module depends on: ${allowed[$module]:-nothing})"
    fi
    if [[ "$include" == common/internal/* ]]; then
      # Shared by the modules above common, but it carries third-party types (the YAML reader's yaml-cpp).
      if [[ "$file" == *.h && "$file" != */internal/* ]]; then
        report "$file:$line: public header includes $include: its third-party types belong in .cc files or internal/"
      fi
    elif [ "$target" != "$module" ] && [[ "$include" == */internal/* ]]; then
      report "$file:$line: $include is internal to $target/"
    fi
  done < <(grep -rHnoE --include='*.h' --include='*.cc' '^#include "[a-z_]+/[^"]+"' "$module" |
           sed -E 's/^([^:]+):([0-9]+):#include "([^"]+)"/\1:\2:\3/')
  # Public headers (not internal/) expose only Ferry's own types, the standard library and Eigen.
  while IFS=: read -r file line include; do
    case "$include" in
      Eigen/*) ;;
      *[./]*) report "$file:$line: public header includes <$include>: third-party types belong in .cc files or internal/" ;;
    esac
  done < <(find "$module" -name '*.h' -not -path '*/internal/*' -print0 | xargs -0 -r grep -HnoE '^#include <[^>]+>' |
           sed -E 's/^([^:]+):([0-9]+):#include <([^>]+)>/\1:\2:\3/')
done

# Inside ltl/, planning/ builds on automata/ and never the reverse.
while IFS=: read -r file line include; do
  report "$file:$line: ltl/automata/ must not include $include (planning builds on the automata, not the reverse)"
done < <(grep -rHnoE --include='*.h' --include='*.cc' '^#include "ltl/planning/[^"]+"' ltl/automata |
         sed -E 's/^([^:]+):([0-9]+):#include "([^"]+)"/\1:\2:\3/')

if [ "$violations" -gt 0 ]; then
  echo "layering: $violations violations of docs/architecture.md"
  exit 1
fi
echo "layering: the include graph of ${#allowed[@]} modules follows docs/architecture.md"
