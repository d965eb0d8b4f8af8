# engine/study/: the study format and its reader: the Study (plain structs) with its sections
# (gate, tune, sweep, ablation), the section tables and readers, ReadStudy, the format's description
# (behind `perch schema`), derived studies and controller rebuilds, and the cases file. yaml-cpp is
# seen by the readers' .cc files only (tests/architecture/include_rules.py).
#
# An object library: its objects are archived into perch_engine, which links it, because the
# study's reader uses the simulation's options and criteria (engine/simulator.cc, engine/success.cc)
# while the runners in perch_engine run a Study; one archive keeps the link order out of it.
add_library(perch_study OBJECT
  study.cc
  gate_spec.cc
  tune_spec.cc
  study_names.cc
  output_names.cc
  field_binding.cc
  section_tables.cc
  section_readers.cc
  plausibility.cc
  cases_file.cc
  set_overrides.cc
  study_json.cc
  study_reader.cc
  study_format.cc
  derived_study.cc
)
# The controllers (their registry) come with perch_engine, which links them whole.
target_link_libraries(perch_study PUBLIC perch_core perch_sampling)
