# A yard, then a 180 m round bore of 7 m diameter driven through at 1.2 m/s, and back
# outside it: the scene the map-update policies were checked on after they had been compared
# on the suites (docs/results.md). No suite uses it.
name: culvert_yard
description: yard, then a 180 m round bore of 7 m diameter, then a yard
seed: 93
bounds: [-40, -30, 250, 30]
ground:
  resolution: 0.5
  roughness: 0.01
  reflectivity: 0.2
boxes:
  - {center: [-18, 10], size: [12, 6, 6], yaw: 8, reflectivity: 0.5}
  - {center: [-24, -9], size: [6, 8, 4], yaw: -12, reflectivity: 0.45}
  - {center: [-8, -7], size: [3, 2, 2.5], yaw: 20, reflectivity: 0.4}
  - {center: [238, 14], size: [10, 6, 6], yaw: -6, reflectivity: 0.5}
  - {center: [230, -10], size: [5, 5, 3], yaw: 15, reflectivity: 0.4}
tunnels:
  - {from: [0, 0], to: [180, 0], width: 7, height: 5.0, thickness: 0.5, round: true, reflectivity: 0.35}
trees:
  - region: {center: [-20, 0], size: [30, 40]}
    count: 10
    min_spacing: 5
    clearance: 2
    trunk_radius: [0.12, 0.3]
    height: [2.5, 4.5]
    crown_radius: [1.8, 3]
    density: 30
  - region: {center: [228, 0], size: [30, 40]}
    count: 10
    min_spacing: 5
    clearance: 2
    trunk_radius: [0.12, 0.3]
    height: [2.5, 4.5]
    crown_radius: [1.8, 3]
    density: 30
trajectories:
  through:
    waypoints: [[-15, 2], [0, 1], [90, 1], [180, 1], [196, 0], [206, 4], [200, 16], [180, 18],
                [90, 18], [0, 18], [-24, 16], [-30, 8]]
    speed: 1.2
    speed_variation: 0.25
