# A team crossing a room (issue #25): two leaders and four followers in two rows drive across a
# 14 m x 8 m arena (maneuver: 0.4 m/s along +x for 20 s) through a row of pillars standing
# between their lanes. With occlusion on, the pillars (and the robots) hide bearings while the
# team passes them; Remark 3's switching lets a follower that sees fewer than 3 of its graph
# neighbours use the nearest robots it can see instead, and the bearing-only tracking law keeps
# every follower in its lane. The walls bound the room; no robot touches a wall, a pillar or
# another robot (tests/cli/test_obstacles_cli.cpp checks the obstacle contacts).
name: arena
description: A team crossing a room with pillars that hide bearings; occlusion and switching on
dimension: 2
duration: 40
controller: {law: tracking, a: 8, ki: 4, b: 5, h: 6, T: 10, tick: 0.01}
collision: {gamma: 0.8, radius: 0.2}
graph: complete
robots:
  - {name: L1, role: leader, start: [-4, -2.25]}
  - {name: L2, role: leader, start: [-4, 2.25]}
  - {name: F1, role: follower, start: [-4.2, -0.6], target: [-4, -0.75]}
  - {name: F2, role: follower, start: [-3.9, 0.9], target: [-4, 0.75]}
  - {name: F3, role: follower, start: [-5.7, -2.1], target: [-5.5, -2.25]}
  - {name: F4, role: follower, start: [-5.4, 2.4], target: [-5.5, 2.25]}
maneuver: {translate: [0.4, 0], from: 0, until: 20}
obstacles:
  - {name: P1, shape: cylinder, position: [0, -1.5], radius: 0.25}
  - {name: P2, shape: cylinder, position: [0, 0], radius: 0.25}
  - {name: P3, shape: cylinder, position: [0, 1.5], radius: 0.25}
arena: {min: [-7, -4], max: [7, 4]}
sensing: {occlusion: true, switching: nearest, min_neighbours: 3}
expect: {convergence_time_max: 32, error_final_max: 1.0e-5, min_separation_min: 1.2, contacts_max: 0, gamma_violations_max: 0}
