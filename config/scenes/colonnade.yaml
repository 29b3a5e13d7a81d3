# A colonnade: two aisles of identical pillars, 5 m apart, that end before a plain wall.
# The robot drives up one aisle, turns in front of the wall and comes back down the other:
# during the turn the forward-looking Avia (70 deg wide) sees only the blank wall and the
# floor, so translation along the wall is lost for a few seconds inside a structured scene.
# The far end has buildings of different sizes, so that turn is well constrained.
name: colonnade
description: aisles of identical pillars, a turn facing one blank wall
seed: 121
bounds: [-80, -45, 20, 65]
ground:
  resolution: 0.5
  roughness: 0.01
  reflectivity: 0.2
walls:
  - {from: [9, -40], to: [9, 60], height: 6, thickness: 0.3, reflectivity: 0.45}
posts:
  - {from: [-50, -3.5], to: [0, -3.5], spacing: 5, radius: 0.3, height: 5, rail: false}
  - {from: [-50, 3.5], to: [0, 3.5], spacing: 5, radius: 0.3, height: 5, rail: false}
  - {from: [-50, 8.5], to: [0, 8.5], spacing: 5, radius: 0.3, height: 5, rail: false}
  - {from: [-50, 15.5], to: [0, 15.5], spacing: 5, radius: 0.3, height: 5, rail: false}
boxes:
  - {center: [-68, 6], size: [6, 16, 7], yaw: 0, reflectivity: 0.5}
  - {center: [-63, -8], size: [4, 4, 3], yaw: 20, reflectivity: 0.4}
  - {center: [-62, 20], size: [3, 5, 4], yaw: -15, reflectivity: 0.45}
trajectories:
  aisles:
    waypoints: [[-40, 0], [-20, 0], [-8, 0], [0, 0], [4.24, 1.76], [6, 6], [4.24, 10.24],
                [0, 12], [-8, 12], [-20, 12], [-40, 12], [-52, 12], [-56, 10.5], [-57.5, 6],
                [-56, 1.5], [-52, 0]]
    speed: 1.0
    speed_variation: 0.1
