#!/usr/bin/env bash
# skater_can: cross-checks the C++ codec against cantools reading the DBC, both ways
# (src/skater_can/scripts/cantools_crosscheck.py). Creates a venv with the pinned cantools
# (scripts/requirements-cantools.txt) once. $1 = results dir; writes $1/skater_can/cantools.xml.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
results=$1
req=$ws/scripts/requirements-cantools.txt
venv=$ws/.deps/cantools_venv
want=$(sha256sum "$req" | cut -d' ' -f1)
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$venv/.requirements.sha256" 2>/dev/null)" != "$want" ]; then
  echo "can_cantools: creating $venv"
  rm -rf "$venv"
  /usr/bin/python3 -m venv "$venv"
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps -r "$req"
  echo "$want" > "$venv/.requirements.sha256"
fi
pkg=$ws/src/skater_can
tool=$ws/devel/lib/skater_can/skater_can_golden
[ -x "$tool" ] || { echo "can_cantools: $tool not built" >&2; exit 1; }
"$venv/bin/python" "$pkg/scripts/cantools_crosscheck.py" --dbc "$pkg/dbc/skater_box.dbc" \
  --golden-tool "$tool" --golden "$pkg/test/golden_vectors.txt" --junit "$results/skater_can/cantools.xml"
