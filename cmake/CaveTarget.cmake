# Shared compile settings for every target of the project.
#
# Warnings: a considered set; -Wconversion is on because the engine mixes 32-bit indices,
# sizes and floats, where silent narrowing is a real source of bugs.
# -ffp-contract=off: no fused multiply-add behind our back, so a seed gives the same
# floating-point results whatever the compiler decides to fuse (state hashes depend on it).
function(cave_target_settings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wnon-virtual-dtor -Woverloaded-virtual -Wdouble-promotion
    # `VkFooInfo info{VK_STRUCTURE_TYPE_FOO_INFO};` zero-fills the rest by design; that is
    # the idiom for every Vulkan struct, so this -Wextra member is off.
    -Wno-missing-field-initializers
    -ffp-contract=off)
  if(CAVE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CAVE_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# cave_module(NAME SOURCES... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# One library per engine module; headers live in <module>/include/cave/<name>/.
function(cave_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(cave_${name} STATIC ${ARG_SOURCES})
  add_library(cave::${name} ALIAS cave_${name})
  target_include_directories(cave_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(cave_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  cave_target_settings(cave_${name})
endfunction()
