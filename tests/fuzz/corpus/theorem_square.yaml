# The paper's square, but with starts and gains chosen so that BOTH sufficient conditions of
# Theorem 1 hold: (13) with gamma = 0.5 m and (14) with b h = 120. Used to test the theorem's
# claims where its hypotheses are actually met.
name: theorem_square
description: Paper square with (13) and (14) satisfied
dimension: 2
duration: 12
controller:
  law: finite_time
  a: 2
  b: 12
  h: 10
  T: 10
  tick: 0.01
collision:
  gamma: 0.5
  radius: 0.2
graph: complete
robots:
  - {name: L1, role: leader,   start: [1, 0]}
  - {name: L2, role: leader,   start: [5, 0]}
  - {name: F1, role: follower, start: [0.2, -3.2],  target: [1, -4], S: [1, 1]}
  - {name: F2, role: follower, start: [5.6, -4.7],  target: [5, -4], S: [2, 2]}
expect: {convergence_time_max: 10, error_at_T_max: 1.0e-3, min_separation_min: 0.5, contacts_max: 0, gamma_violations_max: 0}
