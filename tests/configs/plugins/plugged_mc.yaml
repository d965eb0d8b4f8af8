# A study with a plugin for the plugins_fuzz seed corpus (.ci/fuzz.sh): the fuzz targets open
# fuzz_plugin* without dlopen (tests/fuzz/fuzz_plugin_opener.h), adding the type fuzz_law.
name: plugged
plugins: [fuzz_plugin.so, ../elsewhere/fuzz_plugin_b.so]
controllers:
  - name: Law
    type: fuzz_law
    pitch_gain_Nmprad: 0.5
  - name: GTC
    type: gtc
monte_carlo:
  samples: 10
  perturbations:
    u0_mps: !Uniform {min: -0.3, max: 0.3}
