# A structured garden corner: two building walls, benches, a lamp post row and a few trees
# around a short paved loop. Small, so a 20 s sequence generates in seconds.
name: demo
description: structured garden corner (building corner, benches, posts, a few trees)
seed: 3
bounds: [-30, -30, 30, 30]
ground:
  resolution: 0.5
  roughness: 0.015
  reflectivity: 0.2
  slope: [0.005, -0.003]
  undulations:
    - {amplitude: 0.15, wavelength: 35, direction: 20}
walls:
  - {from: [-12, 10], to: [14, 10], height: 7, thickness: 0.4, reflectivity: 0.5}
  - {from: [-12, 10], to: [-12, -14], height: 7, thickness: 0.4, reflectivity: 0.5}
boxes:
  - {center: [2, 7.5], size: [1.8, 0.5, 0.45], yaw: 0, reflectivity: 0.35}
  - {center: [-9, -2], size: [1.8, 0.5, 0.45], yaw: 90, reflectivity: 0.35}
  - {center: [9, -9], size: [3, 2, 2.5], yaw: 25, reflectivity: 0.4}
posts:
  - {from: [-6, -12], to: [12, -12], spacing: 3, radius: 0.06, height: 1.0, rail: true}
cylinders:
  - {base: [11, 4], radius: 0.08, length: 4.5}
  - {base: [-8, 6], radius: 0.08, length: 4.5}
trees:
  - region: {center: [14, -2], size: [10, 16]}
    count: 5
    min_spacing: 3.5
    trunk_radius: [0.12, 0.25]
    height: [2.0, 3.5]
    crown_radius: [1.5, 2.5]
    density: 40
bushes:
  - region: {center: [-4, 2], size: [10, 8]}
    count: 4
    min_spacing: 2
    crown_radius: [0.5, 0.9]
    density: 60
trajectories:
  loop:
    waypoints: [[-5, -5], [3, -6], [7, -2], [5, 4], [-2, 5], [-7, 1]]
    speed: 0.8
    static_duration: 3
    accel_duration: 3
