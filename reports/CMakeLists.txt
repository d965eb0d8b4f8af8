add_library(perch_reports STATIC
  statistics.cc
  sensitivity_command.cc
  rare_event.cc
  rare_command.cc
  output_files.cc
  case_report.cc
  trace_csv.cc
  records_csv.cc
  records_checkpoint.cc
  mc_summary.cc
  progress.cc
  mpi_ranks.cc
  mc_run.cc
  baseline.cc
  gate.cc
  gate_command.cc
  mc_merge.cc
  html_report.cc
  report_assets.cc
)
target_link_libraries(perch_reports PUBLIC perch_simulation nlohmann_json::nlohmann_json Boost::boost)
target_link_libraries(perch_reports PUBLIC CLI11::CLI11)  # gate_command.cc registers `perch gate`
# The report runs reports/figures.py from the source tree.
set_source_files_properties(report_assets.cc PROPERTIES COMPILE_DEFINITIONS PERCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# MPI (Debian's OpenMPI) for `mpirun -np N perch mc`; only reports/mpi_ranks.cc includes <mpi.h>.
option(PERCH_MPI "Build perch mc with MPI support (OpenMPI)" ON)
if(PERCH_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(PERCH_MPI AND MPI_C_FOUND)
  target_link_libraries(perch_reports PRIVATE MPI::MPI_C)
  # The C API only: skip the deprecated C++ bindings, which need libmpi_cxx.
  set_source_files_properties(mpi_ranks.cc PROPERTIES COMPILE_DEFINITIONS "PERCH_HAVE_MPI=1;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
  set(PERCH_HAVE_MPI ON CACHE INTERNAL "perch mc was built with MPI")
  message(STATUS "perch: MPI support on")
else()
  set(PERCH_HAVE_MPI OFF CACHE INTERNAL "perch mc was built with MPI")
  message(STATUS "perch: MPI support off")
endif()
