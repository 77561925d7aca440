# A larger 2-D team: 12 robots on a triangulated lattice (spacing 3 m), 3 leaders,
# heterogeneous followers, sparse graph of lattice neighbours (23 edges).
name: lattice_12
dimension: 2
duration: 25
controller:
  law: finite_time
  a: 1
  b: 4
  h: 5
  T: 20
  tick: 0.01
collision:
  gamma: 0.8
  radius: 0.3
graph:
  edges:
    - [L0, F1]
    - [L0, F4]
    - [F1, F2]
    - [F1, F4]
    - [F1, F5]
    - [F2, L3]
    - [F2, F5]
    - [F2, F6]
    - [L3, F6]
    - [L3, F7]
    - [F4, F5]
    - [F4, L8]
    - [F4, F9]
    - [F5, F6]
    - [F5, F9]
    - [F5, F10]
    - [F6, F7]
    - [F6, F10]
    - [F6, F11]
    - [F7, F11]
    - [L8, F9]
    - [F9, F10]
    - [F10, F11]
robots:
  - {name: L0, role: leader,   start: [0, 0]}
  - {name: F1, role: follower, start: [2.68, -0.48], target: [3, 0], S: [0.7, 1.5]}
  - {name: F2, role: follower, start: [5.59, -0.52], target: [6, 0], S: [0.7, 0.8]}
  - {name: L3, role: leader,   start: [9, 0]}
  - {name: F4, role: follower, start: [2.00, 2.96], target: [1.5, 2.6], S: [1, 1]}
  - {name: F5, role: follower, start: [4.52, 2.43], target: [4.5, 2.6], S: [1.5, 1]}
  - {name: F6, role: follower, start: [7.21, 3.13], target: [7.5, 2.6], S: [1, 0.8]}
  - {name: F7, role: follower, start: [10.87, 2.96], target: [10.5, 2.6], S: [1.5, 1]}
  - {name: L8, role: leader,   start: [0, 5.2]}
  - {name: F9, role: follower, start: [2.77, 5.35], target: [3, 5.2], S: [2, 1]}
  - {name: F10, role: follower, start: [6.41, 5.00], target: [6, 5.2], S: [0.7, 0.8]}
  - {name: F11, role: follower, start: [8.70, 4.90], target: [9, 5.2], S: [2, 1]}
expect: {convergence_time_max: 20, error_at_T_max: 1.0e-3, min_separation_min: 0.8, contacts_max: 0, gamma_violations_max: 0}
