add_library(hsgsim_compartments network.cpp)
target_include_directories(hsgsim_compartments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hsgsim_compartments PRIVATE hsgsim_warnings PUBLIC fmt::fmt)
