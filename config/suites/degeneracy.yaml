# A study suite beside the frozen default one: sequences built so that degeneracy handling
# matters and can be seen. Scenes, paths, seeds and noise were chosen before any estimator
# mode was run on them and are not tuned to favour one; the sensor noise is the simulator's
# own model for the Avia and its BMI088.
#
# Each entry has the keys of default.yaml and `stretches`: the time windows, in s of bag
# time since the start, of its degenerate stretches and stops, so that errors can be
# reported before, during and after them. Kinds:
#   tunnel      the IMU (body) is inside a uniform tunnel, between its portals
#   sparse      inside the walled corridor, between its ends
#   blank_wall  no pillar in the Avia's 70.4 deg horizontal field of view: wall and floor only
#   open        the open meadow: flat ground and trees 30 m away or more, the whole drive
#   stop        the platform at rest (not counting its ramps; meta.yaml lists those)
# They were computed from each sequence's ground_truth.tum and the scene's geometry.
name: degeneracy
description: study sequences with degenerate stretches of known times, short and long
sequences:
  - name: blank_wall_turn
    difficulty: 2
    scene: colonnade
    trajectory: aisles
    sensor: avia
    duration: 90
    seed: 14
    why: Two aisles of identical pillars 5 m apart, then a U-turn facing one blank wall; for about 15 s the view holds only the wall and the floor, so translation along the wall is unconstrained inside an otherwise structured scene.
    stretches:
      - {from: 42.37, to: 56.24, kind: blank_wall}
  - name: tunnel_return
    difficulty: 3
    scene: tunnel_garden
    trajectory: loop
    sensor: avia
    duration: 150
    seed: 11
    why: The map is built among buildings and trunks, then a short (40 m, about 35 s) uniform tunnel, whose walls, ceiling and floor say nothing along its axis (only the exit ahead does, at most 40 m away), and the path returns to the garden, where a map corrupted in the tunnel would show.
    stretches:
      - {from: 24.98, to: 60.44, kind: tunnel}
  - name: sparse_corridor
    difficulty: 4
    scene: corridor
    trajectory: lanes
    sensor: avia
    duration: 135
    seed: 12
    why: Partial degeneracy; in a 100 m corridor between plain walls only thin posts every 5 m and three side openings constrain translation along the axis.
    stretches:
      - {from: 15.78, to: 127.63, kind: sparse}
  - name: meadow_recross
    difficulty: 5
    scene: meadow_eight
    trajectory: eight
    sensor: avia
    duration: 130
    seed: 13
    why: Flat ground and a few trees 30 m away or more constrain horizontal translation and yaw weakly throughout, and the figure eight crosses its own track twice, so the second pass is matched to the map the first pass left.
    stretches:
      - {from: 3.0, to: 130.0, kind: open}
  - name: tunnel_nostop
    difficulty: 6
    scene: tunnel_pause
    trajectory: through
    sensor: avia
    duration: 130
    seed: 15
    why: A long (200 m) uniform tunnel entered from a structured yard and driven 105 m in; its far portal stays beyond the LiDAR's range, so along the axis the bore gives nothing for about 108 s. The reference for tunnel_stop.
    stretches:
      - {from: 21.71, to: 130.0, kind: tunnel}
  - name: tunnel_stop
    difficulty: 6
    scene: tunnel_pause
    trajectory: through_stop
    sensor: avia
    duration: 144
    seed: 15
    why: The tunnel_nostop drive with a 10 s stop in the tunnel (the long stretch, about 120 s); at rest the LiDAR sees an unchanging bore and the IMU only noise, biases and gravity, so an estimator must hold still without a geometric reference. It lasts 14 s longer (the stop and one ramp) to cover the same path.
    stretches:
      - {from: 21.71, to: 144.0, kind: tunnel}
      - {from: 67.52, to: 77.52, kind: stop}
