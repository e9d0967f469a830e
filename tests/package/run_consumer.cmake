# cmake -P script: install, configure the consumer, build it, run it.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

run(${CMAKE_COMMAND} --install ${KDPACK_BUILD_DIR} --prefix ${prefix})

# The installed include tree holds exactly the public headers (docs/api.md, "Headers").
file(GLOB_RECURSE installed RELATIVE ${prefix}/include ${prefix}/include/*)
list(SORT installed)
set(public
    kdpack/aligned_vector.hpp kdpack/box.hpp kdpack/error.hpp kdpack/isa.hpp kdpack/kd_build.hpp
    kdpack/kdpack.hpp kdpack/kernels.hpp kdpack/mesh.hpp kdpack/packet.hpp kdpack/plane.hpp
    kdpack/polygon.hpp kdpack/quadric.hpp kdpack/query.hpp kdpack/ray.hpp kdpack/scene.hpp
    kdpack/slab.hpp kdpack/sphere.hpp kdpack/triangle.hpp kdpack/triangle_accel.hpp
    kdpack/triangle_watertight.hpp kdpack/vec.hpp)
list(SORT public)
if(NOT installed STREQUAL public)
  message(FATAL_ERROR "installed headers differ from the public list:\n  installed: ${installed}"
                      "\n  expected:  ${public}")
endif()
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)
