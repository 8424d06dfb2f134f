#!/usr/bin/env bash
# Every dependency in Cargo.toml must be used by name in src/, tests/ or benches/ — except the
# GUI crates pinned only to keep one version of each (../shared/design/STACK.md), listed here.
set -euo pipefail
cd "$(dirname "$0")/.."
pinned_only="winit egui-winit"
deps=$(awk '/^\[(dev-)?dependencies\]/{on=1; next} /^\[/{on=0} on && /^[A-Za-z0-9_-]+ *=/{print $1}' Cargo.toml)
bad=0
for d in $deps; do
  case " $pinned_only " in *" $d "*) continue ;; esac
  ident=${d//-/_}
  if ! grep -rqE "(\b${ident}::|use ${ident}\b|extern crate ${ident}\b)" src tests benches; then
    echo "unused dependency: $d"
    bad=1
  fi
done
exit $bad
