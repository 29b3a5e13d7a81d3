# A yard, then a long uniform tunnel (200 m) entered from it, a yard beyond its far end. The
# far portal lies beyond the LiDAR's 150 m range until the platform is 50 m in, and the
# sequences end before it gets near: along the axis the bore gives nothing (an 80 m tunnel
# let the LiDAR see the far yard through the exit the whole way, and was not degenerate).
# Two trajectories on the same path: `through` at the speed profile, `through_stop` with a
# 10 s stop in the tunnel, where the LiDAR sees a bore that does not change and the IMU
# only its noise, biases and gravity.
name: tunnel_pause
description: yard, long uniform tunnel driven through, yard; with and without a stop
seed: 91
bounds: [-40, -30, 250, 30]
ground:
  resolution: 0.5
  roughness: 0.01
  reflectivity: 0.2
boxes:
  - {center: [-18, 10], size: [12, 6, 6], yaw: 8, reflectivity: 0.5}
  - {center: [-24, -9], size: [6, 8, 4], yaw: -12, reflectivity: 0.45}
  - {center: [-8, -7], size: [3, 2, 2.5], yaw: 20, reflectivity: 0.4}
  - {center: [238, 14], size: [10, 6, 6], yaw: -6, reflectivity: 0.5}
  - {center: [230, -10], size: [5, 5, 3], yaw: 15, reflectivity: 0.4}
tunnels:
  - {from: [0, 0], to: [200, 0], width: 6, height: 4.5, thickness: 0.5, reflectivity: 0.3}
trees:
  - region: {center: [-20, 0], size: [30, 40]}
    count: 10
    min_spacing: 5
    clearance: 2
    trunk_radius: [0.12, 0.3]
    height: [2.5, 4.5]
    crown_radius: [1.8, 3]
    density: 30
  - region: {center: [228, 0], size: [30, 40]}
    count: 10
    min_spacing: 5
    clearance: 2
    trunk_radius: [0.12, 0.3]
    height: [2.5, 4.5]
    crown_radius: [1.8, 3]
    density: 30
trajectories:
  through:
    waypoints: [[-15, 0], [0, 0], [100, 0], [200, 0], [216, 0], [226, 4], [220, 16], [200, 18],
                [100, 18], [0, 18], [-24, 18], [-32, 8]]
    speed: 1.0
    speed_variation: 0.2
  through_stop:
    waypoints: [[-15, 0], [0, 0], [100, 0], [200, 0], [216, 0], [226, 4], [220, 16], [200, 18],
                [100, 18], [0, 18], [-24, 18], [-32, 8]]
    speed: 1.0
    speed_variation: 0.2
    stops:
      - {at: 55, duration: 10}
