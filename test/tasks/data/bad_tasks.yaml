materials: [{name: a, unit_kg: 1}]
depots: [{station: 57, stocks: [a]}]
robots: [{robot: 1, payload_kg: 3}]
dwell: {load_s: 1, unload_s: 1, extra: 2}
