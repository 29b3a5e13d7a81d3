# Riverside: a path along the bank with open water on one side (the water returns nothing),
# a thin row of trees and a railing on the other; half the field of view is empty.
name: riverside
description: riverside path, open water on one side
seed: 21
bounds: [-80, -50, 80, 60]
ground:
  resolution: 0.5
  roughness: 0.02
  reflectivity: 0.2
  slope: [0.002, -0.004]
  undulations:
    - {amplitude: 0.2, wavelength: 70, direction: 5}
  voids:
    - {center: [0, 33], size: [170, 52]}
posts:
  - {from: [-60, 6.2], to: [60, 6.2], spacing: 2.5, radius: 0.04, height: 1.0, rail: true}
trees:
  - region: {center: [0, -12], size: [140, 10]}
    count: 30
    min_spacing: 5
    clearance: 3
    trunk_radius: [0.15, 0.35]
    height: [2.5, 5]
    crown_radius: [2, 3.5]
    density: 30
bushes:
  - region: {center: [0, -7], size: [140, 3]}
    count: 20
    min_spacing: 4
    clearance: 1
    crown_radius: [0.5, 1.0]
    density: 50
trajectories:
  bank:
    waypoints: [[-50, 3], [0, 3.5], [50, 3], [54, 0], [50, -3], [0, -2.5], [-50, -3], [-54, 0]]
    speed: 1.0
