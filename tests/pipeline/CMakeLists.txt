add_executable(test_pipeline test_process.cpp test_sweep.cpp test_units.cpp test_case.cpp test_cfd_case.cpp test_snapshots.cpp test_checkpoint.cpp test_child.cpp test_h5.cpp)
target_link_libraries(test_pipeline PRIVATE hsgsim_pipeline GTest::gtest_main ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS test_pipeline MODULES ${VTK_LIBRARIES})
gtest_discover_tests(test_pipeline DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit;pipeline")

# End to end: the default case through the command line, and its exit codes.
add_test(NAME cli.run_default COMMAND hsgsim run --out ${CMAKE_CURRENT_BINARY_DIR}/run_default -q)
set_tests_properties(cli.run_default PROPERTIES LABELS "e2e")
add_test(NAME cli.bad_case_exits_2 COMMAND ${CMAKE_COMMAND} -DHSGSIM=$<TARGET_FILE:hsgsim> -P ${CMAKE_CURRENT_SOURCE_DIR}/exit_code.cmake)
set_tests_properties(cli.bad_case_exits_2 PROPERTIES LABELS "e2e")
add_test(NAME cli.cfd_couette COMMAND ${CMAKE_COMMAND} -DHSGSIM=$<TARGET_FILE:hsgsim>
         -DCASE=${PROJECT_SOURCE_DIR}/cases/couette_savage_sayed.toml -P ${CMAKE_CURRENT_SOURCE_DIR}/cfd_cli.cmake)
set_tests_properties(cli.cfd_couette PROPERTIES LABELS "e2e")
# The whole chain: flow -> compartments -> population balance, one case, one command.
add_test(NAME cli.run_chain COMMAND ${CMAKE_COMMAND} -DHSGSIM=$<TARGET_FILE:hsgsim>
         -DCASE=${PROJECT_SOURCE_DIR}/cases/couette_granulation.toml -P ${CMAKE_CURRENT_SOURCE_DIR}/chain_cli.cmake)
set_tests_properties(cli.run_chain PROPERTIES LABELS "e2e")
# The transient disc impeller through the command line: outputs, SIGINT, --restart.
add_test(NAME cli.cfd_disc_impeller_restart COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/transient_cli.sh $<TARGET_FILE:hsgsim>
         ${PROJECT_SOURCE_DIR}/cases/disc_impeller_800rpm.toml ${CMAKE_CURRENT_BINARY_DIR}/cfd_disc)
set_tests_properties(cli.cfd_disc_impeller_restart PROPERTIES LABELS "e2e")
# The same annular cell by the transient 2D solver and the steady 1D solver, through the CLI.
add_test(NAME cli.cfd_couette_transient_vs_steady COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/couette_transient_cli.sh $<TARGET_FILE:hsgsim>
         ${PROJECT_SOURCE_DIR}/cases/couette_transient.toml ${CMAKE_CURRENT_BINARY_DIR}/cfd_couette_transient)
set_tests_properties(cli.cfd_couette_transient_vs_steady PROPERTIES LABELS "e2e")
# hsgsim check accepts the chain cases, whose compartments come from the flow
foreach(chain couette_granulation disc_impeller_granulation disc_impeller_process)
  add_test(NAME cli.check_${chain} COMMAND hsgsim check ${PROJECT_SOURCE_DIR}/cases/${chain}.toml)
  set_tests_properties(cli.check_${chain} PROPERTIES LABELS "e2e")
endforeach()
# The CLI scripts called as SCRIPT hsgsim CASES_DIR OUT_DIR (test cli.<name>):
#   hardening: a quote in --out runs nothing, unusable --out refused before work, no empty
#     directories, status.toml, the chain checked before the flow, a case over 64 KiB;
#   hostile_inputs: bad input through every command: exit 2 with the place named, never 1, a
#     signal or a hang;
#   sweep, study: hsgsim sweep (also over MPI) and hsgsim study (Richardson, GCI);
#   beta0: one beta0 owner, the flow's field equal to the network's.
#   process: a granulation over its stages (inventory, beta0, liquid, restart, bad stage keys).
foreach(t hardening:hardening_cli hostile_inputs:hostile_cli sweep:sweep_cli study:study_cli beta0:beta0_cli process:process_cli)
  string(REPLACE ":" ";" pair ${t})
  list(GET pair 0 name)
  list(GET pair 1 script)
  add_test(NAME cli.${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}.sh $<TARGET_FILE:hsgsim>
           ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_BINARY_DIR}/${name})
  set_tests_properties(cli.${name} PROPERTIES LABELS "e2e")
endforeach()
