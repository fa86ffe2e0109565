# The physics, once, as header templates over a lane type (docs/design.md, rule 1).
add_library(podia_kernels INTERFACE)
add_library(podia::kernels ALIAS podia_kernels)
target_include_directories(podia_kernels INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(podia_kernels INTERFACE xsimd)
target_compile_features(podia_kernels INTERFACE cxx_std_20)
