# A long, uniform box tunnel: walls, ceiling and floor are planes parallel to the axis, so
# from geometry alone translation along the axis is unobservable; the robot drives down
# one lane, turns inside and drives back.
name: tunnel
description: long uniform tunnel, translation along the axis unobservable
seed: 61
bounds: [-110, -30, 110, 30]
ground:
  resolution: 0.5
  roughness: 0.01
  reflectivity: 0.2
tunnels:
  - {from: [-100, 0], to: [100, 0], width: 6, height: 4.5, thickness: 0.5, reflectivity: 0.3}
trajectories:
  lanes:
    waypoints: [[-60, -1.5], [0, -1.5], [60, -1.5], [62, 0], [60, 1.5], [0, 1.5], [-60, 1.5],
                [-62, 0]]
    speed: 1.0
    speed_variation: 0.2
