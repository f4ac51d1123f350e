// Decodes the messages the C++ side wrote (lcm_java_interop write DIR) with
// LCM's Java implementation and the classes `lcm-gen --java` made from
// lcmtypes/, prints the same canonical dump as test/lcm/lcm_samples.hpp, and
// encodes them again for the C++ side to decode (java_<type>.bin). A decode
// with a different fingerprint or a short buffer throws: exit code 1.
import java.io.ByteArrayOutputStream;
import java.io.DataOutputStream;
import java.io.IOException;
import java.nio.file.Files;
import java.nio.file.Path;
import java.nio.file.Paths;

import lcm.lcm.LCMEncodable;
import rail_planner_lcm.reservation_t;
import rail_planner_lcm.robot_state_t;
import rail_planner_lcm.station_visit_t;
import rail_planner_lcm.tdoa_cycle_t;

public final class LcmInterop {
  private static String bits(double x) {
    return "0x" + Long.toHexString(Double.doubleToRawLongBits(x));
  }

  private static String hash(long h) {
    return "0x" + Long.toHexString(h);
  }

  private static String dump(robot_state_t m) {
    return "robot_state_t " + hash(robot_state_t.LCM_FINGERPRINT) + "\n"
        + "utime=" + m.utime + " robot_id=" + m.robot_id + " status=" + m.status
        + " location=" + m.location + " station=" + m.station + " segment_from=" + m.segment_from
        + " segment_to=" + m.segment_to + " offset_m=" + bits(m.offset_m) + " speed_mps=" + bits(m.speed_mps)
        + " delay_s=" + bits(m.delay_s) + "\n";
  }

  private static String dump(reservation_t m) {
    StringBuilder t = new StringBuilder();
    t.append("reservation_t ").append(hash(reservation_t.LCM_FINGERPRINT)).append("\n")
        .append("utime=").append(m.utime).append(" robot_id=").append(m.robot_id)
        .append(" priority=").append(m.priority).append(" plan_id=").append(m.plan_id)
        .append(" status=").append(m.status).append(" strategy=").append(m.strategy)
        .append(" num_visits=").append(m.num_visits).append("\n");
    for (station_visit_t v : m.visits) {
      t.append(" visit station=").append(v.station).append(" t_in_utime=").append(v.t_in_utime)
          .append(" t_out_utime=").append(v.t_out_utime).append(" after=");
      for (long robot : v.after_robots) t.append(robot).append(",");
      t.append("\n");
    }
    t.append("distance_m=").append(bits(m.distance_m)).append(" arrival_utime=").append(m.arrival_utime)
        .append(" valid_until_utime=").append(m.valid_until_utime).append("\n");
    return t.toString();
  }

  private static String dump(tdoa_cycle_t m) {
    StringBuilder t = new StringBuilder();
    t.append("tdoa_cycle_t ").append(hash(tdoa_cycle_t.LCM_FINGERPRINT)).append("\n")
        .append("utime=").append(m.utime).append(" robot_id=").append(m.robot_id)
        .append(" num_pairs=").append(m.num_pairs).append("\n");
    for (int k = 0; k < m.num_pairs; ++k) {
      t.append(" pair ").append(m.anchor_a[k]).append(",").append(m.anchor_b[k]).append(" ")
          .append(bits(m.range_diff_m[k])).append("\n");
    }
    t.append("num_covariance=").append(m.num_covariance).append("\n");
    for (double q : m.covariance_m2) t.append(" ").append(bits(q));
    t.append("\n");
    return t.toString();
  }

  private static void write(Path file, LCMEncodable msg) throws IOException {
    ByteArrayOutputStream bytes = new ByteArrayOutputStream();
    msg.encode(new DataOutputStream(bytes));
    Files.write(file, bytes.toByteArray());
  }

  public static void main(String[] args) throws IOException {
    if (args.length != 1) {
      System.err.println("usage: LcmInterop DIR");
      System.exit(2);
    }
    Path dir = Paths.get(args[0]);
    robot_state_t state = new robot_state_t(Files.readAllBytes(dir.resolve("cpp_robot_state_t.bin")));
    reservation_t reservation = new reservation_t(Files.readAllBytes(dir.resolve("cpp_reservation_t.bin")));
    tdoa_cycle_t cycle = new tdoa_cycle_t(Files.readAllBytes(dir.resolve("cpp_tdoa_cycle_t.bin")));
    System.out.print(dump(state) + dump(reservation) + dump(cycle));
    write(dir.resolve("java_robot_state_t.bin"), state);
    write(dir.resolve("java_reservation_t.bin"), reservation);
    write(dir.resolve("java_tdoa_cycle_t.bin"), cycle);
  }
}
