#!/usr/bin/env bash
# Installs the workspace's system dependencies from Debian's own packages, once.
# Idempotent and fast on a machine that already has them (dpkg check, no apt-get).
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH

PKGS=(
  # build
  catkin python3-catkin-pkg python3-catkin catkin-lint cmake g++ make libgtest-dev googletest
  zlib1g-dev libeigen3-dev liburdfdom-dev liburdfdom-headers-dev liburdfdom-tools liburdf-dev libyaml-cpp-dev
  libedit-dev  # the monitor CLI's line editing and history (BSD licensed; GNU readline is GPL)
  # ROS core
  ros-core-dev libroscpp-dev python3-rospy rosbash python3-roslaunch python3-rostopic
  python3-rosnode python3-rosunit librostest-dev python3-rostest ros-message-generation
  ros-message-runtime python3-genpy python3-gencpp libstd-msgs-dev python3-std-msgs
  libsensor-msgs-dev python3-sensor-msgs libgeometry-msgs-dev python3-geometry-msgs
  libtrajectory-msgs-dev python3-trajectory-msgs libdiagnostic-msgs-dev python3-diagnostic-msgs
  libdiagnostic-updater-dev python3-diagnostic-updater libactionlib-dev libactionlib-msgs-dev
  python3-actionlib python3-actionlib-msgs libvisualization-msgs-dev python3-visualization-msgs
  libstd-srvs-dev python3-std-srvs  # Trigger: the driver's argument-free services
  libdiagnostic-aggregator-dev libdiagnostic-aggregator-tools rosdiagnostic python3-dateutil  # the rig's health
  libtf2-ros-dev python3-tf2-ros libtf2-msgs-dev python3-tf2-msgs libtf2-dev
  librosbag-dev python3-rosbag ros-robot-state-publisher joint-state-publisher
  libnodelet-dev libnodeletlib-dev libnodeletlib-tools pluginlib-dev  # driver + sim in one process (lockstep)
  # python libraries
  python3-numpy python3-scipy python3-matplotlib python3-yaml python3-lxml python3-venv python3-pip
  python3-nose python3-pytest
  # viz, CAN tools, fuzzing
  rviz xvfb xauth x11-apps imagemagick can-utils clang libclang-rt-14-dev iproute2 clang-format
)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  # apt's own output goes to a log; on failure its tail is shown
  log=${SKATER_DEPS_LOG:-$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/build/deps.log}
  mkdir -p "$(dirname "$log")"
  echo "deps: installing ${#missing[@]} Debian packages (log: $log): ${missing[*]}"
  start=$SECONDS
  if ! { $SUDO apt-get update -qq &&
         DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"; } \
       > "$log" 2>&1; then
    tail -n 40 "$log"
    echo "deps: apt-get failed (full log: $log)" >&2
    exit 1
  fi
  echo "deps: installed ${#missing[@]} packages in $((SECONDS - start)) s"
fi
