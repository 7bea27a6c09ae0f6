# Every .cpp in src/ belongs to the core library.
file(GLOB SURFSCOUT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

add_custom_target(surfscout_git_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}
          -DOUT=${PROJECT_BINARY_DIR}/generated/surfscout/git_revision.hpp
          -P ${PROJECT_SOURCE_DIR}/cmake/git_revision.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/generated/surfscout/git_revision.hpp
  COMMENT "Recording git revision")

add_library(surfscout_core SHARED ${SURFSCOUT_CORE_SOURCES})
add_library(surfscout::core ALIAS surfscout_core)
add_dependencies(surfscout_core surfscout_git_revision)
set_target_properties(surfscout_core PROPERTIES OUTPUT_NAME surfscout_core EXPORT_NAME core
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_options(surfscout_core PRIVATE ${SURFSCOUT_WARNINGS})
target_compile_definitions(surfscout_core PRIVATE SURFSCOUT_VERSION="${PROJECT_VERSION}")
target_include_directories(surfscout_core
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${PROJECT_BINARY_DIR}/generated)
target_link_libraries(surfscout_core
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog assimp::assimp fcl
          urdfdom::urdfdom_model ${CMAKE_DL_LIBS})
install(TARGETS surfscout_core EXPORT surfscoutTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

add_executable(surfscout tools/surfscout_main.cpp tools/tour_command.cpp tools/eval_command.cpp
                         tools/sweep_command.cpp tools/report_command.cpp)
target_compile_definitions(surfscout PRIVATE SURFSCOUT_REPORT_PYTHON="${SURFSCOUT_REPORT_PYTHON}")
target_compile_options(surfscout PRIVATE ${SURFSCOUT_WARNINGS})
target_include_directories(surfscout PRIVATE ${PROJECT_BINARY_DIR}/generated ${CMAKE_CURRENT_SOURCE_DIR}/tools)
add_dependencies(surfscout surfscout_git_revision)
target_link_libraries(surfscout PRIVATE surfscout_core CLI11::CLI11 nlohmann_json::nlohmann_json
                                        spdlog::spdlog yaml-cpp)
install(TARGETS surfscout EXPORT surfscoutTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(SURFSCOUT_BUILD_TESTS)
  add_subdirectory(conformance)
endif()
