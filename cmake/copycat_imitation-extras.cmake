# Part of copycat_imitation's ABI, for this package and for every package that links its
# libraries (catkin includes this file in find_package(catkin COMPONENTS copycat_imitation)).
#
# Eigen chooses the alignment of its heap blocks and fixed-size members from the SIMD flags:
# 16 bytes for x86-64's default ISA, 32 with AVX, 64 with AVX-512. The package is built with
# -march=native (COPYCAT_NATIVE), so without a pinned value a node built with the default flags
# frees the library's matrices with the wrong deallocator ("double free or corruption") and
# reads its structs at the wrong offsets. 64 covers every ISA the package is built for; the
# abi_tests target checks it from a translation unit compiled for the default ISA.
add_compile_definitions(EIGEN_MAX_ALIGN_BYTES=64)
