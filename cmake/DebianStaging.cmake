# SPDX-License-Identifier: GPL-3.0-or-later
# CPack pre-build script of the Debian package (cmake/Packaging.cmake): run on
# the staged install tree before it is packed. Adds what Debian policy asks
# for and `cmake --install` does not do: /usr/share/doc/dcurves/copyright and
# changelog.gz, the zsh completion in Debian's folder, manual pages and
# documents over 4 KiB compressed with gzip -9n (as dh_compress does), 0755
# folders and programs, 0644 other files.
set(root "${CPACK_TEMPORARY_INSTALL_DIRECTORY}${CPACK_PACKAGING_INSTALL_PREFIX}")
set(doc "${root}/${CPACK_DCURVES_DOCDIR}")
set(zsh "${root}/${CPACK_DCURVES_DATADIR}/zsh")

function(gzip_9n file)
  if(IS_SYMLINK "${file}")
    message(FATAL_ERROR "DebianStaging: ${file} is a link; only files are compressed")
  endif()
  execute_process(COMMAND gzip -9nf "${file}" RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "DebianStaging: gzip -9n ${file} failed")
  endif()
endfunction()

# The changelog of a native package (no Debian revision: changelog.gz, not
# changelog.Debian.gz); dated by SOURCE_DATE_EPOCH, else the last commit.
if(NOT DEFINED ENV{SOURCE_DATE_EPOCH})
  execute_process(COMMAND git -C "${CPACK_DCURVES_SOURCE_DIR}" log -1 --format=%ct
    OUTPUT_VARIABLE epoch OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
  if(rc EQUAL 0 AND epoch MATCHES "^[0-9]+$")
    set(ENV{SOURCE_DATE_EPOCH} "${epoch}")
  endif()
endif()
# RFC 5322 date with English names whatever the locale.
set(wdays Sun Mon Tue Wed Thu Fri Sat)
set(months Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec)
string(TIMESTAMP wday "%w" UTC)
string(TIMESTAMP month "%m" UTC)
math(EXPR month "${month} - 1")
list(GET wdays ${wday} wday)
list(GET months ${month} month)
string(TIMESTAMP day "%d" UTC)
string(TIMESTAMP rest "%Y %H:%M:%S +0000" UTC)
file(MAKE_DIRECTORY "${doc}")
file(WRITE "${doc}/changelog" "\
${CPACK_PACKAGE_NAME} (${CPACK_PACKAGE_VERSION}) unstable; urgency=medium

  * Release ${CPACK_PACKAGE_VERSION}, packaged by cpack -G DEB.

 -- ${CPACK_DEBIAN_PACKAGE_MAINTAINER}  ${wday}, ${day} ${month} ${rest}
")
gzip_9n("${doc}/changelog")
file(COPY_FILE "${CPACK_DCURVES_SOURCE_DIR}/cmake/debian/copyright" "${doc}/copyright")

# Debian's zsh searches /usr/share/zsh/vendor-completions for packages'
# completions, not site-functions (zsh-common's README.Debian).
if(IS_DIRECTORY "${zsh}/site-functions")
  file(RENAME "${zsh}/site-functions" "${zsh}/vendor-completions")
endif()

# Packaged Python modules live in /usr/lib/python3/dist-packages (Debian's
# Python policy), which every python3 reads; a build configured for another
# prefix installs into lib/python3.X/dist-packages. Same depth below lib/, so
# the module's $ORIGIN-relative RUNPATH still finds the libraries.
file(GLOB pydirs LIST_DIRECTORIES true "${root}/lib/python3.*/dist-packages/dcurves")
foreach(d IN LISTS pydirs)
  file(MAKE_DIRECTORY "${root}/lib/python3/dist-packages")
  file(RENAME "${d}" "${root}/lib/python3/dist-packages/dcurves")
  get_filename_component(site "${d}" DIRECTORY)  # lib/python3.X/dist-packages
  get_filename_component(ver "${site}" DIRECTORY)  # lib/python3.X
  foreach(empty "${site}" "${ver}")
    file(GLOB left "${empty}/*")
    if(NOT left)
      file(REMOVE_RECURSE "${empty}")
    endif()
  endforeach()
endforeach()

file(GLOB_RECURSE pages LIST_DIRECTORIES false "${root}/${CPACK_DCURVES_MANDIR}/*")
foreach(f IN LISTS pages)
  if(NOT f MATCHES "\\.gz$")
    gzip_9n("${f}")
  endif()
endforeach()
file(GLOB docs LIST_DIRECTORIES false "${doc}/*")
foreach(f IN LISTS docs)
  file(SIZE "${f}" size)
  if(size GREATER 4096 AND NOT f MATCHES "/copyright$|\\.gz$")
    gzip_9n("${f}")
  endif()
endforeach()

# Permissions independent of the umask and of CMake's 0755 for libraries.
file(GLOB_RECURSE entries LIST_DIRECTORIES true "${CPACK_TEMPORARY_INSTALL_DIRECTORY}/*")
foreach(e IN LISTS entries)
  if(IS_SYMLINK "${e}")
    continue()
  elseif(IS_DIRECTORY "${e}" OR e MATCHES "^${root}/${CPACK_DCURVES_BINDIR}/[^/]+$")
    file(CHMOD "${e}" PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE
      GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)
  else()
    file(CHMOD "${e}" PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)
  endif()
endforeach()
