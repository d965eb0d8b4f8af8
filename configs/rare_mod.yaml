# A rare-failure study: small initial errors under which the tracking controllers almost always
# perch. `perch rare configs/rare_mod.yaml --controller LQR --check-samples 20000`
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
    u0_mps: !Gaussian {mean: 0, stddev: 0.03}
    w0_mps: !Gaussian {mean: 0, stddev: 0.03}
    z0_m: !Gaussian {mean: 0, stddev: 0.004}
