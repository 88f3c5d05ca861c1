# The layers of the project, checked on every build (target vilivo_layer_check) and by ctest:
# fails, naming each file and include, where a file includes across a forbidden edge.
#
#   vilivo/core      -> nothing above it (only vilivo/core)
#   vilivo/dataset   -> vilivo/core: the dataset contract belongs to neither the odometry nor sim
#   vilivo/*         -> never sim/ or eval/: the odometry runs on real recordings
#   sim/*            -> vilivo/core and vilivo/dataset only (cameras, rigs, the dataset contract);
#                       its rooms in order scene < render < perturbation < trajectory < dataset <
#                       preview, a room
#                       including only itself and the rooms before it
#   eval/ (but eval/experiment/) -> vilivo/core only: scores any estimator's TUM trajectory
#   eval/experiment/ -> anything: the one place that joins sim, the odometry and eval
#   every file       -> no instruction-set intrinsics header (<immintrin.h>, <arm_neon.h>, ...):
#                       SIMD is written once with Highway (docs/simd.md)
#
#   cmake -DROOT=<source dir> -P scripts/check_layers.cmake
if(NOT ROOT)
  message(FATAL_ERROR "check_layers: pass -DROOT=<source dir>")
endif()
get_filename_component(ROOT "${ROOT}" ABSOLUTE)
set(sim_rooms scene render perturbation trajectory dataset preview)
set(violations "")
file(GLOB_RECURSE sources RELATIVE "${ROOT}" "${ROOT}/vilivo/*.h" "${ROOT}/vilivo/*.cc"
     "${ROOT}/sim/*.h" "${ROOT}/sim/*.cc" "${ROOT}/eval/*.h" "${ROOT}/eval/*.cc" "${ROOT}/cli/*.h" "${ROOT}/cli/*.cc")
file(GLOB top_tests RELATIVE "${ROOT}" "${ROOT}/tests/*.h" "${ROOT}/tests/*.cc")  # not tests/data's fixtures
list(APPEND sources ${top_tests})
foreach(src IN LISTS sources)
  file(STRINGS "${ROOT}/${src}" intrinsics REGEX "^[ \t]*#[ \t]*include[ \t]*<([a-z0-9_]*intrin|arm_neon|arm_sve)\\.h>")
  foreach(line IN LISTS intrinsics)
    string(STRIP "${line}" line)
    list(APPEND violations "${src}: ${line}: SIMD goes through Highway, one kernel for every target (docs/simd.md)")
  endforeach()
  file(STRINGS "${ROOT}/${src}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*" "\\1" inc "${line}")
    set(bad "")
    if(src MATCHES "^vilivo/core/")
      if(inc MATCHES "^(sim|eval|cli)/" OR (inc MATCHES "^vilivo/" AND NOT inc MATCHES "^vilivo/core/"))
        set(bad "vilivo/core includes only vilivo/core")
      endif()
    elseif(src MATCHES "^vilivo/dataset/")
      if(inc MATCHES "^(sim|eval|cli)/" OR (inc MATCHES "^vilivo/" AND NOT inc MATCHES "^vilivo/(core|dataset)/"))
        set(bad "the dataset contract includes only vilivo/core")
      endif()
    elseif(src MATCHES "^vilivo/")
      if(inc MATCHES "^(sim|eval|cli)/")
        set(bad "the odometry knows nothing of sim/, eval/ or cli/")
      endif()
    elseif(src MATCHES "^sim/")
      if(inc MATCHES "^(eval|cli)/" OR (inc MATCHES "^vilivo/" AND NOT inc MATCHES "^vilivo/(core|dataset)/"))
        set(bad "sim/ includes only vilivo/core and vilivo/dataset of the odometry's side")
      elseif(inc MATCHES "^sim/")
        string(REGEX REPLACE "^sim/([^/]*)/.*" "\\1" from "${src}")
        string(REGEX REPLACE "^sim/([^/]*)/.*" "\\1" to "${inc}")
        list(FIND sim_rooms "${from}" from_rank)
        list(FIND sim_rooms "${to}" to_rank)
        if(from_rank LESS 0 OR to_rank LESS 0)
          set(bad "sim/ files live in its rooms (${sim_rooms})")
        elseif(to_rank GREATER from_rank)
          set(bad "sim/${from} comes before sim/${to}")
        endif()
      endif()
    elseif(src MATCHES "^eval/" AND NOT src MATCHES "^eval/experiment/")
      if(inc MATCHES "^(sim|cli)/" OR inc MATCHES "^eval/experiment/" OR
         (inc MATCHES "^vilivo/" AND NOT inc MATCHES "^vilivo/core/"))
        set(bad "eval/ includes only vilivo/core (the experiment layer is eval/experiment/)")
      endif()
    endif()
    if(bad)
      list(APPEND violations "${src}: #include \"${inc}\": ${bad}")
    endif()
  endforeach()
endforeach()
list(LENGTH violations n)
if(n GREATER 0)
  list(JOIN violations "\n  " text)
  message(FATAL_ERROR "check_layers: ${n} include(s) across a forbidden edge:\n  ${text}")
endif()
list(LENGTH sources files)
message(STATUS "check_layers: ${files} files, no include across a forbidden edge")
