# Condition (13) as a certificate: Monte-Carlo starts around the theorem square's targets, for
# three collision bounds gamma. Theorem 1 says: where (13) holds (||delta(0)|| small enough for
# gamma), no two robots ever come closer than gamma. Among the runs where (13) holds, how many
# come below gamma (expected: none)? Among those where it fails, how many do?
# results.csv: condition13_holds, min_separation_over_gamma, gamma_violations per run;
# plots/min_separation_over_gamma_hist.png splits the histogram by (13).
sweep: cert13
scenario: ../scenarios/theorem_square.yaml
set:
  duration: 12
  robots.F1.start: [1, -4]        # starts at the targets, then perturbed by up to 1.5 m
  robots.F2.start: [5, -4]
grid:
  collision.gamma: [1, 2, 3]
random:
  replicates: 50
  seed: 13
  perturb_starts: 1.5
keep: summary
