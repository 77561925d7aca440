# 3-D: three leaders on the ground triangle, two followers forming a double tetrahedron
# (one above, one below the triangle). Free-flying spheres, no gravity.
name: tetra_3d
description: 3-D bipyramid, 3 leaders + 2 followers, complete graph
dimension: 3
duration: 12
controller:
  law: finite_time
  a: 1
  b: 3
  h: 4
  T: 10
  tick: 0.01
collision:
  gamma: 0.6
  radius: 0.25
graph: complete
robots:
  - {name: L1, role: leader,   start: [0, 0, 0]}
  - {name: L2, role: leader,   start: [4, 0, 0]}
  - {name: L3, role: leader,   start: [2, 3.4641, 0]}
  - {name: F1, role: follower, start: [2.6, 1.6, 2.4],  target: [2, 1.1547, 3],  S: [1, 1.5, 0.8]}
  - {name: F2, role: follower, start: [1.5, 0.8, -2.2], target: [2, 1.1547, -3], S: [2, 1, 1]}
expect: {convergence_time_max: 10, error_at_T_max: 1.0e-3, min_separation_min: 0.6, contacts_max: 0, gamma_violations_max: 0}
