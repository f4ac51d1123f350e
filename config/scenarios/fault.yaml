# A robot breaks down on a segment others need; the fleet is re-coordinated
# around it (ERRATA 10: priority 0, its track closed until the fault is cleared).
name: fault
description: >-
  Four robots set off along the middle aisle. At 42.5 s r3 breaks down on the
  segment 591-592, where the cross-aisle of column 15 meets the aisle; r1 and
  r2, behind it on the same aisle, cannot wait it out (the closure has no end)
  and replan over the top aisle; r4, which turns off before, keeps its plan.
  At 150 s the fault is cleared and r3 drives on.
robots:
  - {id: 1, name: r1, priority: 1, start: 579, target: 572}
  - {id: 2, name: r2, priority: 2, start: 339, target: 665}
  - {id: 3, name: r3, priority: 3, start: 633, target: 660}
  - {id: 4, name: r4, priority: 4, start: 819, target: 173}
events:
  - {type: fault, robot: 3, at: 42.5}
  - {type: clear, robot: 3, at: 150.0}
