# One team, two kinds of drive: an omnidirectional follower (the paper's p' = S u) beside two
# differential-drive followers (dynamics: unicycle), one with a body-size offset and a turn-rate
# limit, under the same bearing-only law. Two fixed leaders; the target is a pentagon-like shape.
name: mixed_dynamics
description: omni and unicycle followers in one team (finite-time law, T = 20 s)
dimension: 2
duration: 24
controller:
  law: finite_time
  a: 1
  b: 4
  h: 4
  T: 20
  tick: 0.01
collision:
  gamma: 0.5
  radius: 0.15
graph: complete
robots:
  - {name: L1, role: leader,   start: [0, 0]}
  - {name: L2, role: leader,   start: [4, 0]}
  - {name: O1, role: follower, start: [-2, -1], target: [-0.5, -3]}
  - {name: U2, role: follower, start: [7.5, -2.5], target: [4.5, -3], heading: 180,
     dynamics: {kind: unicycle, offset: 0.05, friction: 0.8}}
  - {name: U3, role: follower, start: [2, 2], target: [2, -5], heading: 0, S: [1.5, 1.5],
     dynamics: {kind: unicycle, offset: 0.15, max_speed: 2, max_turn_rate: 4, friction: 0.8}}
expect: {convergence_time_max: 20, error_at_T_max: 1.0e-2, min_separation_min: 0.5, contacts_max: 0, gamma_violations_max: 0}
