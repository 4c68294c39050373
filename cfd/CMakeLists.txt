# cfd/ — the embedded Eulerian granular-flow solver: constitutive models (one family per
# folder, one file per model), the Newton solver and the scenes.
add_library(hsgsim_cfd
  material.cpp field.cpp mesh/grid2d.cpp
  models/radial/radial.cpp models/radial/sinclair_jackson.cpp models/radial/lun_savage.cpp
  models/radial/carnahan_starling.cpp models/radial/ma_ahmadi.cpp models/radial/viscosity_divergence.cpp
  models/viscosity/viscosity.cpp models/viscosity/syamlal.cpp models/viscosity/gidaspow.cpp models/viscosity/bocquet.cpp models/viscosity/khain_meerson.cpp models/viscosity/garzo_dufty.cpp
  models/conductivity/conductivity.cpp models/conductivity/gidaspow.cpp models/conductivity/syamlal.cpp models/conductivity/garzo_dufty.cpp
  models/pressure/collisional.cpp models/pressure/lun.cpp models/pressure/garzo_dufty.cpp
  models/friction/friction.cpp models/friction/schaeffer.cpp
  models/drag/drag.cpp models/drag/gidaspow.cpp models/drag/syamlal_obrien.cpp
  models/wall/wall.cpp
  models/rheology/rheology.cpp models/rheology/kinetic.cpp models/rheology/mu_i.cpp models/rheology/mu_i_kinetic.cpp
  models/closures.cpp
  solver/newton.cpp solver/linear.cpp solver/ldlt.cpp solver/energy2d.cpp solver/swirl2d.cpp solver/momentum2d.cpp solver/transport2d.cpp solver/twofluid2d.cpp
  solver/twofluid2d_alpha.cpp solver/twofluid2d_closures.cpp solver/twofluid2d_swirl.cpp solver/twofluid2d_momentum.cpp
  solver/twofluid2d_pressure.cpp solver/twofluid2d_energy.cpp solver/twofluid2d_checks.cpp solver/struct_poisson.cpp solver/amg.cpp solver/struct_mg.cpp
  scenes/couette.cpp scenes/inclined_plane.cpp scenes/uniform.cpp scenes/transient.cpp scenes/disc_impeller.cpp)
target_include_directories(hsgsim_cfd PUBLIC ${PROJECT_SOURCE_DIR})
# METIS (libmetis-dev): the nested-dissection ordering of the sparse LDLT of the pressure
# correction (cfd/solver/twofluid2d_stages.hpp), and the compartments' graph partitions
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
if(NOT TARGET hsgsim::metis)
  add_library(hsgsim::metis UNKNOWN IMPORTED GLOBAL)
  set_target_properties(hsgsim::metis PROPERTIES IMPORTED_LOCATION ${METIS_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${METIS_INCLUDE_DIR})
endif()
target_link_libraries(hsgsim_cfd PUBLIC Eigen3::Eigen fmt::fmt PRIVATE hsgsim_warnings hsgsim::metis)
# OpenMP (GCC's libgomp): a time step's two threads (TwoFluidSpec::threads); without it, one
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  target_link_libraries(hsgsim_cfd PRIVATE OpenMP::OpenMP_CXX)
else()
  message(STATUS "hsgsim: no OpenMP: a two-fluid step runs on one thread")
endif()

# hypre (Debian's libhypre-dev, built with Open MPI): the structured multigrid of the pressure
# correction (cfd/solver/struct_poisson.hpp). Without it the direct solver is the only one.
find_path(HYPRE_INCLUDE_DIR HYPRE_struct_ls.h PATH_SUFFIXES hypre)
find_library(HYPRE_LIBRARY HYPRE)
find_package(MPI COMPONENTS C QUIET)
if(HYPRE_INCLUDE_DIR AND HYPRE_LIBRARY AND MPI_C_FOUND)
  message(STATUS "hsgsim: hypre ${HYPRE_LIBRARY} (multigrid pressure solver)")
  target_include_directories(hsgsim_cfd SYSTEM PRIVATE ${HYPRE_INCLUDE_DIR})
  target_link_libraries(hsgsim_cfd PRIVATE ${HYPRE_LIBRARY} MPI::MPI_C)
  target_compile_definitions(hsgsim_cfd PRIVATE HSGSIM_HAVE_HYPRE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
else()
  message(STATUS "hsgsim: no hypre (libhypre-dev) or MPI: the pressure correction has the direct solver only")
endif()
