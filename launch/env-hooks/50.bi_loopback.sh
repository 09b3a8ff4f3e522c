# Sourced by devel/setup.bash (so by bin/ws-env, make demo, make test and every roslaunch or
# rostest run from this workspace). ROS 1 has no authentication: anyone who can reach a node's
# ports can publish keypoints to it or call its services. Unless the user chose an address
# (ROS_IP or ROS_HOSTNAME, as a real-robot setup across machines must), the master and every
# rospy node bind to loopback only. See README.md, "Network exposure".
if [ -z "${ROS_IP:-}" ] && [ -z "${ROS_HOSTNAME:-}" ]; then
  export ROS_IP=127.0.0.1
fi
