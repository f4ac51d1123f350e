# paper_three_robots with r2 taken off the track at 10 s: the tables and
# pictures from before still show r2 (it had a decision), the final plan not.
name: remove_r2
robots:
  - {id: 1, name: r1, priority: 1, start: 579, target: 558}
  - {id: 2, name: r2, priority: 2, start: 551, target: 819}
  - {id: 3, name: r3, priority: 3, start: 650, target: 537}
events:
  - {type: remove, robot: 2, at: 10.0}
