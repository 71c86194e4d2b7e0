# Builds the C ABI of sordalen with cargo into libsordalen.a and libsordalen.so, and installs
# them with the headers, a CMake package (find_package(sordalen): the targets sordalen::sordalen,
# static, and sordalen::shared) and a pkg-config file (sordalen.pc):
#
#   cmake -S ffi -B build -DCMAKE_BUILD_TYPE=Release
#   cmake --build build
#   cmake --install build --prefix /opt/sordalen
#
# With SORDALEN_BUILD_EXAMPLES (on by default) the examples of examples/ and the C test of bad
# inputs are built against the targets of this build.
cmake_minimum_required(VERSION 3.16)
project(sordalen VERSION 0.1.0 LANGUAGES C CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(SORDALEN_BUILD_EXAMPLES "Build the examples and the C test of bad inputs" ON)
set(SORDALEN_CARGO_PROFILE "release" CACHE STRING "The cargo profile the library is built with")
set(SORDALEN_CARGO_TARGET_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../target"
    CACHE PATH "The cargo target directory (the workspace's by default)")

find_program(CARGO cargo REQUIRED)
find_package(Threads REQUIRED)

if(SORDALEN_CARGO_PROFILE STREQUAL "dev")
    set(cargo_out "${SORDALEN_CARGO_TARGET_DIR}/debug")
else()
    set(cargo_out "${SORDALEN_CARGO_TARGET_DIR}/${SORDALEN_CARGO_PROFILE}")
endif()
set(lib_static "${CMAKE_CURRENT_BINARY_DIR}/libsordalen.a")
set(lib_shared "${CMAKE_CURRENT_BINARY_DIR}/libsordalen.so")
file(GLOB ffi_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.rs"
     "${CMAKE_CURRENT_SOURCE_DIR}/../src/*.rs" "${CMAKE_CURRENT_SOURCE_DIR}/../src/*/*.rs"
     "${CMAKE_CURRENT_SOURCE_DIR}/../src/*/*/*.rs" "${CMAKE_CURRENT_SOURCE_DIR}/../src/*/*/*/*.rs")

# cargo decides itself what is out of date; the copies give the C files their names.
add_custom_command(
    OUTPUT "${lib_static}" "${lib_shared}"
    COMMAND "${CARGO}" build --locked --lib -p sordalen-ffi --profile "${SORDALEN_CARGO_PROFILE}"
            --manifest-path "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml"
            --target-dir "${SORDALEN_CARGO_TARGET_DIR}"
    COMMAND "${CMAKE_COMMAND}" -E copy "${cargo_out}/libsordalen_ffi.a" "${lib_static}"
    COMMAND "${CMAKE_COMMAND}" -E copy "${cargo_out}/libsordalen_ffi.so" "${lib_shared}"
    DEPENDS ${ffi_sources} "${CMAKE_CURRENT_SOURCE_DIR}/Cargo.toml"
    COMMENT "cargo build -p sordalen-ffi (${SORDALEN_CARGO_PROFILE})"
    USES_TERMINAL)
add_custom_target(sordalen_cargo ALL DEPENDS "${lib_static}" "${lib_shared}")

# What a static link of a Rust library needs besides it (cargo's native-static-libs).
set(SORDALEN_SYSTEM_LIBS Threads::Threads ${CMAKE_DL_LIBS} m)

add_library(sordalen_static STATIC IMPORTED GLOBAL)
set_target_properties(sordalen_static PROPERTIES
    IMPORTED_LOCATION "${lib_static}"
    INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include"
    INTERFACE_LINK_LIBRARIES "${SORDALEN_SYSTEM_LIBS}")
add_dependencies(sordalen_static sordalen_cargo)
add_library(sordalen::sordalen ALIAS sordalen_static)

add_library(sordalen_shared SHARED IMPORTED GLOBAL)
set_target_properties(sordalen_shared PROPERTIES
    IMPORTED_LOCATION "${lib_shared}"
    IMPORTED_SONAME "libsordalen.so"
    INTERFACE_INCLUDE_DIRECTORIES "${CMAKE_CURRENT_SOURCE_DIR}/include")
add_dependencies(sordalen_shared sordalen_cargo)
add_library(sordalen::shared ALIAS sordalen_shared)

install(FILES "${lib_static}" "${lib_shared}" DESTINATION "${CMAKE_INSTALL_LIBDIR}")
install(FILES include/sordalen.h include/sordalen.hpp include/sordalen_nav2.hpp
        DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}")
configure_package_config_file(cmake/sordalenConfig.cmake.in
    "${CMAKE_CURRENT_BINARY_DIR}/sordalenConfig.cmake"
    INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/sordalen"
    PATH_VARS CMAKE_INSTALL_LIBDIR CMAKE_INSTALL_INCLUDEDIR)
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/sordalenConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/sordalenConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/sordalenConfigVersion.cmake"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/sordalen")
file(RELATIVE_PATH SORDALEN_PC_INCLUDE "/${CMAKE_INSTALL_LIBDIR}/pkgconfig"
     "/${CMAKE_INSTALL_INCLUDEDIR}")
configure_file(cmake/sordalen.pc.in "${CMAKE_CURRENT_BINARY_DIR}/sordalen.pc" @ONLY)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/sordalen.pc"
        DESTINATION "${CMAKE_INSTALL_LIBDIR}/pkgconfig")

if(SORDALEN_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()
