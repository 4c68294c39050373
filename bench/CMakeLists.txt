add_executable(bench_pbm bench_pbm.cpp)
target_link_libraries(bench_pbm PRIVATE hsgsim_pbm benchmark::benchmark)
