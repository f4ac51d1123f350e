#!/usr/bin/env python3
"""The traffic of a live fleet for bench/node_cpu.sh, as one rospy process.

Every robot follows its latest reservation (robots/<id>/reserved_path) on ROS
time and reports OK with where that reservation has it (`--rate` per robot
per second): at the station whose window it is in, else on the segment
between two visits with its centre's offset. An idle robot (parked at the
end of its reservation) gets a new delivery after `--dwell-s`: from where it
is to a random load port. The first tasks go out at `--release-rate` a
second. Every `--late-every-s` one robot that is driving reports LATE
(`--late-delay-s`); one robot breaks down `--fault-at-s` into the window and
is repaired `--repair-after-s` later (it reports nothing meanwhile). The
counts over the measured window go to stdout as `key value` lines.

    node_cpu_traffic.py MAP ROBOTS --warmup-s W --window-s S [options]
"""
import argparse
import os
import random
import sys

import rospy
from rail_planner.msg import DeliveryTask, ReservedPath, RobotStatus

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fab_workshop  # noqa: E402  (the same map reading and load ports as the workshop file)

L_N, L_A, CELL_M = 0.5, 0.4, 1.0  # the kinematics fab_workshop.py writes
HALF = (L_N + L_A) / 2.0          # the centre's distance from a station when the body touches its zone
STRATEGIES = {ReservedPath.INITIAL: "initial", ReservedPath.DELAY_WAITING: "delay_waiting",
              ReservedPath.REPLANNING: "replanning", ReservedPath.FORCED: "forced", ReservedPath.HOLD: "hold",
              ReservedPath.JOINT: "joint", ReservedPath.FOLLOW_ORDER: "follow_order"}


class Fleet:
    def __init__(self, a, ports):
        self.a = a
        self.ports = ports
        self.rng = random.Random(a.seed)
        self.paths = {}      # robot id -> latest ReservedPath
        self.idle_since = {}  # robot id -> ROS time (s) first seen idle
        self.busy = set()    # robots given a task whose new plan has not come yet
        self.faulted = None
        self.counts = dict(status_ok=0, status_late=0, status_fault=0, status_cleared=0,
                           tasks=0, paths_received=0)
        self.status_pub = rospy.Publisher("robots/status", RobotStatus, queue_size=1000)
        self.task_pub = rospy.Publisher("tasks", DeliveryTask, queue_size=1000)
        self.subs = [rospy.Subscriber(f"robots/{i}/reserved_path", ReservedPath, self.on_path, queue_size=10)
                     for i in range(1, a.robots + 1)]
        self.next_task_id = 1

    def on_path(self, msg):
        old = self.paths.get(msg.robot_id)
        if old is not None and old.plan_id >= msg.plan_id:
            return
        self.paths[msg.robot_id] = msg
        self.busy.discard(msg.robot_id)
        self.counts["paths_received"] += 1
        name = STRATEGIES.get(msg.strategy, str(msg.strategy)) if msg.status == ReservedPath.PLANNED else "not_planned"
        self.counts["paths_" + name] = self.counts.get("paths_" + name, 0) + 1

    def where(self, path, now):
        """(location, station, seg_from, seg_to, offset, driving) of the robot at ROS time now (s)."""
        v = path.visits
        if not v:
            return None
        for i, visit in enumerate(v):
            t_in = visit.t_in.to_sec()
            t_out = float("inf") if visit.open_ended else visit.t_out.to_sec()
            if now < t_in:
                if i == 0:
                    return (RobotStatus.AT_STATION, visit.station, 0, 0, 0.0, False)
                prev_out = v[i - 1].t_out.to_sec()
                frac = min(1.0, max(0.0, (now - prev_out) / max(1e-9, t_in - prev_out)))
                offset = HALF + frac * (CELL_M - 2 * HALF)
                return (RobotStatus.ON_SEGMENT, 0, v[i - 1].station, visit.station, offset, True)
            if now <= t_out:
                return (RobotStatus.AT_STATION, visit.station, 0, 0, 0.0, i + 1 < len(v))
        return None  # past the reservation's last window (beyond the horizon): a heartbeat

    def late_where(self, path, now):
        """Where a LATE report places the robot: the station of the window it is in while in the
        window's first half, else driving into the next one (the coordinator counts a robot
        through the later part of a window as heading on)."""
        w = self.where(path, now)
        if w is None or w[0] != RobotStatus.AT_STATION:
            return w
        v = path.visits
        for i, visit in enumerate(v[:-1]):
            t_in, t_out = visit.t_in.to_sec(), visit.t_out.to_sec()
            if visit.station == w[1] and t_in <= now <= t_out:
                if now > 0.5 * (t_in + t_out):
                    return (RobotStatus.ON_SEGMENT, 0, visit.station, v[i + 1].station, HALF, True)
                break
        return w

    def status(self, robot, code, now, pos=None, delay=0.0):
        m = RobotStatus(robot_id=robot, status=code, stamp=rospy.Time.from_sec(now), delay_s=delay)
        if pos is not None:
            m.location, m.station, m.segment_from, m.segment_to, m.offset_m, driving = pos
            m.speed_mps = 1.0 if m.location == RobotStatus.ON_SEGMENT else 0.0
        self.status_pub.publish(m)

    def idle(self, robot, now):
        p = self.paths.get(robot)
        if p is None or robot in self.busy or robot == self.faulted or p.status != ReservedPath.PLANNED:
            return None
        last = p.visits[-1] if p.visits else None
        if last is None or not last.open_ended or now < last.t_in.to_sec() + 1.0:
            return None
        return last.station

    def give_task(self, robot, station, now):
        to = self.rng.choice(self.ports)
        while to == station:
            to = self.rng.choice(self.ports)
        self.task_pub.publish(DeliveryTask(task_id=self.next_task_id, from_station=station, to_station=to,
                                           has_robot=True, robot_id=robot))
        self.next_task_id += 1
        self.busy.add(robot)
        self.counts["tasks"] += 1

    def driving_robot(self, now):
        cands = [r for r, p in self.paths.items() if r != self.faulted and r not in self.busy
                 and (w := self.where(p, now)) is not None and w[5]]
        return self.rng.choice(cands) if cands else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("map")
    ap.add_argument("robots", type=int)
    ap.add_argument("--seed", type=int, default=11)
    ap.add_argument("--warmup-s", type=float, default=40.0)
    ap.add_argument("--window-s", type=float, default=60.0)
    ap.add_argument("--rate", type=float, default=2.0, help="OK reports per robot per second")
    ap.add_argument("--release-rate", type=float, default=10.0, help="first tasks per second")
    ap.add_argument("--dwell-s", type=float, default=5.0)
    ap.add_argument("--late-every-s", type=float, default=5.0)
    ap.add_argument("--late-delay-s", type=float, default=3.0)
    ap.add_argument("--fault-at-s", type=float, default=15.0)
    ap.add_argument("--repair-after-s", type=float, default=20.0)
    a = ap.parse_args(rospy.myargv()[1:])
    rospy.init_node("node_cpu_traffic", disable_signals=True)
    ports = fab_workshop.load_ports(fab_workshop.read_grid(a.map))
    fleet = Fleet(a, ports)

    tick = 1.0 / (a.rate * a.robots)  # one robot's report per tick, round robin
    start = rospy.get_time()
    while start == 0.0:
        rospy.sleep(0.05)
        start = rospy.get_time()
    window_start, window_end = start + a.warmup_s, start + a.warmup_s + a.window_s
    at_start = None
    next_release = start
    released = set()
    next_late = window_start
    fault_at, repair_at = window_start + a.fault_at_s, window_start + a.fault_at_s + a.repair_after_s
    robot = 0
    rate = rospy.Rate(1.0 / tick)
    while not rospy.is_shutdown():
        now = rospy.get_time()
        if now >= window_end:
            break
        if at_start is None and now >= window_start:
            at_start = dict(fleet.counts)
        robot = robot % a.robots + 1
        p = fleet.paths.get(robot)
        if robot != fleet.faulted and p is not None:
            fleet.status(robot, RobotStatus.OK, now, fleet.where(p, now))
            fleet.counts["status_ok"] += 1
            if robot in released:
                station = fleet.idle(robot, now)
                if station is not None:
                    fleet.idle_since.setdefault(robot, now)
                    if now - fleet.idle_since[robot] >= a.dwell_s:
                        del fleet.idle_since[robot]
                        fleet.give_task(robot, station, now)
        if now >= next_release and len(released) < a.robots:
            r = len(released) + 1
            station = fleet.idle(r, now) if r in fleet.paths else None
            if station is not None:
                released.add(r)
                fleet.give_task(r, station, now)
                next_release = now + 1.0 / a.release_rate
        if now >= next_late:
            next_late = now + a.late_every_s
            r = fleet.driving_robot(now)
            if r is not None:
                fleet.status(r, RobotStatus.LATE, now, fleet.late_where(fleet.paths[r], now), a.late_delay_s)
                fleet.counts["status_late"] += 1
        if fleet.faulted is None and fault_at <= now < repair_at:
            r = fleet.driving_robot(now)
            if r is not None:
                fleet.faulted = r
                fleet.status(r, RobotStatus.FAULT, now, fleet.where(fleet.paths[r], now))
                fleet.counts["status_fault"] += 1
        if fleet.faulted is not None and now >= repair_at and fleet.counts["status_cleared"] == 0:
            fleet.status(fleet.faulted, RobotStatus.CLEARED, now)
            fleet.counts["status_cleared"] += 1
            fleet.faulted = None
        rate.sleep()
    end = dict(fleet.counts)
    at_start = at_start or {k: 0 for k in end}
    print(f"released {len(released)}")
    for k in sorted(end):
        print(f"{k} {end[k] - at_start.get(k, 0)}")
    sys.stdout.flush()


if __name__ == "__main__":
    main()
