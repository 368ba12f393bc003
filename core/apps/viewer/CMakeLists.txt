# throwkit_viewer: `throwkit view`'s page (scene from a plan and a simulation record, one
# self-contained HTML file with the vendored three.js inlined) and the simulation record's JSON.
# The page template, its script and third_party/three are compiled in (cmake/embed_assets.cmake).
set(THROWKIT_VIEWER_ASSETS
  asset_three=${PROJECT_SOURCE_DIR}/third_party/three/three-throwkit.min.js
  asset_page=${CMAKE_CURRENT_SOURCE_DIR}/page/viewer.html
  asset_script=${CMAKE_CURRENT_SOURCE_DIR}/page/viewer.js)
set(THROWKIT_VIEWER_ASSET_FILES)
foreach(pair IN LISTS THROWKIT_VIEWER_ASSETS)
  string(REGEX REPLACE "^[^=]*=" "" f "${pair}")
  list(APPEND THROWKIT_VIEWER_ASSET_FILES ${f})
endforeach()
string(REPLACE ";" "|" THROWKIT_VIEWER_ASSETS_ARG "${THROWKIT_VIEWER_ASSETS}")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
  COMMAND ${CMAKE_COMMAND} "-DASSETS=${THROWKIT_VIEWER_ASSETS_ARG}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  DEPENDS ${THROWKIT_VIEWER_ASSET_FILES} ${PROJECT_SOURCE_DIR}/cmake/embed_assets.cmake
  COMMENT "Embedding the viewer page and three.js" VERBATIM)
add_library(throwkit_viewer SHARED src/viewer.cpp src/sim_record.cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cpp)
target_link_libraries(throwkit_viewer PUBLIC throwkit_core)
throwkit_app_library(throwkit_viewer viewer)
