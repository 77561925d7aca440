# The paper's square (Sec. IV) with differential-drive followers: each follower is a unicycle
# (dynamics: unicycle) driven through the single-integrator-to-unicycle map, its controlled
# point (the body's centre) 5 cm ahead of its wheel axle. Same gains, graph and targets as
# paper_square; the followers start facing their targets. README "Differential-drive robots".
name: paper_unicycle
description: Paper Sec. IV square, differential-drive followers (offset 5 cm)
dimension: 2
duration: 60
controller:
  law: finite_time
  a: 2
  b: 5
  h: 6
  T: 50
  tick: 0.01
collision:
  gamma: 0.5
  radius: 0.2
graph: complete
robots:
  - {name: L1, role: leader,   start: [1, 0]}
  - {name: L2, role: leader,   start: [5, 0]}
  - {name: F1, role: follower, start: [-1.5, -2],  target: [1, -4], S: [1, 1], heading: -38.66,
     dynamics: {kind: unicycle, offset: 0.05, max_turn_rate: 6, friction: 0.8}}
  - {name: F2, role: follower, start: [7.5, -1.5], target: [5, -4], S: [2, 2], heading: -135,
     dynamics: {kind: unicycle, offset: 0.05, max_turn_rate: 6, friction: 0.8}}
expect: {convergence_time_max: 50, error_at_T_max: 1.0e-2, min_separation_min: 0.5, contacts_max: 0, gamma_violations_max: 0}
