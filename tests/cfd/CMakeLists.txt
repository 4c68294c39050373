add_executable(test_cfd test_models.cpp test_viscosity_divergence.cpp test_garzo_dufty.cpp test_rheology.cpp test_inclined_plane.cpp test_cooling.cpp test_couette.cpp test_grid2d.cpp test_energy2d.cpp test_swirl2d.cpp test_momentum2d.cpp test_linear.cpp test_transport2d.cpp test_twofluid2d.cpp test_disc_impeller.cpp)
target_link_libraries(test_cfd PRIVATE hsgsim_cfd GTest::gtest_main)
# cfd::TaskGraph (a header of OpenMP code): its own binary, built with OpenMP where there is one
add_executable(test_cfd_tasks test_task_graph.cpp)
target_link_libraries(test_cfd_tasks PRIVATE hsgsim_cfd GTest::gtest_main)
if(OpenMP_CXX_FOUND)
  target_link_libraries(test_cfd_tasks PRIVATE OpenMP::OpenMP_CXX)
endif()
gtest_discover_tests(test_cfd_tasks DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;cfd")
gtest_discover_tests(test_cfd DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;cfd")

# The multigrid pressure solver: its own binary, because hypre starts MPI, and Open MPI's
# libraries (and plugins it unloads at MPI_Finalize, so their frames have no module) keep
# allocations past exit that LeakSanitizer would report: the binary turns the leak check off
# (__lsan_is_turned_off in test_struct_poisson.cpp); AddressSanitizer's other checks stay on.
add_executable(test_cfd_multigrid test_struct_poisson.cpp)
target_link_libraries(test_cfd_multigrid PRIVATE hsgsim_cfd GTest::gtest_main)
gtest_discover_tests(test_cfd_multigrid DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;cfd")
