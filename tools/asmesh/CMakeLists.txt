# The asmesh command-line tool: built on the public C API only.
file(GLOB ASMESH_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(ASMESH_CLI_SOURCES)
  find_package(CLI11 REQUIRED)
  find_package(nlohmann_json 3 REQUIRED)
  add_executable(asmesh_cli ${ASMESH_CLI_SOURCES})
  # Installed, the tool finds the installed library by itself ($ORIGIN/../lib).
  file(RELATIVE_PATH _asmesh_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
  set_target_properties(asmesh_cli PROPERTIES OUTPUT_NAME asmesh
                        INSTALL_RPATH "$ORIGIN/${_asmesh_bin_to_lib}")
  target_link_libraries(asmesh_cli PRIVATE asmesh CLI11::CLI11 nlohmann_json::nlohmann_json)
  # `asmesh simulate` draws its pictures with these scripts: installed into
  # share/asmesh (found next to the tool), or from the source tree.
  target_compile_definitions(asmesh_cli PRIVATE
                             ASMESH_CLI_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
  install(TARGETS asmesh_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/plot_mesh.py
                   ${PROJECT_SOURCE_DIR}/tools/plot_timeseries.py
          DESTINATION ${CMAKE_INSTALL_DATADIR}/asmesh)
endif()
