# Answer files of the flagship chains: torque, per-compartment beta0 and d10/d50/d90 at the
# end against blessed values with a tolerance (answers.py; re-bless after an intended change:
# run_case.sh HSGSIM CASE ANSWERS OUTDIR bless, and say why in the commit).
foreach(c couette_granulation disc_impeller_granulation)
  add_test(NAME answers.${c} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_case.sh $<TARGET_FILE:hsgsim>
           ${PROJECT_SOURCE_DIR}/cases/${c}.toml ${CMAKE_CURRENT_SOURCE_DIR}/${c}.csv ${CMAKE_CURRENT_BINARY_DIR}/${c})
  set_tests_properties(answers.${c} PROPERTIES LABELS "e2e;answers")
endforeach()
