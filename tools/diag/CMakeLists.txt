# Diagnostic programs behind numbers in docs/ (not installed).
# asmesh_bem_reference: an independent lambda = 1 quadrature on a smooth
# surface fitted to a drop mesh (docs/validation.md section 5).
add_executable(asmesh_bem_reference bem_reference.cpp smooth_drop.cpp)
target_link_libraries(asmesh_bem_reference PRIVATE asmesh Eigen3::Eigen OpenMP::OpenMP_CXX)
