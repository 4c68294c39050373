add_library(hsgsim_pbm
  grid.cpp
  kernels/kernel.cpp kernels/constant.cpp kernels/sum.cpp kernels/product.cpp kernels/eke.cpp
  mechanisms/deposit.cpp mechanisms/aggregation.cpp mechanisms/growth.cpp mechanisms/nucleation.cpp
  model.cpp integrator.cpp summary.cpp problem.cpp)
target_include_directories(hsgsim_pbm PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hsgsim_pbm
  PUBLIC hsgsim_compartments Eigen3::Eigen fmt::fmt
  PRIVATE hsgsim_warnings SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsolspgmr_shared)
