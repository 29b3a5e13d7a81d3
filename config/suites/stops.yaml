# The stops suite: the study suite's tunnel with a 10 s stop, on the three noise seeds of the
# seeds suite (101, 102, 103, picked before any mode was run on them), beside the same drive
# without the stop (the seeds suite's tunnel_nostop_s101-103). It asks one question: does a
# stop, the one measurement along a tunnel's axis a robot gets, lower the error after it, and
# is a difference on one seed the method or chance? Scene, path and duration are
# tunnel_stop's; only the noise differs.
name: stops
description: the tunnel with and without a 10 s stop, three noise seeds each
sequences:
- name: tunnel_stop_s101
  difficulty: 6
  scene: tunnel_pause
  trajectory: through_stop
  sensor: avia
  duration: 144
  seed: 101
  why: 'tunnel_stop with sensor-noise and vibration seed 101 in place of 15: at rest in the bore
    the LiDAR sees nothing change along the axis, so only the IMU can tell the stop.'
  stretches:
  - {from: 21.71, to: 144.0, kind: tunnel}
  - {from: 67.52, to: 77.52, kind: stop}
- name: tunnel_nostop_s101
  difficulty: 6
  scene: tunnel_pause
  trajectory: through
  sensor: avia
  duration: 130
  seed: 101
  why: 'the same drive without the stop, seed 101: the reference for tunnel_stop_s101.'
  stretches:
  - {from: 21.71, to: 130.0, kind: tunnel}
- name: tunnel_stop_s102
  difficulty: 6
  scene: tunnel_pause
  trajectory: through_stop
  sensor: avia
  duration: 144
  seed: 102
  why: 'tunnel_stop with sensor-noise and vibration seed 102 in place of 15: at rest in the bore
    the LiDAR sees nothing change along the axis, so only the IMU can tell the stop.'
  stretches:
  - {from: 21.71, to: 144.0, kind: tunnel}
  - {from: 67.52, to: 77.52, kind: stop}
- name: tunnel_nostop_s102
  difficulty: 6
  scene: tunnel_pause
  trajectory: through
  sensor: avia
  duration: 130
  seed: 102
  why: 'the same drive without the stop, seed 102: the reference for tunnel_stop_s102.'
  stretches:
  - {from: 21.71, to: 130.0, kind: tunnel}
- name: tunnel_stop_s103
  difficulty: 6
  scene: tunnel_pause
  trajectory: through_stop
  sensor: avia
  duration: 144
  seed: 103
  why: 'tunnel_stop with sensor-noise and vibration seed 103 in place of 15: at rest in the bore
    the LiDAR sees nothing change along the axis, so only the IMU can tell the stop.'
  stretches:
  - {from: 21.71, to: 144.0, kind: tunnel}
  - {from: 67.52, to: 77.52, kind: stop}
- name: tunnel_nostop_s103
  difficulty: 6
  scene: tunnel_pause
  trajectory: through
  sensor: avia
  duration: 130
  seed: 103
  why: 'the same drive without the stop, seed 103: the reference for tunnel_stop_s103.'
  stretches:
  - {from: 21.71, to: 130.0, kind: tunnel}
