# Sourced by the workspace's scripts: install what is missing, build incrementally, source.
# /usr/bin comes first on PATH: the pyenv python3 on some machines cannot import rospy.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
SKATER_WS=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
export SKATER_WS
export ROS_HOME=${ROS_HOME:-$SKATER_WS/build/ros_home}
export PYTHONDONTWRITEBYTECODE=1

skater_setup() {
  "$SKATER_WS/scripts/deps.sh"
  "$SKATER_WS/scripts/pydeps.sh"
  mkdir -p "$ROS_HOME"
  echo "build: catkin_make (log: build.log; a first build takes a few minutes)" >&2
  (cd "$SKATER_WS" && catkin_make -j"$(nproc)" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
      -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCATKIN_ENABLE_TESTING=ON "$@" > build.log 2>&1) || {
    tail -n 60 "$SKATER_WS/build.log"; echo "build failed (full log: build.log)" >&2; return 1; }
  set +u
  # shellcheck disable=SC1091
  source "$SKATER_WS/devel/setup.bash"
  set -u
}
