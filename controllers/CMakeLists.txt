# controllers/: the Controller interface, the registry, the mixer and the variants. Built on
# engine/core only. Every variant registers itself from a static initialiser that no code refers to
# by symbol, so the library is linked whole wherever it is used: as a whole archive into static
# consumers (engine/CMakeLists.txt), every object into libperch.so (the top CMakeLists.txt).
add_library(perch_controllers STATIC
  controller.cc
  registry.cc
  plugin.cc
  plugin_loader.cc
  mixer.cc
  tracking.cc
  tvlqr.cc
)
target_link_libraries(perch_controllers PUBLIC perch_core PRIVATE perch_ode ${CMAKE_DL_LIBS})
