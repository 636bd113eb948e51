#!/usr/bin/env bash
# Pinned pure-Python PyPI packages that Debian lacks, installed for /usr/bin/python3 into
# <workspace>/.deps/python (no system site-packages touched). The catkin env hook of
# skater_description puts that folder on PYTHONPATH, so rosrun, roslaunch and rostest find it.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
ws=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
req="$ws/scripts/requirements.txt"
dest="$ws/.deps/python"
stamp="$dest/.requirements.sha256"
want=$(sha256sum "$req" | cut -d' ' -f1)
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then exit 0; fi
log="$ws/build/pydeps.log"
mkdir -p "$ws/build"
n=$(grep -vc '^\s*#' "$req")
echo "pydeps: installing $n pinned packages into $dest (log: $log)"
rm -rf "$dest"; mkdir -p "$dest"
if ! /usr/bin/python3 -m pip install --disable-pip-version-check --root-user-action=ignore --no-deps --no-compile \
  --target "$dest" -r "$req" > "$log" 2>&1; then
  tail -n 40 "$log"
  echo "pydeps: pip failed (full log: $log)" >&2
  exit 1
fi
echo "$want" > "$stamp"
echo "pydeps: installed $n packages"
