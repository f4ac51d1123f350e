# What a robot reports about itself: a heartbeat with its position (OK), that
# it broke down (FAULT), that it is repaired (CLEARED), or that it fell behind
# its reserved windows (LATE). Published on `robots/status`.

int64 robot_id

uint8 OK=0
uint8 FAULT=1
uint8 CLEARED=2
uint8 LATE=3
uint8 status

# Where the robot is. LOCATION_UNKNOWN: it does not say (the planner then uses
# where its plan has it); AT_STATION: its body is in the zone of `station`;
# ON_SEGMENT: it is on the segment between segment_from and segment_to,
# driving from segment_from towards segment_to, offset_m metres from
# segment_from's station (0 <= offset_m <= the segment's length).
uint8 LOCATION_UNKNOWN=0
uint8 AT_STATION=1
uint8 ON_SEGMENT=2
uint8 location
int64 station
int64 segment_from
int64 segment_to
float64 offset_m

float64 speed_mps     # along its direction of travel, m/s, >= 0
float64 delay_s       # LATE: how much later than planned it leaves its station, s (> 0); 0: not stated

time stamp            # when this was true
