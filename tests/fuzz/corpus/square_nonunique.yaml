# A formation that is NOT unique although every follower sees two different directions:
# F1 sees L1 (below) and F2 (beside); F2 sees L2 (below) and F1 (beside). Stretching the square
# vertically keeps every bearing, so B_ff is singular (Assumption 1 fails). `bfsim run` refuses it
# unless --allow-nonunique is given. Adding the edge [L1, F2] makes it unique.
name: square_nonunique
dimension: 2
duration: 10
controller:
  law: finite_time
  a: 1
  b: 2
  h: 4
  T: 8
  tick: 0.01
collision:
  gamma: 0.5
  radius: 0.2
graph:
  edges: [[L1, F1], [L2, F2], [F1, F2]]
robots:
  - {name: L1, role: leader,   start: [0, 0]}
  - {name: L2, role: leader,   start: [3, 0]}
  - {name: F1, role: follower, start: [-0.4, 3.5], target: [0, 3]}
  - {name: F2, role: follower, start: [3.3, 2.6],  target: [3, 3]}
