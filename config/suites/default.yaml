# The graded suite: seven sequences from easy to severe, as BotanicGarden's seven in the
# paper, plus a short demo. Each entry: scene (config/scenes/NAME.yaml), its trajectory,
# sensor (avia | mid360 | vlp16 | avia+vlp16), duration in s, noise seed, and why it is hard.
name: default
description: seven graded sequences, easy to severe, and a short demo
sequences:
  - name: garden_paths
    difficulty: 1
    scene: garden
    trajectory: loop
    sensor: avia
    duration: 120
    seed: 1
    why: Well-conditioned reference; trunks, benches and buildings constrain every axis, only the foliage between them is noisy.
  - name: riverside
    difficulty: 2
    scene: riverside
    trajectory: bank
    sensor: avia
    duration: 120
    seed: 2
    why: Open water fills half the view and returns nothing, so lateral and yaw constraints come from one bank's railing and tree row only.
  - name: narrow_trail
    difficulty: 3
    scene: trail
    trajectory: trail
    sensor: avia
    duration: 150
    seed: 3
    why: Dense foliage dominates the returns; it is non-planar and returns stochastically, so normals are noisy and point-to-plane matching is unreliable.
  - name: bridge
    difficulty: 4
    scene: bridge
    trajectory: crossing
    sensor: avia
    duration: 150
    seed: 4
    why: On the decks the returns are the deck plane and thin railings over a void; translation along the deck is constrained only by sparse posts and far banks.
  - name: open_meadow
    difficulty: 5
    scene: meadow
    trajectory: field
    sensor: avia
    duration: 120
    seed: 5
    why: A flat ground plane constrains only height, roll and pitch; horizontal translation and yaw rest on a few trees tens of metres away.
  - name: long_tunnel
    difficulty: 6
    scene: tunnel
    trajectory: lanes
    sensor: avia
    duration: 150
    seed: 6
    why: Walls, ceiling and floor are parallel to the axis, so translation along the tunnel is unobservable from geometry and must come from the IMU.
  - name: mixed_loop
    difficulty: 7
    scene: mixed
    trajectory: loop
    sensor: avia
    duration: 180
    seed: 7
    why: The loop passes from structure into a uniform tunnel, an open meadow and a riverside and back, so degeneracy changes mid-run and a corrupted map must be reused on return.
  - name: demo
    difficulty: 0
    scene: demo
    trajectory: loop
    sensor: avia
    duration: 20
    seed: 1
    why: Short structured check; not degenerate.
