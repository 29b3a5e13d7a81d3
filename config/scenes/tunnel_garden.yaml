# A garden block, then a short uniform tunnel (40 m), a turn in a small yard beyond it and
# the way back outside the tunnel into the garden: the map is built among buildings and
# trunks, the tunnel leaves translation along its axis to the IMU, and the garden seen
# again on return shows what the stretch did to the map.
name: tunnel_garden
description: garden block, short uniform tunnel, return outside it to the garden
seed: 81
bounds: [-60, -40, 80, 40]
ground:
  resolution: 0.5
  roughness: 0.02
  reflectivity: 0.2
  slope: [0.002, 0.003]
  undulations:
    - {amplitude: 0.2, wavelength: 50, direction: 20}
boxes:
  - {center: [-28, 14], size: [16, 8, 7], yaw: 5, reflectivity: 0.5}
  - {center: [-44, -4], size: [8, 14, 6], yaw: -8, reflectivity: 0.45}
  - {center: [-26, -26], size: [12, 6, 5], yaw: 12, reflectivity: 0.45}
  - {center: [-14, 4.5], size: [1.8, 0.5, 0.45], yaw: 3, reflectivity: 0.35}
  - {center: [-20, -9], size: [0.5, 1.8, 0.45], yaw: 0, reflectivity: 0.35}
  - {center: [64, 12], size: [10, 8, 6], yaw: -10, reflectivity: 0.5}
  - {center: [70, -12], size: [4, 3, 2.5], yaw: 25, reflectivity: 0.4}
tunnels:
  - {from: [0, 0], to: [40, 0], width: 6, height: 4.5, thickness: 0.5, reflectivity: 0.3}
posts:
  - {from: [-30, 3], to: [-6, 3], spacing: 6, radius: 0.07, height: 4, rail: false}
trees:
  - region: {center: [-28, -4], size: [40, 44]}
    count: 26
    min_spacing: 5
    clearance: 2
    trunk_radius: [0.12, 0.32]
    height: [2.5, 4.5]
    crown_radius: [1.8, 3]
    density: 30
  - region: {center: [20, -22], size: [44, 10]}
    count: 8
    min_spacing: 5
    clearance: 2.5
    trunk_radius: [0.15, 0.35]
    height: [3, 5]
    crown_radius: [2, 3]
    density: 30
  - region: {center: [62, -2], size: [16, 34]}
    count: 6
    min_spacing: 5
    clearance: 2.5
    trunk_radius: [0.15, 0.35]
    height: [3, 5]
    crown_radius: [2, 3]
    density: 30
trajectories:
  loop:
    waypoints: [[-22, 0], [-10, 0], [0, 0], [20, 0], [40, 0], [48, 0], [54, -3], [55, -9],
                [50, -13], [40, -14], [20, -14], [0, -14], [-14, -13], [-28, -12], [-37, -6],
                [-34, 0]]
    speed: 1.2
    speed_variation: 0.15
