# A study whose plugin is refused (any name but fuzz_plugin*), for the plugins_fuzz seed corpus.
name: refused
plugins:
  - libmissing.so
controllers:
  - name: Law
    type: fuzz_law
