add_executable(test_pbm
  test_grid.cpp test_kernels.cpp test_aggregation.cpp test_analytic_1d.cpp test_analytic_2d.cpp
  test_growth_nucleation.cpp test_exchange.cpp test_extremes.cpp test_summary.cpp test_balances.cpp)
target_link_libraries(test_pbm PRIVATE hsgsim_pbm GTest::gtest_main)
gtest_discover_tests(test_pbm DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;pbm")

# The population balance through the pipeline (case text, outputs, interruption); needs the app.
if(TARGET hsgsim_pipeline)
  add_executable(test_pbm_pipeline test_pbm_pipeline.cpp)
  target_link_libraries(test_pbm_pipeline PRIVATE hsgsim_pipeline GTest::gtest_main)
  gtest_discover_tests(test_pbm_pipeline DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;pbm")
endif()
