# Error at T against bearing noise, with and without a cap on the finite-time gain: the paper's
# square with every neighbour in view (scenarios/paper_noise_capped.yaml), Gaussian angle noise
# of 0 to 2 deg, max_gain 20 or none, 5 noise seeds per point. README: sensing section.
sweep: noise
scenario: ../scenarios/paper_noise_capped.yaml
grid:
  sensing.noise.sigma_deg: [0, 0.25, 0.5, 1, 2]
  controller.max_gain: [.inf, 20]
random:
  replicates: 5
  seed: 1
keep: summary
