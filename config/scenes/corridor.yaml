# A long open-roofed corridor between two plain walls, 100 m: the walls and the floor are
# parallel to the axis, so along it the LiDAR has only thin posts every 5 m by the walls
# and three side openings onto a few trees and sheds; partial, not total, degeneracy.
name: corridor
description: long walled corridor with sparse posts and a few side openings
seed: 101
bounds: [-30, -40, 130, 40]
ground:
  resolution: 0.5
  roughness: 0.01
  reflectivity: 0.2
walls:
  - {from: [0, 3.2], to: [28, 3.2], height: 3, thickness: 0.3, reflectivity: 0.45}
  - {from: [32, 3.2], to: [70, 3.2], height: 3, thickness: 0.3, reflectivity: 0.45}
  - {from: [74, 3.2], to: [100, 3.2], height: 3, thickness: 0.3, reflectivity: 0.45}
  - {from: [0, -3.2], to: [50, -3.2], height: 3, thickness: 0.3, reflectivity: 0.45}
  - {from: [54, -3.2], to: [100, -3.2], height: 3, thickness: 0.3, reflectivity: 0.45}
posts:
  - {from: [2.5, 2.7], to: [97.5, 2.7], spacing: 5, radius: 0.06, height: 2.4, rail: false}
  - {from: [2.5, -2.7], to: [97.5, -2.7], spacing: 5, radius: 0.06, height: 2.4, rail: false}
boxes:
  - {center: [-16, 9], size: [8, 5, 4], yaw: 6, reflectivity: 0.45}
  - {center: [-14, -10], size: [4, 6, 3], yaw: -10, reflectivity: 0.4}
  - {center: [30, 14], size: [6, 4, 3], yaw: 15, reflectivity: 0.4}
  - {center: [58, -15], size: [5, 5, 3], yaw: -20, reflectivity: 0.4}
trees:
  - region: {center: [-15, 0], size: [20, 40]}
    count: 6
    min_spacing: 5
    clearance: 2
    trunk_radius: [0.12, 0.3]
    height: [2.5, 4.5]
    crown_radius: [1.8, 3]
    density: 30
  - region: {center: [50, 22], size: [80, 20]}
    count: 8
    min_spacing: 6
    clearance: 2
    trunk_radius: [0.15, 0.35]
    height: [3, 5]
    crown_radius: [2, 3]
    density: 30
  - region: {center: [50, -22], size: [80, 20]}
    count: 8
    min_spacing: 6
    clearance: 2
    trunk_radius: [0.15, 0.35]
    height: [3, 5]
    crown_radius: [2, 3]
    density: 30
trajectories:
  lanes:
    waypoints: [[-10, -1.2], [0, -1.2], [50, -1.2], [100, -1.2], [104, -1.4], [107, -1.8],
                [109.5, -1.2], [110.5, 0], [109.5, 1.2], [107, 1.8], [104, 1.4], [100, 1.2],
                [50, 1.2], [0, 1.2], [-5, 1.6], [-8.5, 1.4], [-10.8, 0.2]]
    speed: 1.0
    speed_variation: 0.2
