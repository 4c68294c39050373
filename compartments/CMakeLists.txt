# compartments/ — flow snapshot -> Network: cell graph, partition methods (one file each),
# exchange flows and their reconciliation. Depends on cfd (FlowField, the beta0 formula).

add_library(hsgsim_compartments network.cpp graph.cpp fields.cpp flows.cpp build.cpp
  methods/method.cpp methods/threshold.cpp methods/metis.cpp methods/auto.cpp)
target_include_directories(hsgsim_compartments PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(hsgsim_compartments PRIVATE hsgsim_warnings hsgsim::metis PUBLIC hsgsim_cfd Eigen3::Eigen fmt::fmt)
