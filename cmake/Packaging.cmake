# Install layout and the Debian package (CPack). Included at the end of the top-level
# CMakeLists.txt. The installed tree mirrors the build tree (bin/ beside lib/insd/plugins/), so
# the installed insd finds its plugins relative to its own executable:
#   /usr/bin/insd, insd-*                       (insd_add_tool and runtime/insd install these)
#   /usr/lib/insd/plugins/libinsd_*.so          (insd_add_plugin installs these)
#   /etc/insd/insd.toml                         the service's config (default.toml + plugin_path)
#   /etc/insd/{default,pi-i2c,pi-can}.toml, cyclonedds-loopback.xml   examples to start from
#   /usr/lib/systemd/system/insd.service, /usr/lib/udev/rules.d/60-insd.rules
#   /usr/share/doc/insd/
if(INSD_CONCURRENCY_ONLY)
  return()
endif()

set(INSD_PACKAGE_PREFIX /usr)
set(INSD_INSTALLED_PLUGIN_DIR ${INSD_PACKAGE_PREFIX}/lib/insd/plugins)

# The service's own config: the documented default (simulated sensors -> console), with the
# installed plugin folder, so `systemctl start insd` works before any hardware is set up.
file(READ ${CMAKE_SOURCE_DIR}/config/default.toml insd_default_toml)
string(CONCAT insd_service_runtime
  "[runtime]\nplugin_path = [\"${INSD_INSTALLED_PLUGIN_DIR}\"]  # installed by the insd package\n"
  "state_file = \"/var/lib/insd/state.bin\"  # learnt biases survive a restart (StateDirectory=insd)\n"
  "state_save_period_s = 60\n")
string(REPLACE "[runtime]\n" "${insd_service_runtime}" insd_service_toml "${insd_default_toml}")
file(WRITE ${CMAKE_BINARY_DIR}/deploy/insd.toml
  "# /etc/insd/insd.toml: the config insd.service runs. Start from /etc/insd/pi-i2c.toml or\n"
  "# pi-can.toml for real sensors; check with insd --check-config and insd --check-system.\n"
  "${insd_service_toml}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/config/default.toml)

file(GLOB insd_example_configs ${CMAKE_SOURCE_DIR}/config/*.toml ${CMAKE_SOURCE_DIR}/config/*.xml)
install(FILES ${CMAKE_BINARY_DIR}/deploy/insd.toml ${insd_example_configs} DESTINATION /etc/insd)
install(FILES ${CMAKE_SOURCE_DIR}/deploy/insd.service DESTINATION lib/systemd/system)
install(FILES ${CMAKE_SOURCE_DIR}/deploy/60-insd.rules DESTINATION lib/udev/rules.d)
install(FILES ${CMAKE_SOURCE_DIR}/deploy/README.md DESTINATION share/doc/insd)
install(FILES ${CMAKE_SOURCE_DIR}/deploy/dds-security/README.md DESTINATION share/doc/insd RENAME dds-security.md)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/deploy/dds-security/make-test-pki.sh DESTINATION share/doc/insd/examples)
install(FILES ${CMAKE_SOURCE_DIR}/README.md DESTINATION share/doc/insd RENAME insd.md)

# Debian control files: conffiles (dpkg keeps local edits of /etc/insd on upgrade) and the
# maintainer scripts that create the `insd` user and the `i2c` group the unit runs with.
set(insd_conffiles "/etc/insd/insd.toml\n")
foreach(example ${insd_example_configs})
  get_filename_component(example_name ${example} NAME)
  string(APPEND insd_conffiles "/etc/insd/${example_name}\n")
endforeach()
file(WRITE ${CMAKE_BINARY_DIR}/deploy/debian/conffiles "${insd_conffiles}")
configure_file(${CMAKE_SOURCE_DIR}/deploy/debian/postinst ${CMAKE_BINARY_DIR}/deploy/debian/postinst COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
configure_file(${CMAKE_SOURCE_DIR}/deploy/debian/postrm ${CMAKE_BINARY_DIR}/deploy/debian/postrm COPYONLY
               FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME insd)
set(CPACK_PACKAGE_VENDOR "insd project")
set(CPACK_PACKAGE_CONTACT "insd maintainers <insd@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
# /etc/insd is an absolute destination: DESTDIR staging keeps it inside the package.
set(CPACK_SET_DESTDIR ON)
set(CPACK_PACKAGING_INSTALL_PREFIX ${INSD_PACKAGE_PREFIX})
set(CPACK_INSTALL_PREFIX ${INSD_PACKAGE_PREFIX})  # with CPACK_SET_DESTDIR this is the prefix used
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION misc)
set(CPACK_DEBIAN_PACKAGE_HOMEPAGE "file:///usr/share/doc/insd/README.md")
set(CPACK_DEBIAN_COMPRESSION_TYPE gzip)  # fast to build in the package test
# Installed binaries without their debug info (it stays in the build tree): a RelWithDebInfo
# arm64 package is 4x larger with it, on a board's SD card.
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  ${CMAKE_BINARY_DIR}/deploy/debian/conffiles ${CMAKE_BINARY_DIR}/deploy/debian/postinst
  ${CMAKE_BINARY_DIR}/deploy/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
if(CMAKE_CROSSCOMPILING)
  # dpkg-shlibdeps cannot inspect arm64 binaries from an amd64 host without a cross dpkg set-up:
  # declare what the binaries link (Debian bookworm package names, checked with readelf -d).
  set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS OFF)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "adduser, libc6 (>= 2.36), libstdc++6 (>= 12), libgcc-s1, libfmt9, libspdlog1.10, libtomlplusplus3, libddsc0debian (>= 0.10.2), libsystemd0")
else()
  set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # Depends: from the binaries' real shared libraries
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "adduser")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "can-utils, i2c-tools")
include(CPack)
