# GLSL -> SPIR-V at build time; a shader error fails the build. Each shader becomes a
# header with a uint32_t array (glslangValidator --vn) that engine/render embeds, so the
# program finds its shaders wherever it runs.
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

set(CAVE_SHADERS forward.vert forward_skinned.vert forward.frag lines.vert lines.frag particles.vert particles.frag screen.vert screen.frag warp.vert warp.frag wave_grid.comp baseline.vert baseline.frag
  pbd_integrate.comp pbd_stretch.comp pbd_bending.comp pbd_volume.comp pbd_collide.comp pbd_finish.comp pbd_normals.comp)
set(CAVE_SHADER_INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/forward_interface.glsl ${CMAKE_CURRENT_SOURCE_DIR}/forward_push.glsl ${CMAKE_CURRENT_SOURCE_DIR}/lighting.glsl
  ${CMAKE_CURRENT_SOURCE_DIR}/pbd_common.glsl)
set(outputs)
foreach(shader ${CAVE_SHADERS})
  string(REPLACE "." "_" symbol "spirv_${shader}")
  set(out ${CMAKE_CURRENT_BINARY_DIR}/include/cave/shaders/${shader}.h)
  add_custom_command(
    OUTPUT ${out}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.3 --quiet --vn ${symbol} -o ${out} ${CMAKE_CURRENT_SOURCE_DIR}/${shader}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${shader} ${CAVE_SHADER_INCLUDES}
    COMMENT "glslangValidator ${shader}"
    VERBATIM)
  list(APPEND outputs ${out})
endforeach()
add_custom_target(cave_shaders_spirv DEPENDS ${outputs})
add_library(cave_shaders INTERFACE)
target_include_directories(cave_shaders INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)
add_dependencies(cave_shaders cave_shaders_spirv)
