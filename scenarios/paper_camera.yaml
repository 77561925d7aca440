# The paper's square (Sec. IV) seen through real cameras: 1 deg of Gaussian bearing noise and a
# 120 deg field of view facing the leaders (heading 90 deg). At the starts each follower sees only
# one leader, so the sensed graph fixes nothing (lambda_min(B_ff) = 0, `bfsim check` says so) and
# the followers settle about 1.7 m from their targets, safely apart. With a 180 deg view the team
# converges to a few centimetres (see the README's sensing section).
name: paper_camera
description: Paper square, 1 deg bearing noise, 120 deg field of view facing the leaders
dimension: 2
duration: 60
controller: {law: finite_time, a: 2, b: 5, h: 6, T: 50, tick: 0.01}
collision: {gamma: 0.5, radius: 0.2}
graph: complete
robots:
  - {name: L1, role: leader,   start: [1, 0]}
  - {name: L2, role: leader,   start: [5, 0]}
  - {name: F1, role: follower, start: [-1.5, -2],  target: [1, -4], S: [1, 1], heading: 90}
  - {name: F2, role: follower, start: [7.5, -1.5], target: [5, -4], S: [2, 2], heading: 90}
sensing: {noise: {model: angle, sigma_deg: 1}, fov_deg: 120}
expect: {min_separation_min: 2.0, contacts_max: 0, gamma_violations_max: 0}
