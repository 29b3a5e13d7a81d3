# A mixed loop: from a structured garden quad (buildings, benches, trees) through a short
# uniform tunnel into an open meadow, back along a riverside, into the structure again.
name: mixed
description: mixed loop from structure into degeneracy and back
seed: 71
bounds: [-70, -60, 110, 60]
ground:
  resolution: 0.5
  roughness: 0.02
  reflectivity: 0.2
  slope: [0.003, 0.0]
  undulations:
    - {amplitude: 0.25, wavelength: 60, direction: 15}
  voids:
    - {center: [30, -42], size: [160, 20]}
boxes:
  - {center: [-30, 20], size: [20, 10, 8], yaw: 0, reflectivity: 0.5}
  - {center: [-45, -8], size: [10, 20, 6], yaw: 0, reflectivity: 0.45}
  - {center: [-20, 3], size: [1.8, 0.5, 0.45], yaw: 0, reflectivity: 0.35}
  - {center: [-42, -26], size: [3, 3, 2.5], yaw: 10, reflectivity: 0.4}
tunnels:
  - {from: [0, 0], to: [40, 0], width: 6, height: 4.5, thickness: 0.5, reflectivity: 0.3}
posts:
  - {from: [-30, -31], to: [80, -31], spacing: 2.5, radius: 0.04, height: 1.0, rail: true}
trees:
  - region: {center: [-30, 0], size: [40, 50]}
    count: 18
    min_spacing: 5
    clearance: 2
    trunk_radius: [0.12, 0.3]
    height: [2.5, 4.5]
    crown_radius: [1.8, 3]
    density: 30
  - region: {center: [75, 0], size: [60, 100]}
    count: 4
    min_spacing: 25
    clearance: 20
    trunk_radius: [0.2, 0.4]
    height: [3, 5]
    crown_radius: [2.5, 3.5]
    density: 30
trajectories:
  loop:
    waypoints: [[-25, -1.5], [-5, -1.5], [20, -1.5], [45, -1.5], [62, 0], [70, -14], [55, -27],
                [20, -28], [-15, -27], [-32, -14]]
    speed: 1.2
