# SPDX-License-Identifier: GPL-3.0-or-later
# The Inkscape extension (README.md): installed in DATADIR/inkscape/extensions,
# which for prefix /usr is Inkscape's system extension folder. The script runs
# `dcurves` from PATH (/usr/bin for the Debian package) unless told otherwise.
install(FILES dcurves_ext.py dcurves_render.inx dcurves_vectorize.inx
  DESTINATION ${CMAKE_INSTALL_DATADIR}/inkscape/extensions)
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} RENAME README.inkscape.md COMPONENT doc)
