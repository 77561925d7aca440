# The paper's square in a steady wind of 0.05 N along +x on both followers, and a kick of 0.2 N s
# to F2 at t = 10 s: the paper's future work (disturbances). The finite-time gain rejects the kick
# and holds the followers against the wind up to T (error at T 4e-10 m); after T the gain is a
# alone and the wind leaves a residual error (2.2 mm at 60 s) that grows with the force.
name: wind
description: Paper square with a constant wind and an impulse
dimension: 2
duration: 60
controller: {law: finite_time, a: 2, b: 5, h: 6, T: 50, tick: 0.01}
collision: {gamma: 0.5, radius: 0.2}
graph: complete
robots:
  - {name: L1, role: leader,   start: [1, 0]}
  - {name: L2, role: leader,   start: [5, 0]}
  - {name: F1, role: follower, start: [-1.5, -2],  target: [1, -4], S: [1, 1]}
  - {name: F2, role: follower, start: [7.5, -1.5], target: [5, -4], S: [2, 2]}
disturbances:
  - {kind: constant, robots: all, force: [0.05, 0]}
  - {kind: impulse, robots: [F2], t: 10, impulse: [0.2, 0]}
expect: {error_at_T_max: 1.0e-3, error_final_max: 0.01, min_separation_min: 2.0, contacts_max: 0}
