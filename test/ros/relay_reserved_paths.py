#!/usr/bin/python3
"""Relays rail_planner/ReservedPaths from `in` to `out` (latched).

A second process and a second implementation of the message: rospy decodes
each message with the Python code catkin generated from ros/msg and encodes
it again, so a round trip through it checks the generated messages, the
master and TCPROS, not only C++ against itself. (/usr/bin/python3: Debian's
ROS lives in the system Python, which a pyenv shim on PATH would not see.)
"""
import rospy
from rail_planner.msg import ReservedPaths


def main():
    rospy.init_node("reserved_paths_relay")
    publisher = rospy.Publisher("out", ReservedPaths, queue_size=10, latch=True)
    rospy.Subscriber("in", ReservedPaths, publisher.publish)
    rospy.spin()


if __name__ == "__main__":
    main()
