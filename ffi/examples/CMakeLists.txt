# The examples and the C test of bad inputs. Built from ffi/CMakeLists.txt against the targets of
# that build, or on their own against an installed library, as a user's project would:
#
#   cmake -S ffi/examples -B build-examples -DCMAKE_PREFIX_PATH=/opt/sordalen
cmake_minimum_required(VERSION 3.16)
project(sordalen_examples LANGUAGES C CXX)

if(NOT TARGET sordalen::sordalen)
    find_package(sordalen 0.1 REQUIRED)
endif()

# The commands are compared bit for bit with the Rust API's (ffi/tests/c_programs.rs): no
# fused multiply-add contraction of the programs' own arithmetic.
set(strict_fp $<$<OR:$<C_COMPILER_ID:GNU>,$<C_COMPILER_ID:Clang>>:-ffp-contract=off>)

add_executable(firmware_loop firmware_loop.c)
set_target_properties(firmware_loop PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(firmware_loop PRIVATE -Wall -Wextra ${strict_fp})
target_link_libraries(firmware_loop PRIVATE sordalen::sordalen)

# The same loop against the shared library.
add_executable(firmware_loop_shared firmware_loop.c)
set_target_properties(firmware_loop_shared PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(firmware_loop_shared PRIVATE -Wall -Wextra ${strict_fp})
target_link_libraries(firmware_loop_shared PRIVATE sordalen::shared m)

add_executable(nav2_adapter nav2_adapter.cpp)
set_target_properties(nav2_adapter PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_compile_options(nav2_adapter PRIVATE -Wall -Wextra
    $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-ffp-contract=off>)
target_link_libraries(nav2_adapter PRIVATE sordalen::sordalen)

add_executable(bad_inputs ../tests/bad_inputs.c)
set_target_properties(bad_inputs PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_compile_options(bad_inputs PRIVATE -Wall -Wextra)
target_link_libraries(bad_inputs PRIVATE sordalen::sordalen m)
