# Install into a temporary prefix + pkg-config, and use as a meson subproject.
# Each configures and builds the library again (a few seconds).
meson_prog = find_program('meson')
test('install_pkgconfig', find_program('check-install.sh'),
     args: [src_root, meson_prog.full_path(), ' '.join(cc.cmd_array()),
            get_option('bundle_gsl') ? 'true' : 'false'],
     suite: 'install', timeout: 300)
test('subproject', find_program('check-subproject.sh'),
     args: [src_root, meson_prog.full_path(), get_option('bundle_gsl') ? 'true' : 'false'],
     suite: 'install', timeout: 300)
test('uninstalled_pkgconfig', find_program('check-uninstalled-pc.sh'),
     args: [meson.project_build_root(), ' '.join(cc.cmd_array())],
     depends: libdieselsim, suite: 'install', timeout: 120)
