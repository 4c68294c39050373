include(GoogleTest)
add_subdirectory(pbm)
