# A 30-robot grid (6 x 5, spacing 2 m) whose sensing graph joins every robot to the robots TWO
# places away (along rows, columns and diagonals): each such line of sight passes through the
# robot in between, so with occlusion on, nearly every graph edge is hidden (the paper's Remark 3).
# switching: nearest lets each follower that sees fewer than 6 of its graph neighbours use the
# nearest robots it can see instead, with g* from the target formation, and the team converges;
# with switching: none it cannot (tests/cli/test_sensing_cli.cpp runs both).
name: occlusion_30
description: Occlusion hides the graph's edges; Remark 3's switching keeps the team converging
dimension: 2
duration: 25
controller: {law: finite_time, a: 1, b: 4, h: 4, T: 20, tick: 0.01}
collision: {gamma: 0.8, radius: 0.3}
graph:
  edges: [[R00, R20], [R00, R02], [R00, R22], [R10, R30], [R10, R12], [R10, R32], [R20, R40], [R20, R22], [R20, R42], [R30, R50], [R30, R32], [R30, R52], [R40, R42], [R50, R52], [R01, R21], [R01, R03], [R01, R23], [R11, R31], [R11, R13], [R11, R33], [R21, R41], [R21, R23], [R21, R43], [R31, R51], [R31, R33], [R31, R53], [R41, R43], [R51, R53], [R02, R22], [R02, R04], [R02, R24], [R12, R32], [R12, R14], [R12, R34], [R22, R42], [R22, R24], [R22, R44], [R32, R52], [R32, R34], [R32, R54], [R42, R44], [R52, R54], [R03, R23], [R13, R33], [R23, R43], [R33, R53], [R04, R24], [R14, R34], [R24, R44], [R34, R54]]
robots:
  - {name: R00, role: leader, start: [0.0, 0.0]}
  - {name: R10, role: leader, start: [2.0, 0.0]}
  - {name: R20, role: follower, start: [3.894, -0.209], target: [4.0, 0.0]}
  - {name: R30, role: follower, start: [6.091, -0.257], target: [6.0, 0.0]}
  - {name: R40, role: follower, start: [8.022, -0.081], target: [8.0, 0.0]}
  - {name: R50, role: follower, start: [9.735, 0.004], target: [10.0, 0.0]}
  - {name: R01, role: leader, start: [0.0, 2.0]}
  - {name: R11, role: leader, start: [2.0, 2.0]}
  - {name: R21, role: follower, start: [3.722, 1.960], target: [4.0, 2.0]}
  - {name: R31, role: follower, start: [5.742, 1.754], target: [6.0, 2.0]}
  - {name: R41, role: follower, start: [7.955, 2.196], target: [8.0, 2.0]}
  - {name: R51, role: follower, start: [9.774, 1.834], target: [10.0, 2.0]}
  - {name: R02, role: follower, start: [0.076, 4.269], target: [0.0, 4.0]}
  - {name: R12, role: follower, start: [2.046, 3.938], target: [2.0, 4.0]}
  - {name: R22, role: follower, start: [4.286, 3.728], target: [4.0, 4.0]}
  - {name: R32, role: follower, start: [6.215, 3.874], target: [6.0, 4.0]}
  - {name: R42, role: follower, start: [7.787, 3.771], target: [8.0, 4.0]}
  - {name: R52, role: follower, start: [9.885, 4.190], target: [10.0, 4.0]}
  - {name: R03, role: follower, start: [-0.192, 6.049], target: [0.0, 6.0]}
  - {name: R13, role: follower, start: [2.083, 5.923], target: [2.0, 6.0]}
  - {name: R23, role: follower, start: [4.029, 5.738], target: [4.0, 6.0]}
  - {name: R33, role: follower, start: [5.736, 5.824], target: [6.0, 6.0]}
  - {name: R43, role: leader, start: [8.0, 6.0]}
  - {name: R53, role: leader, start: [10.0, 6.0]}
  - {name: R04, role: follower, start: [0.108, 7.957], target: [0.0, 8.0]}
  - {name: R14, role: follower, start: [1.888, 8.051], target: [2.0, 8.0]}
  - {name: R24, role: follower, start: [3.972, 7.880], target: [4.0, 8.0]}
  - {name: R34, role: follower, start: [6.177, 8.119], target: [6.0, 8.0]}
  - {name: R44, role: leader, start: [8.0, 8.0]}
  - {name: R54, role: leader, start: [10.0, 8.0]}
sensing: {occlusion: true, switching: nearest, min_neighbours: 6}
expect: {convergence_time_max: 20, error_at_T_max: 1.0e-3, min_separation_min: 1.5, contacts_max: 0}
