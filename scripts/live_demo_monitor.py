#!/usr/bin/env python3
"""The live demo's scoreboard (scripts/live_demo.sh): listens to the node and
the robots for DURATION seconds and prints deliveries done, replans and the
worst reservation latency.

  live_demo_monitor.py DURATION TASK...   TASK = robot:from:to

* a delivery is done when its robot reported itself at `to` after it had
  been at `from` (robots/status, as the bridge forwards it from LCM);
* a replan is a reservation whose plan_id grew after the robot's first
  (reserved_paths);
* the reservation latency is the time from a robot's LATE, FAULT or CLEARED
  report to the next reserved_paths with a plan_id raised for any robot,
  when that comes within 2 s (else the event changed no plan: unanswered).
"""
import sys
import time

import rospy
from rail_planner.msg import ReservedPaths, RobotStatus


def main():
    duration = float(sys.argv[1])
    tasks = [tuple(int(x) for x in t.split(":")) for t in sys.argv[2:]]
    rospy.init_node("live_demo_monitor", anonymous=True)
    at_pickup = set()
    done = set()
    plan_ids = {}
    replans = [0]
    pending = []  # wall times of events not yet answered by a new plan
    latencies = []
    unanswered = [0]

    def on_status(msg):
        if msg.status in (RobotStatus.LATE, RobotStatus.FAULT, RobotStatus.CLEARED):
            pending.append(time.time())
            print("monitor: robot %d %s" % (msg.robot_id, {1: "FAULT", 2: "CLEARED", 3: "LATE"}[msg.status]),
                  flush=True)
        if msg.location != RobotStatus.AT_STATION:
            return
        for i, (robot, pickup, dropoff) in enumerate(tasks):
            if robot != msg.robot_id or i in done:
                continue
            if msg.station == pickup:
                at_pickup.add(i)
            elif msg.station == dropoff and i in at_pickup:
                done.add(i)
                print("monitor: delivery %d done by robot %d (%d -> %d)" % (i + 1, robot, pickup, dropoff), flush=True)

    def on_paths(msg):
        raised = False
        for path in msg.paths:
            last = plan_ids.get(path.robot_id)
            if last is not None and path.plan_id > last:
                replans[0] += 1
                raised = True
            plan_ids[path.robot_id] = path.plan_id
        if raised and pending:
            now = time.time()
            latencies.extend(now - t for t in pending if now - t <= 2.0)
            unanswered[0] += sum(1 for t in pending if now - t > 2.0)
            del pending[:]

    rospy.Subscriber("robots/status", RobotStatus, on_status, queue_size=1000)
    rospy.Subscriber("reserved_paths", ReservedPaths, on_paths, queue_size=100)
    end = time.time() + duration
    while time.time() < end and not rospy.is_shutdown():
        time.sleep(0.1)
    worst = "%.1f ms" % (1000 * max(latencies)) if latencies else "none (no event was answered)"
    print("deliveries done: %d of %d" % (len(done), len(tasks)))
    print("replans (reservations with a raised plan_id): %d" % replans[0])
    unanswered[0] += len(pending)
    print("worst reservation latency (robot event -> new reserved_paths): %s over %d events; %d changed no plan"
          % (worst, len(latencies), unanswered[0]))


if __name__ == "__main__":
    main()
