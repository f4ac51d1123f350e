# Two robots meet head-on in the bottom corridor (the paper's Table 6/7, Fig. 10).
name: head_on_corridor
description: >-
  r5 (P1) drives west along the bottom aisle from W36 to W33; r6 (P2) leaves
  W34 in the middle of the 75 m corridor 3 s later, eastwards for W35. Their classic
  routes meet head-on in the corridor: r6 compares delay waiting (stay on its
  spur until r5 has passed) with replanning (a time-windowed route that pulls
  into the passing siding at 1083 and lets r5 by).
robots:
  - {id: 5, name: r5, priority: 1, start: 1145, target: 1115}
  - {id: 6, name: r6, priority: 2, start: 1127, target: 1139, release: 3.0}
