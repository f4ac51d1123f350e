# A ring of four stations, one-way clockwise except 4-1 (two-way).
name: one_way_ring
kinematics: {v_s: 1.0, v_g: 0.5, L_n: 0.5, L_a: 0.4, max_robots_per_segment: 4, turn_angle_deg: 30}
track:
  stations:
    - {id: 1, kind: material_station, x: 0, y: 0}
    - {id: 2, kind: junction, x: 10, y: 0}
    - {id: 3, kind: workstation, x: 10, y: 10}
    - {id: 4, kind: junction, x: 0, y: 10}
  segments:
    - {from: 2, to: 1, direction: forward}
    - {from: 3, to: 2, direction: forward}
    - {from: 4, to: 3, direction: forward}
    - {from: 4, to: 1}
