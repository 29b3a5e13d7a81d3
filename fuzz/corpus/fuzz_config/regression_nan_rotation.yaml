extrinsics:
  imu_lidar:
    rotation: [.nan, 0, 0, 1]
