# What a lab machine gets: `cmake --install build [--prefix P]` or the Debian package `cpack -G DEB` (run in
# the build dir). Executables in bin/, the shipped configs and the plotting helpers in share/fishrl/, the
# systemd units (their ExecStart pointing at the installed bin/) in lib/systemd/system/.
include(GNUInstallDirs)

install(TARGETS fishrl-learner fishrl-worker fishrl-gaits fishrl-episode fishrl-flow fishrl-validate fishrl-replay
                fishrl-bench fishrl-ppo-pendulum fishrl-keys fishrl-status
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/deploy/configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fishrl/configs
        FILES_MATCHING PATTERN "*.pbtxt" PATTERN "*.sh")
install(PROGRAMS ${CMAKE_SOURCE_DIR}/tools/flow/plot_flow.py ${CMAKE_SOURCE_DIR}/tools/plots/plot_study.py
        DESTINATION ${CMAKE_INSTALL_DATADIR}/fishrl)

# The units name the executables by absolute path, so they are configured for the install prefix at install
# time (a package built for /usr gets /usr/bin, a `--prefix /opt/fishrl` install gets /opt/fishrl/bin).
foreach(unit fishrl-learner.service fishrl-worker@.service)
  install(CODE "
    set(FISHRL_INSTALL_BINDIR \"\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}\")
    configure_file(\"${CMAKE_SOURCE_DIR}/deploy/systemd/${unit}.in\" \"${CMAKE_BINARY_DIR}/systemd/${unit}\" @ONLY)")
  install(FILES ${CMAKE_BINARY_DIR}/systemd/${unit} DESTINATION lib/systemd/system)
endforeach()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME fishrl)
set(CPACK_PACKAGE_VENDOR "fishrl")
set(CPACK_PACKAGE_CONTACT "fishrl maintainers <fishrl@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Deep RL for a three-link robotic fish: BDIM CFD workers and a LibTorch PPO learner")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# The runtime libraries' Debian packages, read off the executables by dpkg-shlibdeps (libtorch, protobuf,
# zmq, png, spdlog/fmt, ...). OpenBLAS is a recommendation: LibTorch runs on any libblas.so.3, ~20x slower on
# the reference one.
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libopenblas0-pthread, python3-matplotlib")
include(CPack)
