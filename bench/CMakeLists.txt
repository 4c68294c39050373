add_executable(bench_pbm bench_pbm.cpp)
target_link_libraries(bench_pbm PRIVATE hsgsim_pbm benchmark::benchmark)

add_executable(bench_cfd bench_cfd.cpp)
target_link_libraries(bench_cfd PRIVATE hsgsim_cfd benchmark::benchmark)

add_executable(bench_compartments bench_compartments.cpp)
target_link_libraries(bench_compartments PRIVATE hsgsim_compartments benchmark::benchmark)

add_executable(bench_process bench_process.cpp)
target_link_libraries(bench_process PRIVATE hsgsim_pipeline benchmark::benchmark)
