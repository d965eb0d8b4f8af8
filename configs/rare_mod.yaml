# yaml-language-server: $schema=../docs/study.schema.json
# A rare-failure study: small initial errors (sigma 0.08 m/s in U0 and W0, 1 cm in z0) under which
# Mod almost always perches (about 5 failures in 10,000), GTC and LQR fail more often.
# `perch rare configs/rare_mod.yaml --controller Mod --check-samples 20000`
name: rare_mod

controllers:
  - name: GTC
    type: gtc
  - name: Mod
    type: mod
  - name: LQR
    type: tvlqr

monte_carlo:
  samples: 20000
  seed: 4242
  perturbations:
    u0_mps: !Gaussian {mean: 0, stddev: 0.08}
    w0_mps: !Gaussian {mean: 0, stddev: 0.08}
    z0_m: !Gaussian {mean: 0, stddev: 0.01}
