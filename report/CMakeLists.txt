# Tools of `surfscout report` (docs/reports.md), staged in share/surfscout/report
# of the build tree as an installation has them: the plotting script, the page
# template and the 3D viewer, three.js bundled by esbuild into one classic
# script (file:// pages may not load ES modules). The npm packages are pinned
# by package-lock.json and installed into this build tree, not the sources, so
# that build trees never share or race on a node_modules folder.
find_program(SURFSCOUT_NPM npm REQUIRED)
set(SURFSCOUT_REPORT_PYTHON /usr/bin/python3
    CACHE FILEPATH "Python with Debian's python3-matplotlib and python3-numpy, run by surfscout report")

set(viewer_dir ${CMAKE_CURRENT_BINARY_DIR}/viewer)
set(report_data_dir ${SURFSCOUT_DATA_OUTPUT_DIR}/report)
set(SURFSCOUT_REPORT_NODE_MODULES ${viewer_dir}/node_modules PARENT_SCOPE)
file(MAKE_DIRECTORY ${viewer_dir} ${report_data_dir})

# npm ci rewrites node_modules/.package-lock.json, the stamp of this step.
add_custom_command(
  OUTPUT ${viewer_dir}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/viewer/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/viewer/package-lock.json ${viewer_dir}
  # esbuild's install script only swaps its launcher for the native binary.
  COMMAND ${SURFSCOUT_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${viewer_dir}
  DEPENDS viewer/package.json viewer/package-lock.json
  COMMENT "Installing the report's npm packages (three, esbuild, playwright-core)")

add_custom_command(
  OUTPUT ${report_data_dir}/surfscout_viewer.js
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${viewer_dir}/node_modules
          ${viewer_dir}/node_modules/.bin/esbuild ${CMAKE_CURRENT_SOURCE_DIR}/viewer/src/viewer.js
          --bundle --format=iife --minify --target=chrome100 --legal-comments=eof
          --log-level=warning --outfile=${report_data_dir}/surfscout_viewer.js
  DEPENDS viewer/src/viewer.js ${viewer_dir}/node_modules/.package-lock.json
  COMMENT "Bundling the report's 3D viewer")

set(report_files ${report_data_dir}/surfscout_viewer.js)
foreach(file surfscout_report.py report_template.html)
  add_custom_command(
    OUTPUT ${report_data_dir}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/${file} ${report_data_dir}/${file}
    DEPENDS ${file})
  list(APPEND report_files ${report_data_dir}/${file})
endforeach()

add_custom_target(surfscout_report ALL DEPENDS ${report_files})
install(FILES ${report_files} DESTINATION ${CMAKE_INSTALL_DATADIR}/surfscout/report)
