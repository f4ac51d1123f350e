# One unit of `engine` weighs more than any robot carries: unassigned (exit 3).
materials:
  - {name: engine, unit_kg: 50}
  - {name: bolts, unit_kg: 1}
depots:
  - {station: 339, stocks: [engine, bolts]}
robots:
  - {robot: 1, payload_kg: 40, home: 348}
dwell: {load_s: 5, unload_s: 5}
notifications:
  - {id: 1, workstation: 57, material: engine, quantity: 1, release_s: 0}
  - {id: 2, workstation: 57, material: bolts, quantity: 10, release_s: 0}
