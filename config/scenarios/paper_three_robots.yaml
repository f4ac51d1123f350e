# Three robots with priorities P1-P3 whose classic routes conflict
# (the paper's Table 5 and Figure 9, on our workshop map).
name: paper_three_robots
description: >-
  r1 (P1) leaves the material station M2 eastwards along the middle aisle for
  W17; r2 (P2) comes from W16 and r3 (P3) from W25 westwards along the same
  aisle, for M3 and W14. Their classic routes meet r1 head-on: r1 keeps its
  route and times, r2 and r3 each take the earlier of delay waiting and
  replanning.
robots:
  - {id: 1, name: r1, priority: 1, start: 579, target: 558}
  - {id: 2, name: r2, priority: 2, start: 551, target: 819}
  - {id: 3, name: r3, priority: 3, start: 650, target: 537}
