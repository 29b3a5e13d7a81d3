# Garden paths: a paved loop between park trees, benches, lamp posts and three buildings,
# the easy end of the suite (BotanicGarden's structured areas near the entrance).
name: garden
description: garden paths with trunks, benches, lamp posts and buildings
seed: 11
bounds: [-70, -70, 70, 70]
ground:
  resolution: 0.5
  roughness: 0.02
  reflectivity: 0.2
  slope: [0.01, 0.004]
  undulations:
    - {amplitude: 0.4, wavelength: 60, direction: 30}
    - {amplitude: 0.1, wavelength: 17, direction: 110, phase: 40}
boxes:
  - {center: [10, 42], size: [26, 12, 9], yaw: 5, reflectivity: 0.5}
  - {center: [-35, 10], size: [10, 22, 6], yaw: -10, reflectivity: 0.45}
  - {center: [55, -5], size: [12, 12, 12], yaw: 20, reflectivity: 0.5}
  - {center: [8, -4.0], size: [1.8, 0.5, 0.45], yaw: 4, reflectivity: 0.35}
  - {center: [30, -0.5], size: [1.8, 0.5, 0.45], yaw: 20, reflectivity: 0.35}
  - {center: [41, 12], size: [0.5, 1.8, 0.45], yaw: 0, reflectivity: 0.35}
  - {center: [15, 29], size: [1.8, 0.5, 0.45], yaw: -5, reflectivity: 0.35}
  - {center: [-10, 12], size: [0.5, 1.8, 0.45], yaw: 30, reflectivity: 0.35}
  - {center: [22, 12], size: [4, 3, 2.8], yaw: 15, reflectivity: 0.4}
walls:
  - {from: [-20, -20], to: [25, -22], height: 1.2, thickness: 0.3, reflectivity: 0.45}
posts:
  - {from: [0, 3.5], to: [18, 2.0], spacing: 6, radius: 0.07, height: 4, rail: false}
  - {from: [38, 8], to: [30, 24], spacing: 6, radius: 0.07, height: 4, rail: false}
trees:
  - region: {center: [10, 10], size: [120, 110]}
    count: 70
    min_spacing: 5
    clearance: 2.0
    trunk_radius: [0.12, 0.35]
    height: [2.5, 5]
    crown_radius: [1.8, 3.5]
    density: 30
bushes:
  - region: {center: [10, 10], size: [80, 60]}
    count: 25
    min_spacing: 3
    clearance: 1.0
    crown_radius: [0.5, 1.1]
    density: 50
trajectories:
  loop:
    waypoints: [[0, 0], [20, -2], [35, 3], [38, 18], [25, 26], [5, 24], [-6, 12]]
    speed: 1.0
  handheld:
    waypoints: [[0, 0], [20, -2], [35, 3], [38, 18], [25, 26], [5, 24], [-6, 12]]
    speed: 1.1
    style: handheld
    mount_height: 1.3
