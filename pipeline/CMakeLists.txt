# The default cases are compiled in: hsgsim run with no CASE runs the process (the granulation
# over its stages, flow included); the 3-zone population balance is the PBM's default.
file(READ ${PROJECT_SOURCE_DIR}/cases/disc_impeller_process.toml HSGSIM_DEFAULT_PROCESS)
file(READ ${PROJECT_SOURCE_DIR}/cases/granulation_3zone.toml HSGSIM_DEFAULT_CASE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cases/granulation_3zone.toml
             ${PROJECT_SOURCE_DIR}/cases/disc_impeller_process.toml)
configure_file(default_case.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/pipeline/default_case.hpp @ONLY)

add_library(hsgsim_pipeline
  case/units.cpp case/schema.cpp case/case.cpp
  io/h5.cpp io/network_h5.cpp io/pbm_output.cpp io/flow_output.cpp io/snapshot_vtk.cpp io/checkpoint_h5.cpp
  run/pbm_case.cpp run/run_pbm.cpp run/cfd_case.cpp run/run_cfd.cpp run/run_compartments.cpp run/run_transient.cpp run/stop.cpp run/output_dir.cpp run/check.cpp run/beta0_keys.cpp run/batch.cpp run/sweep.cpp run/study.cpp run/process.cpp
  report/progress.cpp report/plots.cpp report/report_html.cpp)
target_include_directories(hsgsim_pipeline PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(hsgsim_pipeline PRIVATE HSGSIM_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
target_link_libraries(hsgsim_pipeline
  PUBLIC hsgsim_pbm hsgsim_cfd hsgsim_compartments tomlplusplus::tomlplusplus fmt::fmt HDF5::HDF5
  PRIVATE hsgsim_warnings ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS hsgsim_pipeline MODULES ${VTK_LIBRARIES})

add_executable(hsgsim main.cpp)
target_compile_definitions(hsgsim PRIVATE HSGSIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(hsgsim PRIVATE hsgsim_pipeline CLI11::CLI11 hsgsim_warnings)

# `cmake --install`: the command in bin/, its plotting scripts in share/hsgsim/scripts (found
# relative to the executable, pipeline/report/plots.hpp)
include(GNUInstallDirs)
install(TARGETS hsgsim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB HSGSIM_PLOT_SCRIPTS ${PROJECT_SOURCE_DIR}/scripts/*.py)
install(PROGRAMS ${HSGSIM_PLOT_SCRIPTS} DESTINATION ${CMAKE_INSTALL_DATADIR}/hsgsim/scripts)

# hsgsim sweep under mpirun: Debian's Open MPI (brought by libsundials-dev) when found; without
# it the sweep runs as one process.
find_package(MPI COMPONENTS C QUIET)
if(MPI_C_FOUND)
  target_link_libraries(hsgsim_pipeline PRIVATE MPI::MPI_C)
  target_compile_definitions(hsgsim_pipeline PRIVATE HSGSIM_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)  # the C API only
  target_link_libraries(hsgsim PRIVATE MPI::MPI_C)
  target_compile_definitions(hsgsim PRIVATE HSGSIM_HAVE_MPI OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
