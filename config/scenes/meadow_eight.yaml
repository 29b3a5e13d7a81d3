# An open meadow crossed on a figure eight: flat, mown ground and a few trees at least 30 m
# from the path. The ground constrains height, roll and pitch; horizontal translation and
# yaw rest on the far trunks, and the crossing is passed twice, so the second pass meets
# the map the first one left.
name: meadow_eight
description: open meadow crossed and re-crossed on a figure eight, far scattered trees
seed: 111
bounds: [-100, -100, 100, 100]
ground:
  resolution: 0.5
  roughness: 0.01
  reflectivity: 0.22
  slope: [0.001, 0.002]
  undulations:
    - {amplitude: 0.05, wavelength: 80, direction: 120}
trees:
  - region: {center: [0, 0], size: [180, 180]}
    count: 9
    min_spacing: 30
    clearance: 30
    trunk_radius: [0.2, 0.4]
    height: [2.5, 5]
    crown_radius: [2.5, 4]
    density: 30
trajectories:
  eight:
    waypoints: [[-14, -9], [-6, -6], [0, 0], [6, 6], [14, 9], [22, 6], [25, 0], [22, -6],
                [14, -9], [6, -6], [0, 0], [-6, 6], [-14, 9], [-22, 6], [-25, 0], [-22, -6]]
    speed: 1.0
    speed_variation: 0.2
