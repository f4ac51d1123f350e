# rail_planner tasks file for config/workshop_demo.yaml: what the depots stock,
# the robots as the dispatcher sees them, dwell times, and a morning's shortage
# notifications. Format (strict: unknown keys, missing keys, wrong types,
# duplicate ids and dangling references are errors, reported all at once with
# the key path and the line; see docs/dispatcher.md):
#
#   materials:                  required, at least one
#     - {name: <string>, unit_kg: <kg > 0>}
#   depots:                     required: material stations and what they stock
#     - {station: <material station id>, stocks: [<material>, ...]}
#   robots:                     required: the workshop robots that deliver
#     - {robot: <workshop robot id>, payload_kg: <kg > 0, optional>,
#        home: <station id, optional>}
#                               payload_kg defaults to the workshop's (an error
#                               when neither gives one); home (where the robot
#                               parks after its last delivery) to its workshop
#                               home; homes distinct. Robots not listed stay put.
#   dwell: {load_s: <s >= 0>, unload_s: <s >= 0>}   required
#   notifications:              optional list: the shortages to serve
#     - {id: <int, unique>, workstation: <workstation id>, material: <material>,
#        quantity: <units >= 1>, release_s: <s >= 0>, due_s: <s >= release_s, optional>}
#
# A notification heavier than the largest payload is split into deliveries
# that fit (here: 4 x 12 kg of chemicals is 48 kg, two trips).
materials:
  - {name: wafer_lot, unit_kg: 6.0}
  - {name: reticle, unit_kg: 2.5}
  - {name: chemicals, unit_kg: 12.0}
depots:
  - {station: 339, stocks: [wafer_lot, reticle]}      # M1
  - {station: 579, stocks: [wafer_lot, chemicals]}    # M2
  - {station: 819, stocks: [reticle, chemicals]}      # M3
# Homes: a robot parks at its home for good after its last delivery, holding
# that station. Parked on a depot it would keep the others from loading there;
# parked on the depot line it would wall M3 in (its only ways in pass 675 and
# 915). So every robot goes home to the middle of a cross-aisle (five in the
# upper half, one in the lower), where a parked robot blocks no one's only way.
robots:
  - {robot: 1, payload_kg: 40, home: 348}
  - {robot: 2, payload_kg: 40, home: 355}
  - {robot: 3, payload_kg: 40, home: 362}
  - {robot: 4, payload_kg: 25, home: 369}
  - {robot: 5, payload_kg: 25, home: 376}
  - {robot: 6, payload_kg: 25, home: 832}
dwell: {load_s: 20.0, unload_s: 15.0}
notifications:
  - {id: 1, workstation: 57, material: wafer_lot, quantity: 4, release_s: 0}
  - {id: 2, workstation: 1065, material: chemicals, quantity: 2, release_s: 0, due_s: 300}
  - {id: 3, workstation: 599, material: reticle, quantity: 6, release_s: 10}
  - {id: 4, workstation: 180, material: wafer_lot, quantity: 5, release_s: 20, due_s: 400}
  - {id: 5, workstation: 863, material: chemicals, quantity: 4, release_s: 30}
  - {id: 6, workstation: 1127, material: reticle, quantity: 2, release_s: 45}
  - {id: 7, workstation: 613, material: wafer_lot, quantity: 3, release_s: 60, due_s: 350}
  - {id: 8, workstation: 91, material: reticle, quantity: 8, release_s: 90}
  - {id: 9, workstation: 1018, material: chemicals, quantity: 1, release_s: 120}
  - {id: 10, workstation: 383, material: wafer_lot, quantity: 6, release_s: 150}
  - {id: 11, workstation: 660, material: reticle, quantity: 4, release_s: 180, due_s: 500}
  - {id: 12, workstation: 1145, material: wafer_lot, quantity: 2, release_s: 200}
  - {id: 13, workstation: 166, material: chemicals, quantity: 3, release_s: 240}
  - {id: 14, workstation: 1050, material: reticle, quantity: 3, release_s: 300}
