# engine/: the closed-loop simulation and everything that runs it: success criteria, the CVODES
# simulator and its fixed vector, the study (engine/study/, archived here), one run, the batch runner, MPI ranks, sensitivities,
# rare-event estimation and the Monte Carlo run as a library (engine/monte_carlo.h). It writes no
# files and prints nothing. The folders below it have targets of their own.
add_subdirectory(core)
add_subdirectory(sampling)
add_subdirectory(study)

# The CVODES-facing target. Linked with CVODES alone (never CVODE beside it: both export the same
# symbols).
add_library(perch_engine STATIC
  success.cc
  simulation_options.cc
  closed_loop.cc
  run_memory.cc
  simulator.cc
  fixed_vector.cc
  study_overrides.cc
  run.cc
  batch.cc
  sensitivity.cc
  rare_event.cc
  mc_summary.cc
  mpi_ranks.cc
  monte_carlo.cc
  case_runs.cc
  contact_quantities.cc
  sensitivity_analysis.cc
)
# Every controller variant registers itself from a static initialiser that no code refers to by
# symbol, so the controllers are linked whole wherever the engine is used: into a static consumer
# (the tests, the fuzz target, the benchmark) as a whole archive; libperch (PERCH_HOLDS_LIBRARIES,
# the top CMakeLists.txt) takes every object of perch_controllers itself, so it links the archive
# plainly (a whole archive there would define every registration twice).
target_link_libraries(perch_engine
  PUBLIC perch_study perch_core perch_sampling perch_ode TBB::tbb
         "$<IF:$<BOOL:$<TARGET_PROPERTY:PERCH_HOLDS_LIBRARIES>>,perch_controllers,$<LINK_LIBRARY:WHOLE_ARCHIVE,perch_controllers>>"
  PRIVATE ${PERCH_SUNDIALS_LIBRARIES})

# MPI (Debian's OpenMPI) for `mpirun -np N perch mc`; only engine/mpi_ranks.cc includes <mpi.h>.
option(PERCH_MPI "Build perch mc with MPI support (OpenMPI)" ON)
if(PERCH_MPI)
  find_package(MPI COMPONENTS C)
endif()
if(PERCH_MPI AND MPI_C_FOUND)
  target_link_libraries(perch_engine PRIVATE MPI::MPI_C)
  # The C API only: skip the deprecated C++ bindings, which need libmpi_cxx.
  set_source_files_properties(mpi_ranks.cc PROPERTIES COMPILE_DEFINITIONS "PERCH_HAVE_MPI=1;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
  set(PERCH_HAVE_MPI ON CACHE INTERNAL "perch mc was built with MPI")
  # The folders of OpenMPI's libraries, for libperch's install RUNPATH (the top CMakeLists.txt).
  set(mpi_library_dirs)
  foreach(library ${MPI_C_LIBRARIES})
    get_filename_component(directory "${library}" DIRECTORY)
    list(APPEND mpi_library_dirs "${directory}")
  endforeach()
  list(REMOVE_DUPLICATES mpi_library_dirs)
  set(PERCH_MPI_LIBRARY_DIRS "${mpi_library_dirs}" CACHE INTERNAL "OpenMPI's library folders")
  message(STATUS "perch: MPI support on")
else()
  set(PERCH_HAVE_MPI OFF CACHE INTERNAL "perch mc was built with MPI")
  set(PERCH_MPI_LIBRARY_DIRS "" CACHE INTERNAL "OpenMPI's library folders")
  message(STATUS "perch: MPI support off")
endif()
