# Source with a distro name (jazzy | kilted): the environment of a ROS 2 peer built by
# scripts/setup_ros2.sh, on the loopback-only Fast DDS profile.
#   source scripts/ros2_env.sh kilted && python3 -c "import rclpy, openral_msgs.msg"
_openral_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
_openral_venv="$_openral_root/.venv-ros-$1"
_openral_install="$_openral_root/build-ros2/$1/install"
export PATH="$_openral_venv/bin:$PATH"
export AMENT_PREFIX_PATH="$_openral_install:$_openral_venv"
# Not inherited: the HAL build's Python IDL classes (build/python) would shadow ROS 2's packages.
# client/src: openral_client, for its stdlib-only openral_client.process (starting the node).
export PYTHONPATH="$_openral_install/lib/python3.11/site-packages:$_openral_root/client/src"
export LD_LIBRARY_PATH="$_openral_install/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export RMW_IMPLEMENTATION=rmw_fastrtps_cpp
# Fast DDS 2.14 (Jazzy) reads the first name, 3.x (Kilted) the second.
export FASTRTPS_DEFAULT_PROFILES_FILE="$_openral_root/config/fastdds-loopback.xml"
export FASTDDS_DEFAULT_PROFILES_FILE="$_openral_root/config/fastdds-loopback.xml"
export CYCLONEDDS_URI="file://$_openral_root/config/cyclonedds-loopback.xml"
unset _openral_root _openral_venv _openral_install
