# Eigen settings that every translation unit must share, for this package and for every
# package that links its libraries (catkin includes this file in
# find_package(catkin COMPONENTS copycat_imitation)). abi_tests checks both from a
# translation unit compiled for x86-64's default ISA.
#
# Eigen chooses the alignment of its heap blocks and fixed-size members from the SIMD flags:
# 16 bytes for x86-64's default ISA, 32 with AVX, 64 with AVX-512. The package is built with
# -march=native (COPYCAT_NATIVE), so without a pinned value a node built with the default flags
# frees the library's matrices with the wrong deallocator ("double free or corruption") and
# reads its structs at the wrong offsets. 64 covers every ISA the package is built for.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=64)
# Eigen's GEMM packs blocks on the stack below this size; above it, it would allocate on the
# heap inside every product of the 300-wide layers. 1 MiB keeps training steps allocation-free
# (nn_alloc_tests). Eigen's inline code is compiled into both sides, so both must agree.
add_compile_definitions(EIGEN_STACK_ALLOCATION_LIMIT=1048576)
