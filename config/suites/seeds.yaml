# The seeds suite: seven sequences of the default and study suites, each with three other
# sensor-noise and vibration seeds (101, 102, 103, picked before any mode was run on them).
# Scene, path, duration and sensor are those of the original; only the noise differs. It asks
# one question: is a difference between modes on one seed the method, or that seed's chance?
# On the degenerate sequences single-seed results have flipped on small changes
# (docs/results.md), so every claim about the degeneracy handling is checked here too.
# garden_paths is the control: a structured scene, where the modes should agree on every seed.
name: seeds
description: seven suite sequences, each with three other noise seeds
sequences:
- name: garden_paths_s101
  difficulty: 1
  scene: garden
  trajectory: loop
  sensor: avia
  duration: 120
  seed: 101
  why: 'garden_paths with sensor-noise and vibration seed 101 in place of 1: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: garden_paths_s102
  difficulty: 1
  scene: garden
  trajectory: loop
  sensor: avia
  duration: 120
  seed: 102
  why: 'garden_paths with sensor-noise and vibration seed 102 in place of 1: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: garden_paths_s103
  difficulty: 1
  scene: garden
  trajectory: loop
  sensor: avia
  duration: 120
  seed: 103
  why: 'garden_paths with sensor-noise and vibration seed 103 in place of 1: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: bridge_s101
  difficulty: 4
  scene: bridge
  trajectory: crossing
  sensor: avia
  duration: 150
  seed: 101
  why: 'bridge with sensor-noise and vibration seed 101 in place of 4: the same scene and path, so a difference
    between modes that holds over the seeds is the method, one that flips is chance.'
- name: bridge_s102
  difficulty: 4
  scene: bridge
  trajectory: crossing
  sensor: avia
  duration: 150
  seed: 102
  why: 'bridge with sensor-noise and vibration seed 102 in place of 4: the same scene and path, so a difference
    between modes that holds over the seeds is the method, one that flips is chance.'
- name: bridge_s103
  difficulty: 4
  scene: bridge
  trajectory: crossing
  sensor: avia
  duration: 150
  seed: 103
  why: 'bridge with sensor-noise and vibration seed 103 in place of 4: the same scene and path, so a difference
    between modes that holds over the seeds is the method, one that flips is chance.'
- name: open_meadow_s101
  difficulty: 5
  scene: meadow
  trajectory: field
  sensor: avia
  duration: 120
  seed: 101
  why: 'open_meadow with sensor-noise and vibration seed 101 in place of 5: the same scene and path, so
    a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: open_meadow_s102
  difficulty: 5
  scene: meadow
  trajectory: field
  sensor: avia
  duration: 120
  seed: 102
  why: 'open_meadow with sensor-noise and vibration seed 102 in place of 5: the same scene and path, so
    a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: open_meadow_s103
  difficulty: 5
  scene: meadow
  trajectory: field
  sensor: avia
  duration: 120
  seed: 103
  why: 'open_meadow with sensor-noise and vibration seed 103 in place of 5: the same scene and path, so
    a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: long_tunnel_s101
  difficulty: 6
  scene: tunnel
  trajectory: lanes
  sensor: avia
  duration: 150
  seed: 101
  why: 'long_tunnel with sensor-noise and vibration seed 101 in place of 6: the same scene and path, so
    a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: long_tunnel_s102
  difficulty: 6
  scene: tunnel
  trajectory: lanes
  sensor: avia
  duration: 150
  seed: 102
  why: 'long_tunnel with sensor-noise and vibration seed 102 in place of 6: the same scene and path, so
    a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: long_tunnel_s103
  difficulty: 6
  scene: tunnel
  trajectory: lanes
  sensor: avia
  duration: 150
  seed: 103
  why: 'long_tunnel with sensor-noise and vibration seed 103 in place of 6: the same scene and path, so
    a difference between modes that holds over the seeds is the method, one that flips is chance.'
- name: blank_wall_turn_s101
  difficulty: 2
  scene: colonnade
  trajectory: aisles
  sensor: avia
  duration: 90
  seed: 101
  why: 'blank_wall_turn with sensor-noise and vibration seed 101 in place of 14: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: &id001
  - from: 42.37
    to: 56.24
    kind: blank_wall
- name: blank_wall_turn_s102
  difficulty: 2
  scene: colonnade
  trajectory: aisles
  sensor: avia
  duration: 90
  seed: 102
  why: 'blank_wall_turn with sensor-noise and vibration seed 102 in place of 14: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: *id001
- name: blank_wall_turn_s103
  difficulty: 2
  scene: colonnade
  trajectory: aisles
  sensor: avia
  duration: 90
  seed: 103
  why: 'blank_wall_turn with sensor-noise and vibration seed 103 in place of 14: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: *id001
- name: meadow_recross_s101
  difficulty: 5
  scene: meadow_eight
  trajectory: eight
  sensor: avia
  duration: 130
  seed: 101
  why: 'meadow_recross with sensor-noise and vibration seed 101 in place of 13: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: &id002
  - from: 3.0
    to: 130.0
    kind: open
- name: meadow_recross_s102
  difficulty: 5
  scene: meadow_eight
  trajectory: eight
  sensor: avia
  duration: 130
  seed: 102
  why: 'meadow_recross with sensor-noise and vibration seed 102 in place of 13: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: *id002
- name: meadow_recross_s103
  difficulty: 5
  scene: meadow_eight
  trajectory: eight
  sensor: avia
  duration: 130
  seed: 103
  why: 'meadow_recross with sensor-noise and vibration seed 103 in place of 13: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: *id002
- name: tunnel_nostop_s101
  difficulty: 6
  scene: tunnel_pause
  trajectory: through
  sensor: avia
  duration: 130
  seed: 101
  why: 'tunnel_nostop with sensor-noise and vibration seed 101 in place of 15: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: &id003
  - from: 21.71
    to: 130.0
    kind: tunnel
- name: tunnel_nostop_s102
  difficulty: 6
  scene: tunnel_pause
  trajectory: through
  sensor: avia
  duration: 130
  seed: 102
  why: 'tunnel_nostop with sensor-noise and vibration seed 102 in place of 15: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: *id003
- name: tunnel_nostop_s103
  difficulty: 6
  scene: tunnel_pause
  trajectory: through
  sensor: avia
  duration: 130
  seed: 103
  why: 'tunnel_nostop with sensor-noise and vibration seed 103 in place of 15: the same scene and path,
    so a difference between modes that holds over the seeds is the method, one that flips is chance.'
  stretches: *id003
