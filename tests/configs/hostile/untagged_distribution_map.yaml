# expect: monte_carlo.perturbations.u0_mps names no distribution. Expected a tag such as !Uniform or a `distribution:` key
# The tag forgotten: a map of parameters alone (what editors that drop tags see, so the schema takes it).
monte_carlo:
  perturbations:
    u0_mps: {min: -0.3, max: 0.3}
