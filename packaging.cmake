# Installing segheap like any Debian tool: `cmake --install build --prefix P` puts the program
# in P/bin and its data in P/share/segheap (found relative to the executable, see
# src/core/assets.hpp), the man page in P/share/man/man1; `cpack` in the build folder makes
# a .deb whose dependencies are the Debian packages segheap's libraries come from
# (dpkg-shlibdeps) and the programs it runs.
include(GNUInstallDirs)
# installing (and cpack) copies what is built and builds nothing: a test that packages the
# build tree must not relink the executables other tests are running
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY TRUE)

install(TARGETS segheap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY assets/ DESTINATION ${CMAKE_INSTALL_DATADIR}/segheap/assets)
install(DIRECTORY sample_images/ DESTINATION ${CMAKE_INSTALL_DATADIR}/segheap/sample_images)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

# the man page, from the program's own --help texts (help2man; skipped with a note without it)
find_program(HELP2MAN help2man)
if(HELP2MAN)
  add_custom_command(OUTPUT ${PROJECT_BINARY_DIR}/segheap.1
                     COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/manpage.sh $<TARGET_FILE:segheap> ${PROJECT_BINARY_DIR}/segheap.1
                     DEPENDS segheap ${PROJECT_SOURCE_DIR}/scripts/manpage.sh
                     COMMENT "Writing the man page segheap.1")
  add_custom_target(manpage ALL DEPENDS ${PROJECT_BINARY_DIR}/segheap.1)
  install(FILES ${PROJECT_BINARY_DIR}/segheap.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
else()
  message(STATUS "help2man not found: no man page (scripts/install-deps.sh installs it)")
endif()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME segheap)
set(CPACK_PACKAGE_VENDOR "segheap")
set(CPACK_PACKAGE_CONTACT "segheap maintainers <segheap@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "shape-driven segregation in binary powder heaps: photo analysis and DEM")
set(CPACK_PACKAGE_DESCRIPTION
    "segheap measures segregation in a two-species powder heap: the coefficient of variation of each species'\n concentration over square bins of a photo of the heap's front wall or of a render of a simulated heap,\n with a random-mixture baseline, mixing indices and concentration maps. Its DEM engine (Hertz-Mindlin,\n clumps, rolling friction) forms the heaps.")
set(CPACK_PACKAGE_INSTALL_DIRECTORY segheap)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# what no linked library names, so shlibdeps cannot see it: gnuplot draws the charts and maps,
# libOSMesa is opened at run time by the renderer
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libosmesa6, gnuplot-nox | gnuplot, fonts-dejavu-core")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "chromium | www-browser, liggghts, mpi-default-bin")
include(CPack)
