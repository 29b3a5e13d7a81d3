# An open meadow: flat, mown ground and a few trees far away. The ground constrains height,
# roll and pitch; horizontal translation and yaw rest on distant, sparse trunks.
name: meadow
description: open meadow, flat ground and far scattered trees
seed: 51
bounds: [-100, -100, 100, 100]
ground:
  resolution: 0.5
  roughness: 0.01
  reflectivity: 0.22
  slope: [0.002, 0.001]
  undulations:
    - {amplitude: 0.05, wavelength: 90, direction: 45}
trees:
  - region: {center: [0, 0], size: [190, 190]}
    count: 14
    min_spacing: 25
    clearance: 35
    trunk_radius: [0.2, 0.4]
    height: [2.5, 5]
    crown_radius: [2.5, 4]
    density: 30
trajectories:
  field:
    waypoints: [[-18, -10], [10, -12], [22, 0], [12, 12], [-12, 12], [-24, 2]]
    speed: 1.0
