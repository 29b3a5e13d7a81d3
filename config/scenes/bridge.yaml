# Two footbridges over a river: on the decks the only returns are the deck and its thin
# railings; the banks are far and the water returns nothing.
name: bridge
description: bridges with sparse returns over a river
seed: 41
bounds: [-70, -70, 70, 70]
ground:
  resolution: 0.5
  roughness: 0.02
  reflectivity: 0.2
  undulations:
    - {amplitude: 0.2, wavelength: 80, direction: 0}
  voids:
    - {center: [0, 0], size: [200, 36]}
bridges:
  - from: [-6, -21]
    to: [-6, 21]
    width: 3
    railing: {spacing: 2.0, radius: 0.04, height: 1.1}
  - from: [6, 21]
    to: [6, -21]
    width: 3
    railing: {spacing: 2.0, radius: 0.04, height: 1.1}
trees:
  - region: {center: [0, 40], size: [120, 30]}
    count: 25
    min_spacing: 6
    clearance: 3
    trunk_radius: [0.15, 0.35]
    height: [2.5, 5]
    crown_radius: [2, 3.5]
    density: 30
  - region: {center: [0, -40], size: [120, 30]}
    count: 25
    min_spacing: 6
    clearance: 3
    trunk_radius: [0.15, 0.35]
    height: [2.5, 5]
    crown_radius: [2, 3.5]
    density: 30
trajectories:
  crossing:
    waypoints: [[-6, -30], [-6, 0], [-6, 30], [0, 36], [6, 30], [6, 0], [6, -30], [0, -36]]
    speed: 1.0
