# The paper's square with 1 deg of Gaussian bearing noise, every neighbour in view, and the
# finite-time gain capped at 20 (controller.max_gain): "practical" finite time. Uncapped, the gain
# a + b h/(T - t) reaches 3002 at the last tick and multiplies the noise: the error at T is 0.22 m
# (set controller.max_gain=.inf to see it); capped at 20 it is 2.3 cm. README, sensing section.
name: paper_noise_capped
description: Paper square, 1 deg bearing noise, finite-time gain capped at 20
dimension: 2
duration: 60
controller: {law: finite_time, a: 2, b: 5, h: 6, T: 50, tick: 0.01, max_gain: 20}
collision: {gamma: 0.5, radius: 0.2}
graph: complete
robots:
  - {name: L1, role: leader,   start: [1, 0]}
  - {name: L2, role: leader,   start: [5, 0]}
  - {name: F1, role: follower, start: [-1.5, -2],  target: [1, -4], S: [1, 1]}
  - {name: F2, role: follower, start: [7.5, -1.5], target: [5, -4], S: [2, 2]}
sensing: {noise: {model: angle, sigma_deg: 1}}
expect: {error_at_T_max: 0.05, min_separation_min: 2.0, contacts_max: 0}
