# A narrow trail in dense woods: tall trees and bushes close on both sides; most returns
# come from foliage, which is noisy and non-planar, and from thin trunks.
name: trail
description: narrow trail in dense vegetation
seed: 31
bounds: [-55, -55, 55, 55]
ground:
  resolution: 0.5
  roughness: 0.04
  reflectivity: 0.18
  slope: [0.015, 0.0]
  undulations:
    - {amplitude: 0.6, wavelength: 45, direction: 60}
    - {amplitude: 0.15, wavelength: 12, direction: 140, phase: 70}
trees:
  - region: {center: [0, 0], size: [100, 100]}
    count: 260
    min_spacing: 3
    clearance: 1.2
    trunk_radius: [0.08, 0.3]
    height: [1.8, 4.5]
    crown_radius: [1.5, 3.0]
    density: 35
bushes:
  - region: {center: [0, 0], size: [70, 70]}
    count: 350
    min_spacing: 1.5
    clearance: 0.6
    crown_radius: [0.4, 1.0]
    density: 60
trajectories:
  trail:
    waypoints: [[-20, -15], [-5, -20], [10, -14], [22, -2], [18, 14], [4, 20], [-12, 16],
                [-22, 3]]
    speed: 0.8
    vibration_height: 0.004
    vibration_angle: 0.3
